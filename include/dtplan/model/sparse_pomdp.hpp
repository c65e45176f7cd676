#pragma once
/// \file
/// `sparse_pomdp`: an explicit POMDP, and `sparse_pomdp_builder`.
///
/// The underlying MDP (T, R(s, a), γ) is a `sparse_mdp`, reachable as `as_mdp()`;
/// observations are CSR per action over s′: row a·|S| + s′ holds O(· | a, s′).
/// The start belief b0 doubles as the MDP's start distribution.
#include <dtplan/model/sparse_mdp.hpp>

namespace dtplan {

class sparse_pomdp {
 public:
  sparse_pomdp() = default;

  /// Takes a ready MDP and observation CSR arrays; checks only that sizes fit together.
  sparse_pomdp(sparse_mdp mdp, observation_index num_observations, std::vector<nnz_index> observation_offsets,
               std::vector<observation_index> observation_columns, std::vector<real> observation_probabilities)
      : mdp_(std::move(mdp)),
        num_observations_(num_observations),
        obs_offsets_(std::move(observation_offsets)),
        obs_columns_(std::move(observation_columns)),
        obs_probabilities_(std::move(observation_probabilities)) {
    const std::size_t rows = std::size_t{mdp_.num_actions()} * mdp_.num_states();
    if (obs_offsets_.size() != rows + 1 || obs_offsets_.front() != 0 || obs_offsets_.back() != obs_columns_.size() ||
        obs_probabilities_.size() != obs_columns_.size())
      throw error({.message = "inconsistent CSR arrays for POMDP observations",
                   .expected = std::to_string(rows + 1) + " offsets from 0 to the non-zero count",
                   .found = std::to_string(obs_offsets_.size()) + " offsets, " + std::to_string(obs_columns_.size()) +
                            " columns, " + std::to_string(obs_probabilities_.size()) + " probabilities"});
    detail::require_nondecreasing_offsets(obs_offsets_, rows, "observation row offsets");
  }

  [[nodiscard]] const sparse_mdp& as_mdp() const noexcept { return mdp_; }

  [[nodiscard]] state_index num_states() const noexcept { return mdp_.num_states(); }
  [[nodiscard]] action_index num_actions() const noexcept { return mdp_.num_actions(); }
  [[nodiscard]] observation_index num_observations() const noexcept { return num_observations_; }
  [[nodiscard]] real discount() const noexcept { return mdp_.discount(); }
  [[nodiscard]] real reward(state_index s, action_index a) const { return mdp_.reward(s, a); }
  [[nodiscard]] sparse_row_view transition(state_index s, action_index a) const { return mdp_.transition(s, a); }
  [[nodiscard]] state_index initial_state() const { return mdp_.initial_state(); }
  [[nodiscard]] const sparse_distribution& initial_distribution() const noexcept { return mdp_.initial_distribution(); }
  [[nodiscard]] const sparse_distribution& initial_belief() const noexcept { return mdp_.initial_distribution(); }
  [[nodiscard]] std::size_t num_transitions() const noexcept { return mdp_.num_transitions(); }
  [[nodiscard]] std::size_t num_observation_entries() const noexcept { return obs_columns_.size(); }

  /// O(· | a, s′): the distribution of the observation after action a lands in s′.
  [[nodiscard]] sparse_row_view observation(action_index a, state_index next) const {
    const std::size_t r = std::size_t{a} * mdp_.num_states() + next;
    const auto first = obs_offsets_[r];
    const auto n = obs_offsets_[r + 1] - first;
    return {std::span(obs_columns_).subspan(first, n), std::span(obs_probabilities_).subspan(first, n)};
  }

  [[nodiscard]] std::span<const nnz_index> row_offsets() const noexcept { return mdp_.row_offsets(); }
  [[nodiscard]] std::span<const state_index> columns() const noexcept { return mdp_.columns(); }
  [[nodiscard]] std::span<const real> probabilities() const noexcept { return mdp_.probabilities(); }
  [[nodiscard]] std::span<const real> rewards() const noexcept { return mdp_.rewards(); }
  [[nodiscard]] std::span<const nnz_index> observation_row_offsets() const noexcept { return obs_offsets_; }
  [[nodiscard]] std::span<const observation_index> observation_columns() const noexcept { return obs_columns_; }
  [[nodiscard]] std::span<const real> observation_probabilities() const noexcept { return obs_probabilities_; }
  [[nodiscard]] const model_metadata& metadata() const noexcept { return mdp_.metadata(); }

  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    return mdp_.memory_bytes() + obs_offsets_.size() * sizeof(nnz_index) +
           obs_columns_.size() * sizeof(observation_index) + obs_probabilities_.size() * sizeof(real);
  }

 private:
  sparse_mdp mdp_;
  observation_index num_observations_ = 0;
  std::vector<nnz_index> obs_offsets_{0};
  std::vector<observation_index> obs_columns_;
  std::vector<real> obs_probabilities_;
};

/// Builds a `sparse_pomdp` with the checks of `sparse_mdp_builder`, and the same
/// for observation rows (a, s′). The start belief defaults to uniform, as in Cassandra's format.
class sparse_pomdp_builder {
 public:
  sparse_pomdp_builder(state_index num_states, action_index num_actions, observation_index num_observations,
                       real tolerance = default_sum_tolerance)
      : mdp_(num_states, num_actions, tolerance),
        num_states_(num_states),
        num_actions_(num_actions),
        num_observations_(num_observations),
        tolerance_(tolerance),
        observations_(std::size_t{num_actions} * num_states) {
    if (num_observations == 0) throw error("a POMDP needs at least one observation");
    mdp_.set_initial_distribution(sparse_distribution::uniform(num_states));
  }

  sparse_pomdp_builder& add_transition(state_index s, action_index a, state_index next, real p) {
    mdp_.add_transition(s, a, next, p);
    return *this;
  }
  sparse_pomdp_builder& set_reward(state_index s, action_index a, real r) {
    mdp_.set_reward(s, a, r);
    return *this;
  }
  sparse_pomdp_builder& set_discount(real g) {
    mdp_.set_discount(g);
    return *this;
  }
  sparse_pomdp_builder& set_initial_belief(sparse_distribution b) {
    mdp_.set_initial_distribution(std::move(b));
    return *this;
  }
  sparse_pomdp_builder& add_observation(action_index a, state_index next, observation_index o, real p) {
    detail::require_index(a, num_actions_, "action");
    detail::require_index(next, num_states_, "next-state");
    detail::require_index(o, num_observations_, "observation");
    detail::require_probability(
        p, "O(" + std::to_string(o) + " | " + std::to_string(a) + ", " + std::to_string(next) + ")");
    observations_.add(std::size_t{a} * num_states_ + next, o, p);
    return *this;
  }
  model_metadata& metadata() noexcept { return mdp_.metadata(); }

  [[nodiscard]] sparse_pomdp build() && {
    detail::csr_arrays csr = std::move(observations_).pack();
    detail::require_rows_sum_to_one(csr.offsets, csr.values, std::size_t{num_actions_} * num_states_, tolerance_,
                                    [this](std::size_t r) {
                                      return "observation row (action " + std::to_string(r / num_states_) +
                                             ", next state " + std::to_string(r % num_states_) + ")";
                                    });
    return sparse_pomdp(std::move(mdp_).build(), num_observations_, std::move(csr.offsets), std::move(csr.columns),
                        std::move(csr.values));
  }

 private:
  sparse_mdp_builder mdp_;
  state_index num_states_;
  action_index num_actions_;
  observation_index num_observations_;
  real tolerance_;
  detail::csr_builder observations_;
};

}  // namespace dtplan
