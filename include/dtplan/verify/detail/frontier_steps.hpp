#pragma once
/// \file
/// What check_policy.hpp's reward bounds at the frontier are made of (see its file comment): the
/// range of the model's rewards and the fewest and most steps from each state to a target over every
/// action sequence. Graph facts of the model alone, apart from the belief exploration.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace dtplan::detail {

/// The reward still to come from a frontier pair, per model state (see the file comment).
struct frontier_reward_bounds {
  std::vector<real> lower, upper;  ///< per model state (+inf allowed)
  bool per_step = false;           ///< C and I: per remaining step, on an absorbing pair
};

/// The smallest and largest R(s, a) of the model.
template <Pomdp M>
std::pair<real, real> reward_range(const M& m) {
  real lo = std::numeric_limits<real>::infinity(), hi = -lo;
  for (state_index s = 0; s < m.num_states(); ++s)
    for (action_index a = 0; a < m.num_actions(); ++a) {
      const real r = m.reward(s, a);
      lo = std::min(lo, r), hi = std::max(hi, r);
    }
  if (!(lo <= hi)) lo = hi = 0.0;
  return {lo, hi};
}

/// d_min(s), d_max(s): the fewest and most steps from s to `target` over every action sequence
/// (infinite: unreachable, resp. a cycle outside the target is reachable outside it).
template <Pomdp M>
std::pair<std::vector<real>, std::vector<real>> steps_to(const M& m, const state_set& target) {
  const state_index n = m.num_states();
  constexpr real inf = std::numeric_limits<real>::infinity();
  std::vector<std::vector<state_index>> successors(n), predecessors(n);
  for (state_index s = 0; s < n; ++s) {
    if (target.contains(s)) continue;
    for (action_index a = 0; a < m.num_actions(); ++a)
      for (auto [t, p] : m.transition(s, a))
        if (p > 0.0) successors[s].push_back(t);
    std::sort(successors[s].begin(), successors[s].end());
    successors[s].erase(std::unique(successors[s].begin(), successors[s].end()), successors[s].end());
    for (state_index t : successors[s]) predecessors[t].push_back(s);
  }
  // d_min: breadth-first search backwards from the target.
  std::vector<real> dmin(n, inf), dmax(n, inf);
  std::vector<state_index> queue;
  for (state_index s = 0; s < n; ++s)
    if (target.contains(s)) dmin[s] = 0.0, queue.push_back(s);
  for (std::size_t head = 0; head < queue.size(); ++head)
    for (state_index s : predecessors[queue[head]])
      if (dmin[s] == inf) dmin[s] = dmin[queue[head]] + 1.0, queue.push_back(s);
  // d_max: the longest path over the graph outside the target, by an iterative depth-first
  // search. A successor still on the stack (grey) closes a cycle: infinity, which then spreads to
  // every state that reaches it, since a state finishes after all its successors but the grey ones.
  std::vector<unsigned char> colour(n, 0), on_cycle(n, 0);  // colour: 0 unseen, 1 on the stack, 2 done
  for (state_index s = 0; s < n; ++s)
    if (target.contains(s)) dmax[s] = 0.0, colour[s] = 2;
  std::vector<std::pair<state_index, std::size_t>> stack;
  for (state_index root = 0; root < n; ++root) {
    if (colour[root] != 0) continue;
    stack.push_back({root, 0});
    colour[root] = 1;
    while (!stack.empty()) {
      const state_index s = stack.back().first;
      std::size_t& next = stack.back().second;
      if (next < successors[s].size()) {
        const state_index t = successors[s][next++];
        if (colour[t] == 0) {
          colour[t] = 1;
          stack.push_back({t, 0});
        } else if (colour[t] == 1) {
          on_cycle[s] = 1;
        }
        continue;
      }
      real longest = successors[s].empty() || on_cycle[s] ? inf : 0.0;
      for (state_index t : successors[s]) longest = std::max(longest, dmax[t] + 1.0);
      dmax[s] = longest;
      colour[s] = 2;
      stack.pop_back();
    }
  }
  return {std::move(dmin), std::move(dmax)};
}

}  // namespace dtplan::detail
