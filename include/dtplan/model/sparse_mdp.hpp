#pragma once
/// \file
/// `sparse_mdp`: an explicit MDP in row-grouped CSR, and `sparse_mdp_builder`.
///
/// Layout (the one Storm uses, with every action available in every state):
/// row r = s·|A| + a holds T(· | s, a) in `columns()[row_offsets()[r] .. row_offsets()[r+1])`
/// and `probabilities()` alongside; `rewards()[r]` is the expected immediate reward R(s, a).
/// Columns within a row are strictly increasing. The model never changes once built.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/detail/csr_builder.hpp>
#include <dtplan/detail/validate.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/model_metadata.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

class sparse_mdp {
 public:
  sparse_mdp() = default;

  /// Takes ready CSR arrays. Checks only that the array sizes fit together (anything
  /// else could make reads go out of bounds); the semantics are `check_model`'s job.
  sparse_mdp(state_index num_states, action_index num_actions, std::vector<nnz_index> row_offsets,
             std::vector<state_index> columns, std::vector<real> probabilities, std::vector<real> rewards,
             real discount, sparse_distribution initial, model_metadata metadata = {})
      : num_states_(num_states),
        num_actions_(num_actions),
        row_offsets_(std::move(row_offsets)),
        columns_(std::move(columns)),
        probabilities_(std::move(probabilities)),
        rewards_(std::move(rewards)),
        discount_(discount),
        initial_(std::move(initial)),
        metadata_(std::move(metadata)) {
    const std::size_t rows = std::size_t{num_states_} * num_actions_;
    if (row_offsets_.size() != rows + 1 || row_offsets_.front() != 0 || row_offsets_.back() != columns_.size() ||
        probabilities_.size() != columns_.size() || rewards_.size() != rows)
      throw error({.message = "inconsistent CSR arrays for an MDP",
                   .expected = std::to_string(rows + 1) + " row offsets from 0 to the non-zero count, " +
                               std::to_string(rows) + " rewards, as many probabilities as columns",
                   .found = std::to_string(row_offsets_.size()) + " offsets, " + std::to_string(columns_.size()) +
                            " columns, " + std::to_string(probabilities_.size()) + " probabilities, " +
                            std::to_string(rewards_.size()) + " rewards"});
    detail::require_nondecreasing_offsets(row_offsets_, rows, "row offsets");
  }

  [[nodiscard]] state_index num_states() const noexcept { return num_states_; }
  [[nodiscard]] action_index num_actions() const noexcept { return num_actions_; }
  [[nodiscard]] real discount() const noexcept { return discount_; }
  [[nodiscard]] std::size_t num_transitions() const noexcept { return columns_.size(); }  ///< non-zeros of T

  [[nodiscard]] std::size_t row(state_index s, action_index a) const noexcept {
    return std::size_t{s} * num_actions_ + a;
  }
  [[nodiscard]] real reward(state_index s, action_index a) const { return rewards_[row(s, a)]; }
  [[nodiscard]] sparse_row_view transition(state_index s, action_index a) const {
    const std::size_t r = row(s, a);
    const auto first = row_offsets_[r];
    const auto n = row_offsets_[r + 1] - first;
    return {std::span(columns_).subspan(first, n), std::span(probabilities_).subspan(first, n)};
  }

  /// The start distribution; `initial_state()` is its most probable state (the lowest index on ties).
  [[nodiscard]] const sparse_distribution& initial_distribution() const noexcept { return initial_; }
  [[nodiscard]] state_index initial_state() const { return most_probable(initial_); }

  [[nodiscard]] std::span<const nnz_index> row_offsets() const noexcept { return row_offsets_; }
  [[nodiscard]] std::span<const state_index> columns() const noexcept { return columns_; }
  [[nodiscard]] std::span<const real> probabilities() const noexcept { return probabilities_; }
  [[nodiscard]] std::span<const real> rewards() const noexcept { return rewards_; }
  [[nodiscard]] const model_metadata& metadata() const noexcept { return metadata_; }

  /// Bytes held by the tables (what a sweep streams, plus the start distribution).
  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    return row_offsets_.size() * sizeof(nnz_index) + columns_.size() * sizeof(state_index) +
           probabilities_.size() * sizeof(real) + rewards_.size() * sizeof(real);
  }

 private:
  state_index num_states_ = 0;
  action_index num_actions_ = 0;
  std::vector<nnz_index> row_offsets_{0};
  std::vector<state_index> columns_;
  std::vector<real> probabilities_;
  std::vector<real> rewards_;
  real discount_ = 1.0;
  sparse_distribution initial_;
  model_metadata metadata_;
};

/// Builds a `sparse_mdp`, validating as entries arrive: indices in range,
/// probabilities in [0, 1], rewards finite, discount in (0, 1]. `build()` then
/// checks that every row (s, a) sums to one within the tolerance and names the
/// first row that does not. Duplicate entries are summed. The start defaults to state 0.
class sparse_mdp_builder {
 public:
  sparse_mdp_builder(state_index num_states, action_index num_actions, real tolerance = default_sum_tolerance)
      : num_states_(num_states),
        num_actions_(num_actions),
        tolerance_(tolerance),
        transitions_(std::size_t{num_states} * num_actions),
        rewards_(std::size_t{num_states} * num_actions, 0.0) {
    if (num_states == 0 || num_actions == 0)
      throw error({.message = "an MDP needs at least one state and one action",
                   .found = std::to_string(num_states) + " states, " + std::to_string(num_actions) + " actions"});
  }

  sparse_mdp_builder& add_transition(state_index s, action_index a, state_index next, real p) {
    detail::require_index(s, num_states_, "state");
    detail::require_index(a, num_actions_, "action");
    detail::require_index(next, num_states_, "next-state");
    detail::require_probability(p, "T(" + std::to_string(next) + " | " + std::to_string(s) + ", " + std::to_string(a) + ")");
    transitions_.add(std::size_t{s} * num_actions_ + a, next, p);
    return *this;
  }

  sparse_mdp_builder& set_reward(state_index s, action_index a, real r) {
    detail::require_index(s, num_states_, "state");
    detail::require_index(a, num_actions_, "action");
    detail::require_finite(r, "R(" + std::to_string(s) + ", " + std::to_string(a) + ")");
    rewards_[std::size_t{s} * num_actions_ + a] = r;
    return *this;
  }

  sparse_mdp_builder& set_discount(real g) {
    detail::require_discount(g);
    discount_ = g;
    return *this;
  }

  /// Throws when an index is out of range or the distribution is not one (within the tolerance).
  sparse_mdp_builder& set_initial_distribution(sparse_distribution d) {
    detail::require_start_distribution(d, num_states_, tolerance_);
    initial_ = std::move(d);
    return *this;
  }
  sparse_mdp_builder& set_initial_state(state_index s) {
    detail::require_index(s, num_states_, "initial-state");
    initial_ = sparse_distribution::point(s);
    return *this;
  }

  model_metadata& metadata() noexcept { return metadata_; }

  [[nodiscard]] sparse_mdp build() && {
    detail::csr_arrays csr = std::move(transitions_).pack();
    detail::require_rows_sum_to_one(csr.offsets, csr.values, std::size_t{num_states_} * num_actions_, tolerance_,
                                    [this](std::size_t r) {
                                      return "row (state " + std::to_string(r / num_actions_) + ", action " +
                                             std::to_string(r % num_actions_) + ")";
                                    });
    if (initial_.empty()) initial_ = sparse_distribution::point(0);
    return sparse_mdp(num_states_, num_actions_, std::move(csr.offsets), std::move(csr.columns),
                      std::move(csr.values), std::move(rewards_), discount_, std::move(initial_),
                      std::move(metadata_));
  }

 private:
  state_index num_states_;
  action_index num_actions_;
  real tolerance_;
  detail::csr_builder transitions_;
  std::vector<real> rewards_;
  real discount_ = 1.0;
  sparse_distribution initial_;
  model_metadata metadata_;
};

}  // namespace dtplan
