#pragma once
/// \file
/// `analyse_absorption`: the graph facts an undiscounted (γ = 1) MDP solver needs to
/// be honest: which states are absorbing, and whether every policy is proper.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dtplan {

struct absorption_analysis {
  /// States whose every action returns to the state itself with probability 1 and reward 0
  /// (value 0 under any policy when γ = 1).
  state_set absorbing;
  /// The greatest set X of non-absorbing states in which every state has an action whose
  /// successors all lie in X: from these states some policy never reaches an absorbing state.
  /// X is empty exactly when every policy reaches the absorbing states with probability 1
  /// (any closed recurrent class of a policy outside them would lie in X).
  state_set can_avoid_forever;
  /// True when every policy is proper (reaches the absorbing states with probability 1).
  [[nodiscard]] bool all_policies_proper() const { return can_avoid_forever.none(); }
};

/// Computes `absorption_analysis` by a worklist over predecessor lists. O(nnz) time and
/// O(nnz) extra memory. Entries with probability zero are not edges.
template <Mdp M>
[[nodiscard]] absorption_analysis analyse_absorption(const M& m) {
  const std::size_t n = m.num_states();
  const auto num_actions = static_cast<action_index>(m.num_actions());
  absorption_analysis out{state_set(n), state_set(n)};
  for (state_index s = 0; s < n; ++s) {
    bool absorbing = true;
    for (action_index a = 0; a < num_actions && absorbing; ++a) {
      if (m.reward(s, a) != 0.0) absorbing = false;
      for (auto [t, p] : m.transition(s, a))
        if (p > 0.0 && t != s) absorbing = false;
    }
    if (absorbing) out.absorbing.insert(s);
  }

  // Predecessor lists: for each target t, the choices (s, a) with T(t|s,a) > 0.
  std::vector<std::size_t> pred_offsets(n + 1, 0);
  for (state_index s = 0; s < n; ++s)
    for (action_index a = 0; a < num_actions; ++a)
      for (auto [t, p] : m.transition(s, a))
        if (p > 0.0) ++pred_offsets[t + 1];
  for (std::size_t t = 0; t < n; ++t) pred_offsets[t + 1] += pred_offsets[t];
  std::vector<std::size_t> preds(pred_offsets[n]);
  {
    std::vector<std::size_t> cursor(pred_offsets.begin(), pred_offsets.end() - 1);
    for (state_index s = 0; s < n; ++s)
      for (action_index a = 0; a < num_actions; ++a)
        for (auto [t, p] : m.transition(s, a))
          if (p > 0.0) preds[cursor[t]++] = std::size_t{s} * num_actions + a;
  }

  // bad[choice]: successors outside X; good[s]: choices of s with no successor outside X.
  std::vector<std::uint32_t> bad(n * num_actions, 0);
  std::vector<std::uint32_t> good(n, 0);
  std::vector<char> in_x(n, 0);
  for (state_index s = 0; s < n; ++s) in_x[s] = !out.absorbing.contains(s);
  for (state_index s = 0; s < n; ++s)
    for (action_index a = 0; a < num_actions; ++a) {
      std::uint32_t outside = 0;
      for (auto [t, p] : m.transition(s, a))
        if (p > 0.0 && !in_x[t]) ++outside;
      bad[std::size_t{s} * num_actions + a] = outside;
      if (outside == 0) ++good[s];
    }
  std::vector<state_index> queue;
  for (state_index s = 0; s < n; ++s)
    if (in_x[s] && good[s] == 0) in_x[s] = 0, queue.push_back(s);
  while (!queue.empty()) {
    const state_index t = queue.back();
    queue.pop_back();
    for (std::size_t k = pred_offsets[t]; k < pred_offsets[t + 1]; ++k) {
      const std::size_t choice = preds[k];
      const auto s = static_cast<state_index>(choice / num_actions);
      if (!in_x[s]) continue;
      if (bad[choice]++ == 0 && --good[s] == 0) in_x[s] = 0, queue.push_back(s);
    }
  }
  for (state_index s = 0; s < n; ++s)
    if (in_x[s]) out.can_avoid_forever.insert(s);
  return out;
}

}  // namespace dtplan
