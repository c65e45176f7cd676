#pragma once
/// \file
/// `min_risk(m, unsafe)`: the least achievable P(F unsafe) over an MDP's policies (Pmin, γ = 1) and a
/// policy that achieves it, with sound bounds per state. Constrained synthesis (constrained.hpp) uses it
/// to tell an infeasible ε; repair (repair.hpp) to tell when no policy can be assured.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify/detail/lagrangian_relaxation.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace dtplan {

/// The least achievable risk (Pmin(F unsafe), γ = 1) and a policy that achieves it.
struct min_risk_result {
  real value = 0.0;                 ///< at the initial distribution (midpoint of the bounds)
  real error_bound = 0.0;
  std::vector<real> lower, upper;   ///< per state, sound
  deterministic_policy policy;
  std::size_t iterations = 0;
};

/// Pmin(F unsafe) over the MDP (γ = 1), by interval iteration: states that can avoid `unsafe` forever
/// (the greatest set where some action stays inside) get 0 exactly; the rest iterate a lower vector
/// from 0 and an upper from 1 (the fixed point is unique after that step) until they are within 2·precision.
/// The policy takes the action minimising the upper vector (inside the avoiding set: one that stays).
template <Mdp M>
[[nodiscard]] min_risk_result min_risk(const M& m, const state_set& unsafe, real precision = 1e-10,
                                       std::size_t max_iterations = 10'000'000) {
  const std::size_t n = m.num_states();
  const std::size_t na = m.num_actions();
  if (unsafe.size() != n)
    throw error({.message = "min_risk: the unsafe set does not fit the model", .expected = std::to_string(n) + " states",
                 .found = std::to_string(unsafe.size())});
  state_set avoid = unsafe.complement();
  std::vector<action_index> act(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (state_index s = 0; s < n; ++s) {
      if (!avoid.contains(s)) continue;
      bool stays = false;
      for (action_index a = 0; a < na && !stays; ++a) {
        bool inside = true;
        for (auto [t, p] : m.transition(s, a))
          if (p > 0.0 && !avoid.contains(t)) inside = false;
        if (inside) stays = true, act[s] = a;
      }
      if (!stays) avoid.erase(s), changed = true;
    }
  }
  min_risk_result r;
  r.lower.assign(n, 0.0);
  r.upper.assign(n, 0.0);
  std::vector<state_index> maybe;
  for (state_index s = 0; s < n; ++s) {
    if (unsafe.contains(s)) r.lower[s] = r.upper[s] = 1.0;
    else if (!avoid.contains(s)) maybe.push_back(s), r.upper[s] = 1.0;
  }
  auto backup = [&](std::vector<real>& x, state_index s, action_index* arg) {
    real best = std::numeric_limits<real>::infinity();
    for (action_index a = 0; a < na; ++a) {
      real v = 0.0;
      for (auto [t, p] : m.transition(s, a)) v += p * x[t];
      if (v < best - 1e-15) {
        best = v;
        if (arg) *arg = a;
      }
    }
    return best;
  };
  for (r.iterations = 0; r.iterations < max_iterations && !maybe.empty();) {
    ++r.iterations;
    real width = 0.0;
    for (state_index s : maybe) {
      r.lower[s] = backup(r.lower, s, nullptr);
      r.upper[s] = std::min(r.upper[s], backup(r.upper, s, &act[s]));
      width = std::max(width, r.upper[s] - r.lower[s]);
    }
    if (width <= 2 * precision) break;
  }
  for (state_index s : maybe) (void)backup(r.upper, s, &act[s]);
  r.policy = deterministic_policy(std::move(act));
  for (auto [s, p] : detail::start_distribution(m)) {
    r.value += p * (r.lower[s] + (r.upper[s] - r.lower[s]) / 2);
    r.error_bound += p * (r.upper[s] - r.lower[s]) / 2;
  }
  return r;
}

}  // namespace dtplan
