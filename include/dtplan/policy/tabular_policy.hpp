#pragma once
/// \file
/// Policies over state indices: `deterministic_policy` (one action per state) and
/// `randomised_policy` (a distribution over actions per state).
/// Both satisfy `PolicyFor<P, state_index>`; `action` of a randomised policy is its most probable action.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/detail/validate.hpp>
#include <dtplan/fwd.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

class deterministic_policy {
 public:
  deterministic_policy() = default;
  explicit deterministic_policy(std::vector<action_index> actions) : actions_(std::move(actions)) {}
  deterministic_policy(std::size_t num_states, action_index a) : actions_(num_states, a) {}

  [[nodiscard]] std::size_t num_states() const noexcept { return actions_.size(); }
  [[nodiscard]] action_index operator[](state_index s) const { return actions_[s]; }
  void set(state_index s, action_index a) { actions_[s] = a; }
  [[nodiscard]] std::span<const action_index> actions() const noexcept { return actions_; }
  friend bool operator==(const deterministic_policy&, const deterministic_policy&) = default;

 private:
  std::vector<action_index> actions_;
};

[[nodiscard]] inline action_index action(const deterministic_policy& p, state_index s) { return p[s]; }

/// A distribution over actions per state (as from constrained synthesis).
class randomised_policy {
 public:
  randomised_policy() = default;
  /// Throws unless every row is a distribution over action indices.
  explicit randomised_policy(std::vector<sparse_distribution> rows) : rows_(std::move(rows)) {
    for (std::size_t s = 0; s < rows_.size(); ++s) {
      try {
        rows_[s].check();
      } catch (const error& e) {
        throw error({.message = "randomised policy row of state " + std::to_string(s) + ": " + e.what()});
      }
    }
  }
  /// The deterministic policy as a randomised one.
  explicit randomised_policy(const deterministic_policy& p) {
    rows_.reserve(p.num_states());
    for (std::size_t s = 0; s < p.num_states(); ++s) rows_.push_back(sparse_distribution::point(p[static_cast<state_index>(s)]));
  }

  [[nodiscard]] std::size_t num_states() const noexcept { return rows_.size(); }
  /// π(· | s).
  [[nodiscard]] const sparse_distribution& distribution(state_index s) const { return rows_[s]; }

 private:
  std::vector<sparse_distribution> rows_;
};

/// The most probable action of π(· | s) (the lowest index on ties).
[[nodiscard]] inline action_index action(const randomised_policy& p, state_index s) {
  const auto& d = p.distribution(s);
  action_index best = 0;
  real best_p = -1.0;
  for (auto [a, q] : d)
    if (q > best_p) best = a, best_p = q;
  return best;
}

}  // namespace dtplan
