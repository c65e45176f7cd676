#pragma once
/// \file
/// `sparse_dtmc`: an explicit discrete-time Markov chain in CSR, with labels and
/// rewards, and `sparse_dtmc_builder`.
///
/// Row s holds P(s, ·). Labels are named `state_set`s kept in insertion order;
/// state rewards are one value per state, transition rewards one per non-zero
/// (both empty when absent).
#include <dtplan/core/error.hpp>
#include <dtplan/core/labels.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/detail/csr_builder.hpp>
#include <dtplan/detail/validate.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/model_metadata.hpp>

#include <algorithm>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan {

class sparse_dtmc {
 public:
  sparse_dtmc() = default;

  /// Takes ready CSR arrays; checks only that the sizes fit together.
  sparse_dtmc(state_index num_states, std::vector<nnz_index> row_offsets, std::vector<state_index> columns,
              std::vector<real> probabilities, sparse_distribution initial,
              std::vector<std::pair<std::string, state_set>> labels = {}, std::vector<real> state_rewards = {},
              std::vector<real> transition_rewards = {}, model_metadata metadata = {})
      : num_states_(num_states),
        row_offsets_(std::move(row_offsets)),
        columns_(std::move(columns)),
        probabilities_(std::move(probabilities)),
        initial_(std::move(initial)),
        labels_(std::move(labels)),
        state_rewards_(std::move(state_rewards)),
        transition_rewards_(std::move(transition_rewards)),
        metadata_(std::move(metadata)) {
    if (row_offsets_.size() != std::size_t{num_states_} + 1 || row_offsets_.front() != 0 ||
        row_offsets_.back() != columns_.size() || probabilities_.size() != columns_.size())
      throw error({.message = "inconsistent CSR arrays for a DTMC",
                   .expected = std::to_string(std::size_t{num_states_} + 1) + " offsets from 0 to the non-zero count",
                   .found = std::to_string(row_offsets_.size()) + " offsets, " + std::to_string(columns_.size()) +
                            " columns, " + std::to_string(probabilities_.size()) + " probabilities"});
    detail::require_nondecreasing_offsets(row_offsets_, num_states_, "row offsets");
    for (const auto& [name, set] : labels_)
      if (set.size() != num_states_)
        throw error({.message = "label \"" + name + "\" has the wrong universe size",
                     .expected = std::to_string(num_states_), .found = std::to_string(set.size())});
    if (!state_rewards_.empty() && state_rewards_.size() != num_states_)
      throw error({.message = "state rewards have the wrong size", .expected = std::to_string(num_states_),
                   .found = std::to_string(state_rewards_.size())});
    if (!transition_rewards_.empty() && transition_rewards_.size() != columns_.size())
      throw error({.message = "transition rewards have the wrong size", .expected = std::to_string(columns_.size()),
                   .found = std::to_string(transition_rewards_.size())});
  }

  [[nodiscard]] state_index num_states() const noexcept { return num_states_; }
  [[nodiscard]] std::size_t num_transitions() const noexcept { return columns_.size(); }
  [[nodiscard]] sparse_row_view successors(state_index s) const {
    const auto first = row_offsets_[s];
    const auto n = row_offsets_[s + 1] - first;
    return {std::span(columns_).subspan(first, n), std::span(probabilities_).subspan(first, n)};
  }
  [[nodiscard]] const sparse_distribution& initial_distribution() const noexcept { return initial_; }

  [[nodiscard]] bool has_label(std::string_view name) const { return find_label(labels_, name) != nullptr; }
  /// Throws `error` naming the known labels when `name` is not one of them.
  [[nodiscard]] const state_set& label(std::string_view name) const { return label_or_throw(labels_, name); }
  [[nodiscard]] const std::vector<std::pair<std::string, state_set>>& labels() const noexcept { return labels_; }

  [[nodiscard]] std::span<const real> state_rewards() const noexcept { return state_rewards_; }
  [[nodiscard]] std::span<const real> transition_rewards() const noexcept { return transition_rewards_; }
  [[nodiscard]] std::span<const nnz_index> row_offsets() const noexcept { return row_offsets_; }
  [[nodiscard]] std::span<const state_index> columns() const noexcept { return columns_; }
  [[nodiscard]] std::span<const real> probabilities() const noexcept { return probabilities_; }
  [[nodiscard]] const model_metadata& metadata() const noexcept { return metadata_; }

 private:
  state_index num_states_ = 0;
  std::vector<nnz_index> row_offsets_{0};
  std::vector<state_index> columns_;
  std::vector<real> probabilities_;
  sparse_distribution initial_;
  std::vector<std::pair<std::string, state_set>> labels_;
  std::vector<real> state_rewards_;
  std::vector<real> transition_rewards_;
  model_metadata metadata_;
};

/// Builds a `sparse_dtmc` with the same checks as the MDP builder. The initial
/// distribution defaults to the states labelled "init" (uniform over them) when
/// that label exists, and to state 0 otherwise.
class sparse_dtmc_builder {
 public:
  explicit sparse_dtmc_builder(state_index num_states, real tolerance = default_sum_tolerance)
      : num_states_(num_states), tolerance_(tolerance), transitions_(num_states) {
    if (num_states == 0) throw error("a DTMC needs at least one state");
  }

  sparse_dtmc_builder& add_transition(state_index s, state_index next, real p) {
    detail::require_index(s, num_states_, "state");
    detail::require_index(next, num_states_, "next-state");
    detail::require_probability(p, "P(" + std::to_string(s) + ", " + std::to_string(next) + ")");
    transitions_.add(s, next, p);
    return *this;
  }

  /// Adds s to the label `name`, creating the label on first use.
  sparse_dtmc_builder& add_label(std::string_view name, state_index s) {
    detail::require_index(s, num_states_, "state");
    auto it = std::find_if(labels_.begin(), labels_.end(), [&](const auto& l) { return l.first == name; });
    if (it == labels_.end()) it = labels_.insert(labels_.end(), {std::string(name), state_set(num_states_)});
    it->second.insert(s);
    return *this;
  }
  /// Declares a label that may stay empty.
  sparse_dtmc_builder& declare_label(std::string_view name) {
    if (std::none_of(labels_.begin(), labels_.end(), [&](const auto& l) { return l.first == name; }))
      labels_.emplace_back(std::string(name), state_set(num_states_));
    return *this;
  }

  sparse_dtmc_builder& set_state_reward(state_index s, real r) {
    detail::require_index(s, num_states_, "state");
    detail::require_finite(r, "the reward of state " + std::to_string(s));
    if (state_rewards_.empty()) state_rewards_.assign(num_states_, 0.0);
    state_rewards_[s] = r;
    return *this;
  }

  sparse_dtmc_builder& set_initial_distribution(sparse_distribution d) {
    detail::require_start_distribution(d, num_states_, tolerance_);
    initial_ = std::move(d);
    return *this;
  }

  model_metadata& metadata() noexcept { return metadata_; }

  [[nodiscard]] sparse_dtmc build() && {
    detail::csr_arrays csr = std::move(transitions_).pack();
    detail::require_rows_sum_to_one(csr.offsets, csr.values, num_states_, tolerance_,
                                    [](std::size_t s) { return "row (state " + std::to_string(s) + ")"; });
    if (initial_.empty()) {
      const auto it = std::find_if(labels_.begin(), labels_.end(), [](const auto& l) { return l.first == "init"; });
      if (it != labels_.end() && !it->second.none()) {
        const real p = 1.0 / static_cast<real>(it->second.count());
        it->second.for_each([&](std::size_t s) { initial_.add(static_cast<std::uint32_t>(s), p); });
      } else {
        initial_ = sparse_distribution::point(0);
      }
    }
    return sparse_dtmc(num_states_, std::move(csr.offsets), std::move(csr.columns), std::move(csr.values),
                       std::move(initial_), std::move(labels_), std::move(state_rewards_), {}, std::move(metadata_));
  }

 private:
  state_index num_states_;
  real tolerance_;
  detail::csr_builder transitions_;
  std::vector<std::pair<std::string, state_set>> labels_;
  std::vector<real> state_rewards_;
  sparse_distribution initial_;
  model_metadata metadata_;
};

}  // namespace dtplan
