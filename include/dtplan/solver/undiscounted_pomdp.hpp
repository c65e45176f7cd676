#pragma once
/// \file
/// Undiscounted POMDPs (γ = 1) with an absorbing goal: when the total reward is finite, and the
/// initial bounds that the point-based solvers need then.
///
/// `analyse_undiscounted(m)` accepts a model when
/// 1. some states are absorbing (every action loops with probability 1 and reward 0),
/// 2. every state can reach them under some policy,
/// 3. every choice (s, a) that can keep the model away from them forever — s in the set X of
///    `absorption_analysis::can_avoid_forever` and every successor in X — has R(s, a) < 0, and
/// 4. some action, repeated forever, reaches them with probability 1 from every state.
///
/// Why these make the bounds sound: under any (history-dependent) policy, a run that never
/// absorbs eventually uses only the choices of an end component; one avoiding the absorbing
/// states lies in X and uses only the choices of (3), so it earns −∞. Hence a function u with
/// u = 0 on absorbing states and u ≥ max_a [R_a + T_a u] (a supersolution) is ≥ V*: its expected
/// value after n steps tends to 0 on absorbing runs, and the other runs earn −∞.
/// Condition (4) gives the blind lower bound: α_a = (I − T_a)⁻¹ R_a, the value of repeating a
/// (exact, by sparse LU). Condition (2) gives a proper stationary policy to start policy
/// iteration, which (on such a stochastic shortest path model) stays proper and ends at the MDP's
/// V*, an upper bound on the POMDP's. The FIB operator is then iterated from Q_MDP: each iterate
/// is a supersolution of the belief-MDP Bellman operator, so each is ≥ V* (no McQueen shift is
/// needed, nor possible with γ = 1).
/// Bounds are exact in real arithmetic; floating point adds rounding, as in the MDP solvers.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/absorption.hpp>
#include <dtplan/solver/policy_evaluation.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace dtplan {

/// Whether an undiscounted model has a finite total reward that dtplan can bound, and why not.
struct undiscounted_analysis {
  bool solvable = false;
  std::string reason;                       ///< when not solvable: why, in words
  absorption_analysis absorption;
  std::vector<action_index> proper_actions;  ///< actions whose blind policy absorbs from every state
  std::vector<action_index> proper_policy;   ///< a stationary policy that absorbs from every state
};

namespace detail {
/// States from which the absorbing set is reached with positive probability using only `allowed`
/// actions (all when `only` is out of range), and for each such state an action that moves one
/// layer closer (a proper stationary policy on them). O(|A| · nnz(T)) per layer sweep.
template <TabularPomdp M>
std::vector<char> attractor(const M& m, const state_set& absorbing, std::size_t only,
                            std::vector<action_index>* policy) {
  const std::size_t ns = m.num_states(), na = m.num_actions();
  std::vector<char> in(ns, 0);
  for (std::size_t s = 0; s < ns; ++s) in[s] = absorbing.contains(s);
  if (policy) policy->assign(ns, 0);
  bool grew = true;
  while (grew) {
    grew = false;
    std::vector<char> next = in;
    for (std::size_t s = 0; s < ns; ++s) {
      if (in[s]) continue;
      for (std::size_t a = 0; a < na && !next[s]; ++a) {
        if (only < na && a != only) continue;
        for (auto [t, p] : m.transition(static_cast<state_index>(s), static_cast<action_index>(a)))
          if (p > 0.0 && in[t]) {
            next[s] = 1;
            if (policy) (*policy)[s] = static_cast<action_index>(a);
            grew = true;
            break;
          }
      }
    }
    in.swap(next);
  }
  return in;
}
}  // namespace detail

/// The analysis described in the file comment. O(|A|·|S|·nnz(T)) at worst (the layered attractors).
template <TabularPomdp M>
[[nodiscard]] undiscounted_analysis analyse_undiscounted(const M& m) {
  undiscounted_analysis out;
  out.absorption = analyse_absorption(m);
  const std::size_t ns = m.num_states(), na = m.num_actions();
  const auto& absorbing = out.absorption.absorbing;
  if (absorbing.none()) {
    out.reason = "no state is absorbing (looping under every action with probability 1 and reward 0), so "
                 "the total reward of a policy need not be finite";
    return out;
  }
  const auto reach = detail::attractor(m, absorbing, na, &out.proper_policy);
  for (std::size_t s = 0; s < ns; ++s)
    if (!reach[s]) {
      out.reason = "state " + std::to_string(s) + " cannot reach an absorbing state under any policy";
      return out;
    }
  const auto& x = out.absorption.can_avoid_forever;
  for (std::size_t s = 0; s < ns; ++s) {
    if (!x.contains(s)) continue;
    for (std::size_t a = 0; a < na; ++a) {
      bool stays = true;
      for (auto [t, p] : m.transition(static_cast<state_index>(s), static_cast<action_index>(a)))
        if (p > 0.0 && !x.contains(t)) stays = false;
      const real r = m.reward(static_cast<state_index>(s), static_cast<action_index>(a));
      if (stays && !(r < 0.0)) {
        out.reason = "from state " + std::to_string(s) + ", action " + std::to_string(a) +
                     " can keep the model away from the absorbing states forever with reward " + std::to_string(r) +
                     " >= 0 per step, so the total reward may be unbounded or undefined";
        return out;
      }
    }
  }
  for (std::size_t a = 0; a < na; ++a) {
    const auto r = detail::attractor(m, absorbing, a, nullptr);
    if (std::all_of(r.begin(), r.end(), [](char c) { return c != 0; }))
      out.proper_actions.push_back(static_cast<action_index>(a));
  }
  if (out.proper_actions.empty()) {
    out.reason = "no single action, repeated, reaches an absorbing state with probability 1 from every state; "
                 "dtplan's undiscounted lower bound (the blind policies) needs one";
    return out;
  }
  out.solvable = true;
  return out;
}

/// Throws, with the reason, when `analyse_undiscounted(m)` does not accept an undiscounted `m`.
template <TabularPomdp M>
undiscounted_analysis require_finite_total_reward(const M& m, const std::string& algorithm) {
  auto a = analyse_undiscounted(m);
  if (!a.solvable)
    throw error({.message = algorithm + " cannot solve this undiscounted model (discount 1)",
                 .found = a.reason,
                 .hint = "an undiscounted POMDP is solved when an absorbing goal makes its total reward finite; "
                         "otherwise give it a discount below 1 (dtplan solve --discount G) or a finite horizon "
                         "(solve(pbvi{.horizon = H}, m))"});
  return a;
}

/// The blind lower bound of an undiscounted model: α_a = value of repeating a, for each proper a.
template <TabularPomdp M>
[[nodiscard]] std::vector<alpha_vector> undiscounted_blind_lower_bound(const M& m, const undiscounted_analysis& a) {
  std::vector<alpha_vector> out;
  for (action_index act : a.proper_actions) {
    const deterministic_policy pi(std::vector<action_index>(m.num_states(), act));
    alpha_vector v;
    v.action = act;
    v.values = evaluate_policy(m, pi, 1.0);
    for (std::size_t s = 0; s < m.num_states(); ++s)
      if (a.absorption.absorbing.contains(s)) v.values[s] = 0.0;
    out.push_back(std::move(v));
  }
  return out;
}

/// Q_MDP(s, a) = R(s, a) + Σ T(s′|s,a) V*_MDP(s′) with V*_MDP by policy iteration from
/// `a.proper_policy` (exact evaluations by sparse LU). Throws if an iterate is improper, which
/// the conditions of `analyse_undiscounted` exclude in real arithmetic.
/// Stopped by `max_iterations` before the policy is stable, the table is only the last policy's Q,
/// below V*: the result then has status `iteration_limit` and `sound` false, and is no upper bound.
template <TabularPomdp M>
[[nodiscard]] q_bound undiscounted_qmdp_bound(const M& m, const undiscounted_analysis& a,
                                              std::size_t max_iterations = 1000) {
  const std::size_t ns = m.num_states(), na = m.num_actions();
  std::vector<action_index> pi = a.proper_policy;
  q_bound q{ns, na, std::vector<real>(ns * na, 0.0), 0};
  q.status = solver_status::iteration_limit;
  q.sound = false;
  std::vector<real> v;
  for (std::size_t it = 0; it < max_iterations; ++it) {
    // A policy improved on rounding alone could be improper: check by graph before evaluating.
    {
      std::vector<char> in(ns, 0);
      for (std::size_t s = 0; s < ns; ++s) in[s] = a.absorption.absorbing.contains(s);
      for (bool grew = true; grew;) {
        grew = false;
        for (std::size_t s = 0; s < ns; ++s) {
          if (in[s]) continue;
          for (auto [t, p] : m.transition(static_cast<state_index>(s), pi[s]))
            if (p > 0.0 && in[t]) {
              in[s] = 1, grew = true;
              break;
            }
        }
      }
      if (!std::all_of(in.begin(), in.end(), [](char c) { return c != 0; }))
        throw error("undiscounted QMDP bound: policy iteration reached an improper policy (rounding?)");
    }
    v = evaluate_policy(m, deterministic_policy(pi), 1.0);
    for (std::size_t s = 0; s < ns; ++s)
      if (a.absorption.absorbing.contains(s)) v[s] = 0.0;
    real scale = 1.0;
    for (real x : v) scale = std::max(scale, std::abs(x));
    bool changed = false;
    for (std::size_t s = 0; s < ns; ++s) {
      for (std::size_t act = 0; act < na; ++act) {
        real x = m.reward(static_cast<state_index>(s), static_cast<action_index>(act));
        for (auto [t, p] : m.transition(static_cast<state_index>(s), static_cast<action_index>(act))) x += p * v[t];
        q.q[s * na + act] = a.absorption.absorbing.contains(s) ? 0.0 : x;
      }
      if (a.absorption.absorbing.contains(s)) continue;
      const real* row = &q.q[s * na];
      const auto best = static_cast<std::size_t>(std::max_element(row, row + na) - row);
      if (row[best] > row[pi[s]] + 1e-12 * scale) pi[s] = static_cast<action_index>(best), changed = true;
    }
    q.iterations = it + 1;
    if (!changed) {
      q.status = solver_status::converged;
      q.sound = true;
      break;
    }
  }
  return q;
}

/// The fast informed bound of an undiscounted model, iterated from `start` (Q_MDP): every iterate is
/// an upper bound, so the iteration stops at `opt.tolerance` change or `opt.max_iterations`.
/// Only as sound as `start`: from a table that is no bound (`start.sound` false) neither is the result.
template <TabularPomdp M>
[[nodiscard]] q_bound undiscounted_fib_bound(const M& m, q_bound start, bound_options opt = {}) {
  const std::size_t ns = m.num_states(), na = m.num_actions();
  q_bound out = std::move(start);
  out.iterations = 0;
  std::vector<real> next(ns * na);
  fib_operator<M> fib(m);
  for (std::size_t it = 0; it < opt.max_iterations; ++it) {
    real change = 0.0;
    for (std::size_t s = 0; s < ns; ++s)
      for (std::size_t a = 0; a < na; ++a) {
        real x = fib(static_cast<state_index>(s), static_cast<action_index>(a), out.q, 1.0);
        // Keep the smaller of the two: both bound V*, and rounding must not raise the table.
        x = std::min(x, out.q[s * na + a]);
        change = std::max(change, out.q[s * na + a] - x);
        next[s * na + a] = x;
      }
    std::swap(out.q, next);
    out.iterations = it + 1;
    out.status = change <= opt.tolerance ? solver_status::converged : solver_status::iteration_limit;
    if (change <= opt.tolerance) break;
  }
  return out;
}

}  // namespace dtplan
