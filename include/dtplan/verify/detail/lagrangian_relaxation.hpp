#pragma once
/// \file
/// The inner solves of constrained synthesis (constrained.hpp): the relaxed MDP at a multiplier λ and the
/// exact evaluation of a policy's reward and risk, both walking the strongly connected components of the
/// MDP's graph sinks first (`components_of`), and `relaxation`, which counts them into the result.
/// A plain method over all states at once is the same code on `mdp_components::single_block`.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace dtplan::detail {

template <Mdp M>
sparse_distribution start_distribution(const M& m) {
  if constexpr (requires { m.initial_distribution(); }) {
    sparse_distribution d;
    for (auto [s, p] : m.initial_distribution())
      if (p > 0.0) d.add(s, p);
    return d;
  } else {
    return sparse_distribution::point(m.initial_state());
  }
}

/// The relaxed problem: max_π E[Σ γ^t (R(s,a) − λ·P(next unsafe))], unsafe states absorbing with value 0.
struct relaxed_solution {
  deterministic_policy policy;
  std::vector<real> values;
  std::size_t sweeps = 0;
  bool converged = false;
};

/// J_R and J_U per state, and at the start distribution.
struct policy_evaluation_result {
  std::vector<real> reward, risk;
  real reward_at_start = 0.0, risk_at_start = 0.0;
};

/// The strongly connected components of an MDP's graph (an edge s → t when some action reaches t
/// from s; unsafe states are left out, as they end the run), sinks first: every edge leaves a
/// component for an earlier one. Tarjan's algorithm, iterative.
struct mdp_components {
  std::vector<state_index> order;      ///< the safe states, component by component
  std::vector<std::size_t> bounds{0};  ///< component c is order[bounds[c], bounds[c + 1])
  std::size_t cyclic = 0;              ///< components of more than one state
  std::size_t largest = 0;             ///< states of the largest component

  /// All safe states as one component, in index order: the plain method (Gauss–Seidel over all states,
  /// one LU of I − γP_π per evaluation), kept as the baseline of benchmarks/constrained_global_baseline.hpp.
  [[nodiscard]] static mdp_components single_block(const state_set& unsafe) {
    mdp_components c;
    for (state_index s = 0; s < unsafe.size(); ++s)
      if (!unsafe.contains(s)) c.order.push_back(s);
    if (c.order.empty()) return c;
    c.bounds.push_back(c.order.size());
    c.cyclic = c.order.size() > 1;
    c.largest = c.order.size();
    return c;
  }
};

template <Mdp M>
mdp_components components_of(const M& m, const state_set& unsafe) {
  const std::size_t n = m.num_states(), na = m.num_actions();
  std::vector<std::size_t> offsets(n + 1, 0);
  std::vector<state_index> adjacent;
  for (state_index s = 0; s < n; ++s) {
    if (!unsafe.contains(s))
      for (action_index a = 0; a < na; ++a)
        for (auto [t, p] : m.transition(s, a))
          if (p > 0.0 && t != s && !unsafe.contains(t)) adjacent.push_back(t);
    offsets[s + 1] = adjacent.size();
  }
  constexpr state_index unvisited = std::numeric_limits<state_index>::max();
  std::vector<state_index> index(n, unvisited), low(n, 0);
  std::vector<char> on_stack(n, 0);
  std::vector<state_index> stack;
  std::vector<std::pair<state_index, std::size_t>> calls;  // (state, next edge)
  mdp_components c;
  c.order.reserve(n);
  state_index counter = 0;
  auto visit = [&](state_index v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = 1;
    calls.emplace_back(v, offsets[v]);
  };
  for (state_index root = 0; root < n; ++root) {
    if (unsafe.contains(root) || index[root] != unvisited) continue;
    visit(root);
    while (!calls.empty()) {
      const state_index v = calls.back().first;
      std::size_t& e = calls.back().second;
      if (e < offsets[v + 1]) {
        const state_index w = adjacent[e++];
        if (index[w] == unvisited) visit(w);
        else if (on_stack[w]) low[v] = std::min(low[v], index[w]);
        continue;
      }
      if (low[v] == index[v]) {
        const std::size_t first = c.order.size();
        state_index w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          c.order.push_back(w);
        } while (w != v);
        const std::size_t size = c.order.size() - first;
        c.bounds.push_back(c.order.size());
        c.cyclic += size > 1;
        c.largest = std::max(c.largest, size);
      }
      calls.pop_back();
      if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[v]);
    }
  }
  return c;
}

/// The relaxed problem at λ, component by component of `c`, sinks first: exact on one-state components
/// (self-loops divided out), Gauss–Seidel sweeps from `values` inside larger ones until the largest change
/// ≤ tol·max(1, λ) (`sweeps` counts the sweeps of the slowest one). `allowed`, when given, masks (s, a)
/// pairs (row s·|A| + a); a state with no allowed action keeps all. Ties go to the lowest action.
template <Mdp M>
relaxed_solution solve_relaxed(const M& m, const state_set& unsafe, const mdp_components& c, real lambda, real gamma,
                               real tol, std::size_t max_sweeps, const std::vector<char>* allowed = nullptr,
                               std::vector<real> values = {}) {
  const std::size_t n = m.num_states(), na = m.num_actions();
  relaxed_solution out;
  out.values = values.size() == n ? std::move(values) : std::vector<real>(n, 0.0);
  out.converged = true;
  std::vector<action_index> act(n, 0);
  for (state_index s = 0; s < n; ++s)
    if (unsafe.contains(s)) out.values[s] = 0.0;
  auto usable = [&](state_index s) {
    if (!allowed) return std::pair<const char*, bool>{nullptr, false};
    const char* row = allowed->data() + std::size_t{s} * na;
    bool any = false;
    for (action_index a = 0; a < na; ++a) any |= row[a] != 0;
    return std::pair<const char*, bool>{row, any};
  };
  auto better = [](real q, real best) { return q > best + 1e-12 * std::max(1.0, std::abs(best)); };
  // max_a Q_λ(s, a) from the current values; with `alone`, each action's value at its own fixed
  // point in s (self-loops divided out), for a state that is a component by itself.
  auto best_choice = [&](state_index s, bool alone) {
    const auto [row, restrict] = usable(s);
    real best = 0.0;
    action_index best_a = 0;
    bool first = true;
    for (action_index a = 0; a < na; ++a) {
      if (restrict && !row[a]) continue;
      real q = m.reward(s, a), into_unsafe = 0.0, self = 0.0;
      for (auto [t, p] : m.transition(s, a)) {
        if (alone && t == s) self += p;
        else if (unsafe.contains(t)) into_unsafe += p;
        else q += gamma * p * out.values[t];
      }
      q -= lambda * into_unsafe;
      if (alone) {
        const real stay = gamma * self;
        if (stay < 1.0) q /= 1.0 - stay;
        else if (q != 0.0) q = q > 0.0 ? std::numeric_limits<real>::infinity() : -std::numeric_limits<real>::infinity();
      }
      if (first || better(q, best)) best = q, best_a = a, first = false;
    }
    return std::pair<real, action_index>{best, best_a};
  };
  auto solve_one = [&](state_index s) {
    const auto [best, best_a] = best_choice(s, true);
    if (!std::isfinite(best)) out.converged = false;  // a reward collected forever (γ = 1)
    out.values[s] = best;
    act[s] = best_a;
  };
  auto sweep_state = [&](state_index s) {
    const auto [best, best_a] = best_choice(s, false);
    const real change = std::abs(best - out.values[s]);
    out.values[s] = best;
    act[s] = best_a;
    return change;
  };
  for (std::size_t k = 0; k + 1 < c.bounds.size(); ++k) {
    const std::size_t first = c.bounds[k], last = c.bounds[k + 1];
    if (last - first == 1) {
      solve_one(c.order[first]);
      out.sweeps = std::max<std::size_t>(out.sweeps, 1);
      continue;
    }
    std::size_t sweeps = 0;
    bool done = false;
    while (sweeps < max_sweeps && !done) {
      ++sweeps;
      real change = 0.0;
      for (std::size_t i = first; i < last; ++i) change = std::max(change, sweep_state(c.order[i]));
      done = change <= tol * std::max(1.0, lambda);
    }
    if (!done) out.converged = false;
    out.sweeps = std::max(out.sweeps, sweeps);
  }
  out.policy = deterministic_policy(std::move(act));
  return out;
}

/// Exact J_R and J_U of a (randomised) policy at every state, component by component of `c`, sinks
/// first: exact divisions on one-state components, a sparse LU of the component's rows on larger ones.
template <Mdp M>
policy_evaluation_result evaluate_risk_reward(const M& m, const randomised_policy& pi, const state_set& unsafe, real gamma,
                                              const sparse_distribution& start, const mdp_components& c) {
  const std::size_t n = m.num_states();
  policy_evaluation_result out;
  out.reward.assign(n, 0.0);
  out.risk.assign(n, 0.0);
  auto singular = [] {
    return error({.message = "constrained synthesis: a policy's evaluation system I − γP is singular",
                  .hint = "with discount 1 every policy must stop (reach an absorbing or unsafe state) with probability 1; "
                          "set a discount below 1"});
  };
  std::vector<int> local(n, -1);
  std::vector<Eigen::Triplet<real, int>> entries;
  for (std::size_t k = 0; k + 1 < c.bounds.size(); ++k) {
    const std::size_t first = c.bounds[k], last = c.bounds[k + 1];
    if (last - first == 1) {
      const state_index s = c.order[first];
      real r = 0.0, u = 0.0, x = 0.0, y = 0.0, self = 0.0;
      for (auto [a, w] : pi.distribution(s)) {
        r += w * m.reward(s, a);
        for (auto [t, p] : m.transition(s, a)) {
          if (!(p > 0.0)) continue;
          if (t == s) self += w * p;
          else if (unsafe.contains(t)) u += w * p;
          else x += w * p * out.reward[t], y += w * p * out.risk[t];
        }
      }
      const real stay = gamma * self;
      if (stay < 1.0) {
        out.reward[s] = (r + gamma * x) / (1.0 - stay);
        out.risk[s] = (u + gamma * y) / (1.0 - stay);
      } else if (r != 0.0) {
        throw singular();
      }  // else absorbing with reward 0: value 0
      continue;
    }
    // A cyclic component: (I − γP_CC)(x, y) = (r + γP_C,out x_out, u + γP_C,out y_out).
    const auto size = static_cast<int>(last - first);
    for (std::size_t i = first; i < last; ++i) local[c.order[i]] = static_cast<int>(i - first);
    entries.clear();
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, 2);
    for (std::size_t i = first; i < last; ++i) {
      const state_index s = c.order[i];
      const int row = static_cast<int>(i - first);
      real r = 0.0;
      bool absorbing = gamma == 1.0;
      for (auto [a, w] : pi.distribution(s)) {
        r += w * m.reward(s, a);
        for (auto [t, p] : m.transition(s, a))
          if (p > 0.0 && t != s) absorbing = false;
      }
      entries.emplace_back(row, row, 1.0);
      if (absorbing && r == 0.0) continue;
      rhs(row, 0) = r;
      for (auto [a, w] : pi.distribution(s))
        for (auto [t, p] : m.transition(s, a)) {
          if (!(p > 0.0)) continue;
          if (unsafe.contains(t)) rhs(row, 1) += w * p;
          else if (local[t] >= 0) entries.emplace_back(row, local[t], -gamma * w * p);
          else rhs(row, 0) += gamma * w * p * out.reward[t], rhs(row, 1) += gamma * w * p * out.risk[t];
        }
    }
    Eigen::SparseMatrix<real> a(size, size);
    a.setFromTriplets(entries.begin(), entries.end());
    a.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<real>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(a);
    if (lu.info() != Eigen::Success) throw singular();
    const Eigen::MatrixXd x = lu.solve(rhs);
    for (std::size_t i = first; i < last; ++i) {
      const state_index s = c.order[i];
      out.reward[s] = x(static_cast<int>(i - first), 0);
      out.risk[s] = x(static_cast<int>(i - first), 1);
      local[s] = -1;
    }
  }
  for (auto [s, p] : start) out.reward_at_start += p * out.reward[s], out.risk_at_start += p * out.risk[s];
  return out;
}

/// `solve_relaxed` on the components of `m` (computed here; pass them when solving repeatedly).
template <Mdp M>
relaxed_solution solve_relaxed(const M& m, const state_set& unsafe, real lambda, real gamma, real tol,
                               std::size_t max_sweeps, const std::vector<char>* allowed = nullptr,
                               std::vector<real> values = {}) {
  return solve_relaxed(m, unsafe, components_of(m, unsafe), lambda, gamma, tol, max_sweeps, allowed, std::move(values));
}

/// `evaluate_risk_reward` on the components of `m` (computed here).
template <Mdp M>
policy_evaluation_result evaluate_risk_reward(const M& m, const randomised_policy& pi, const state_set& unsafe,
                                              real gamma, const sparse_distribution& start) {
  return evaluate_risk_reward(m, pi, unsafe, gamma, start, components_of(m, unsafe));
}

/// A relaxed policy and its exact evaluation.
struct candidate {
  deterministic_policy policy;
  policy_evaluation_result eval;
  real lambda = 0.0;
  std::vector<real> values;  ///< of the relaxed problem, to warm-start the next one
};

/// What the outer search of constrained synthesis reaches the model through: relaxed solves and
/// evaluations over one partition, at one discount and tolerance, counted.
template <Mdp M>
struct relaxation {
  const M& m;
  const state_set& unsafe;
  mdp_components parts;
  sparse_distribution start;
  real gamma = 1.0, tol = 1e-10;
  std::size_t max_sweeps = 1'000'000;
  std::size_t solves = 0, evaluations = 0, sweeps = 0;
  bool converged = true;  ///< every relaxed solve so far

  /// π_λ, warm-started from `warm` (Gauss–Seidel converges to the same fixed point from any start,
  /// in fewer sweeps from a close one), evaluated exactly.
  candidate solve(real lambda, std::vector<real> warm = {}) {
    relaxed_solution sol = solve_relaxed(m, unsafe, parts, lambda, gamma, tol, max_sweeps, nullptr, std::move(warm));
    ++solves;
    sweeps += sol.sweeps;
    converged = converged && sol.converged;
    candidate c{std::move(sol.policy), {}, lambda, std::move(sol.values)};
    c.eval = evaluate(randomised_policy(c.policy));
    return c;
  }
  policy_evaluation_result evaluate(const randomised_policy& pi) {
    ++evaluations;
    return evaluate_risk_reward(m, pi, unsafe, gamma, start, parts);
  }
};

}  // namespace dtplan::detail
