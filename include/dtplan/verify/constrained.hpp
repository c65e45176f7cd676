#pragma once
/// \file
/// Safety-constrained synthesis: the policy that maximises expected reward subject to
/// P(F unsafe) ≤ ε, computed directly; the least achievable P(F unsafe) (Pmin); the trade-off curve.
///
/// ## The criterion
/// A run stops when it enters an unsafe state (those states are treated as absorbing with value 0,
/// as the catch task's unsafe terminations are). The objective is J_R(π) = E_π[Σ_t γ^t R(s_t, a_t)]
/// up to that point and the risk is J_U(π) = E_π[γ^(T−1)·1{T < ∞}], T the step that enters an unsafe
/// state. With γ = 1 — the default, and what the verifier checks — J_U is exactly P(F unsafe) and J_R
/// the expected total reward; every policy must then reach an absorbing state with probability 1
/// (true of the catch task, whose time index grows). With γ < 1 (`discount`) the constraint is on the
/// discounted risk, which is at most P(F unsafe): the result reports the verifier's P(F unsafe) beside it.
///
/// ## Method: Lagrangian relaxation (Altman, *Constrained Markov Decision Processes*, 1999; Beutler & Ross 1985)
/// For a multiplier λ ≥ 0 the relaxed problem max_π J_R − λ·J_U is an ordinary MDP (a penalty λ on every
/// transition into an unsafe state), solved by Gauss–Seidel value iteration; its optimal deterministic
/// policy π_λ has risk non-increasing in λ. Bisection on λ brackets the constraint between λ_lo
/// (π_lo: risk > ε) and λ_hi (π_hi: risk ≤ ε). The optimum of the constrained problem is a stationary
/// policy that randomises in at most one state between two policies optimal for the same λ*: the
/// hybrids that take π_lo's action on the first j states where the two differ and π_hi's elsewhere are
/// searched (bisection on j, risk(0) ≤ ε < risk(|D|)) for the step where the risk crosses ε, and that
/// one state is randomised with the probability q that makes the risk exactly ε (the risk is a
/// linear-fractional function of q: three evaluations give q in closed form, then checked).
/// Weak duality gives a certificate: for every λ ≥ 0, max_π [J_R − λ(J_U − ε)] ≥ the constrained
/// optimum; `upper_bound` is the smallest such value over the bracketing multipliers, so
/// `upper_bound − reward` bounds the distance from optimal (up to the inner solves' tolerance).
///
/// ## Solving each step: one topological pass (`constrained_method::topological`, the default)
/// The strongly connected components of the MDP's graph (the successors under every action; unsafe
/// states end the run) are computed once, by Tarjan's algorithm, and every relaxed solve and every
/// policy evaluation walks them sinks first. A one-state component is solved exactly: the value of
/// action a is (c_a + γΣ_{t≠s} p(t)V(t)) / (1 − γ p(s)), the max over actions is the state's value
/// (a fixed point of the one-state Bellman equation). A larger component is solved by Gauss–Seidel
/// sweeps restricted to it (relaxed problems) or by a sparse LU of its rows alone (evaluations).
/// On the catch task the time index makes the graph acyclic apart from absorbing states, so each
/// relaxed solve and each evaluation is one exact pass over the transitions.
/// `constrained_method::global` keeps the plain method (Gauss–Seidel over all states, one sparse LU
/// of I − γP_π per evaluation) as a baseline.
///
/// Every candidate policy is evaluated exactly, and the final one is checked by the verifier
/// (`check` on `induce(m, π)`).
/// Complexity: O(nnz) to build the components; per relaxed solve O(nnz) on acyclic parts and
/// O(sweeps · nnz_C) on a cyclic component C; O(log) solves for the bisections.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/induced_dtmc.hpp>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// How relaxed problems and policy evaluations are solved (see the file comment).
enum class constrained_method {
  topological,  ///< SCCs of the MDP once; exact on one-state components, iterative / LU per component
  global,       ///< Gauss–Seidel over all states; one sparse LU of I − γP_π per evaluation (baseline)
};

struct constrained_options {
  real epsilon = 0.01;                ///< the bound on P(F unsafe)
  std::optional<real> discount{};     ///< γ of objective and risk; default 1 (see the file comment)
  real precision = 1e-10;             ///< of the relaxed solves (max change of a sweep) and of Pmin
  std::size_t max_bisections = 60;    ///< on the multiplier
  /// Bisection on the multiplier stops when λ_hi − λ_lo ≤ this · λ_hi: the two policies are then
  /// optimal for nearly the same λ, and their mixture is within `upper_bound − reward` of optimal.
  real bisection_tolerance = 1e-9;
  std::size_t max_sweeps = 1'000'000; ///< per relaxed solve
  std::string unsafe_label = "unsafe";  ///< the label name used for the verifier's check
  constrained_method method = constrained_method::topological;
};

enum class constrained_status {
  unconstrained,  ///< the reward-optimal policy already meets ε: it is the answer
  constrained,    ///< the constraint is active: a randomised mixture with risk ε (within rounding)
  infeasible,     ///< Pmin > ε: no policy meets ε; `policy` is the risk-minimising one
  iteration_limit,  ///< a relaxed solve hit max_sweeps (γ = 1 with a policy that never stops?)
};

[[nodiscard]] inline const char* to_string(constrained_status s) {
  switch (s) {
    case constrained_status::unconstrained: return "unconstrained";
    case constrained_status::constrained: return "constrained";
    case constrained_status::infeasible: return "infeasible";
    case constrained_status::iteration_limit: return "iteration_limit";
  }
  return "";
}

/// The least achievable risk (Pmin(F unsafe), γ = 1) and a policy that achieves it.
struct min_risk_result {
  real value = 0.0;                 ///< at the initial distribution (midpoint of the bounds)
  real error_bound = 0.0;
  std::vector<real> lower, upper;   ///< per state, sound
  deterministic_policy policy;
  std::size_t iterations = 0;
};

struct constrained_result {
  constrained_status status = constrained_status::unconstrained;
  randomised_policy policy;              ///< the answer
  deterministic_policy feasible_policy;    ///< π_hi (risk ≤ ε), or π_0 when unconstrained
  deterministic_policy infeasible_policy;  ///< π_lo (risk > ε), or π_0
  real lambda_low = 0.0, lambda_high = 0.0;
  std::optional<state_index> mixing_state;  ///< the one randomised state
  real mixing_probability = 0.0;            ///< probability of π_lo's action there
  real reward = 0.0;       ///< J_R(policy) at the initial distribution (exact evaluation)
  real risk = 0.0;         ///< J_U(policy), the constrained quantity (exact evaluation)
  real checked_risk = 0.0; ///< P(F unsafe) of `policy` by the verifier
  real checked_risk_error = 0.0;
  /// The verifier proves P(F unsafe) ≤ ε on the unfavourable end: checked_risk + checked_risk_error ≤
  /// ε(1 + 1e-9) + 2e-12, the allowance being the rounding of a mixture built to risk exactly ε (relative)
  /// and twice the check's precision 1e-12 (a risk of exactly ε, checked to δ, may show up to ε + 2δ).
  bool meets_epsilon = false;
  real upper_bound = std::numeric_limits<real>::infinity();  ///< dual bound on the constrained optimum
  real min_risk = 0.0;     ///< Pmin(F unsafe)
  std::size_t relaxed_solves = 0, evaluations = 0;
  std::size_t sweeps = 0;  ///< Gauss–Seidel sweeps of all relaxed solves (topological: of their slowest component)
  std::size_t cyclic_components = 0, largest_component = 0;  ///< of the MDP's graph (topological method)
  double time_s = 0.0;
};

namespace detail {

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
/// `allowed`, when given, masks (s, a) pairs (row s·|A| + a); a state with no allowed action keeps all.
/// Gauss–Seidel sweeps from `values` until the largest change ≤ tol. Ties go to the lowest action.
struct relaxed_solution {
  deterministic_policy policy;
  std::vector<real> values;
  std::size_t sweeps = 0;
  bool converged = false;
};

template <Mdp M>
relaxed_solution solve_relaxed(const M& m, const state_set& unsafe, real lambda, real gamma, real tol,
                               std::size_t max_sweeps, const std::vector<char>* allowed = nullptr,
                               std::vector<real> values = {}) {
  const std::size_t n = m.num_states();
  const std::size_t na = m.num_actions();
  relaxed_solution out;
  out.values = values.size() == n ? std::move(values) : std::vector<real>(n, 0.0);
  std::vector<action_index> act(n, 0);
  for (state_index s = 0; s < n; ++s)
    if (unsafe.contains(s)) out.values[s] = 0.0;
  auto ok = [&](state_index s, action_index a) { return !allowed || (*allowed)[s * na + a]; };
  std::vector<char> any_allowed(n, 1);
  if (allowed)
    for (state_index s = 0; s < n; ++s) {
      any_allowed[s] = 0;
      for (action_index a = 0; a < na; ++a) any_allowed[s] |= (*allowed)[s * na + a];
    }
  for (out.sweeps = 0; out.sweeps < max_sweeps;) {
    ++out.sweeps;
    real change = 0.0;
    for (state_index s = 0; s < n; ++s) {
      if (unsafe.contains(s)) continue;
      real best = 0.0;
      action_index best_a = 0;
      bool first = true;
      for (action_index a = 0; a < na; ++a) {
        if (any_allowed[s] && !ok(s, a)) continue;
        real q = m.reward(s, a), into_unsafe = 0.0, future = 0.0;
        for (auto [t, p] : m.transition(s, a)) {
          if (unsafe.contains(t)) into_unsafe += p;
          else future += p * out.values[t];
        }
        q += -lambda * into_unsafe + gamma * future;
        if (first || q > best + 1e-12 * std::max(1.0, std::abs(best))) best = q, best_a = a, first = false;
      }
      change = std::max(change, std::abs(best - out.values[s]));
      out.values[s] = best;
      act[s] = best_a;
    }
    if (change <= tol * std::max(1.0, lambda)) {
      out.converged = true;
      break;
    }
  }
  out.policy = deterministic_policy(std::move(act));
  return out;
}

/// Exact J_R and J_U of a (randomised) policy at every state: one sparse LU of I − γP_π on the
/// states outside `unsafe`, two right-hand sides.
struct policy_evaluation_result {
  std::vector<real> reward, risk;
  real reward_at_start = 0.0, risk_at_start = 0.0;
};

template <Mdp M>
policy_evaluation_result evaluate_risk_reward(const M& m, const randomised_policy& pi, const state_set& unsafe,
                                              real gamma, const sparse_distribution& start) {
  const std::size_t n = m.num_states();
  std::vector<Eigen::Triplet<real, int>> entries;
  entries.reserve(n * 8);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), 2);
  for (state_index s = 0; s < n; ++s) {
    entries.emplace_back(static_cast<int>(s), static_cast<int>(s), 1.0);
    if (unsafe.contains(s)) continue;
    // An absorbing zero-reward state under π has value 0 (its row would be singular with γ = 1).
    bool absorbing = gamma == 1.0;
    real r = 0.0;
    for (auto [a, w] : pi.distribution(s)) {
      r += w * m.reward(s, a);
      for (auto [t, p] : m.transition(s, a))
        if (p > 0.0 && t != s) absorbing = false;
    }
    if (absorbing && r == 0.0) continue;
    rhs(s, 0) = r;
    for (auto [a, w] : pi.distribution(s))
      for (auto [t, p] : m.transition(s, a)) {
        if (!(p > 0.0)) continue;
        if (unsafe.contains(t)) rhs(s, 1) += w * p;
        else entries.emplace_back(static_cast<int>(s), static_cast<int>(t), -gamma * w * p);
      }
  }
  Eigen::SparseMatrix<real> a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<real>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success)
    throw error({.message = "constrained synthesis: a policy's evaluation system I − γP is singular",
                 .found = lu.lastErrorMessage(),
                 .hint = "with discount 1 every policy must stop (reach an absorbing or unsafe state) with probability 1; "
                         "set a discount below 1"});
  const Eigen::MatrixXd x = lu.solve(rhs);
  policy_evaluation_result out;
  out.reward.assign(x.col(0).data(), x.col(0).data() + n);
  out.risk.assign(x.col(1).data(), x.col(1).data() + n);
  for (auto [s, p] : start) out.reward_at_start += p * out.reward[s], out.risk_at_start += p * out.risk[s];
  return out;
}

/// The strongly connected components of an MDP's graph (an edge s → t when some action reaches t
/// from s; unsafe states are left out, as they end the run), sinks first: every edge leaves a
/// component for an earlier one. Tarjan's algorithm, iterative.
struct mdp_components {
  std::vector<state_index> order;      ///< the safe states, component by component
  std::vector<std::size_t> bounds{0};  ///< component c is order[bounds[c], bounds[c + 1])
  std::size_t cyclic = 0;              ///< components of more than one state
  std::size_t largest = 0;             ///< states of the largest component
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

/// `solve_relaxed` component by component (see the file comment): exact on one-state components,
/// Gauss–Seidel sweeps inside larger ones (`sweeps` counts the sweeps of the slowest one).
template <Mdp M>
relaxed_solution solve_relaxed_ordered(const M& m, const state_set& unsafe, const mdp_components& c, real lambda,
                                       real gamma, real tol, std::size_t max_sweeps,
                                       const std::vector<char>* allowed = nullptr, std::vector<real> values = {}) {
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

/// `evaluate_risk_reward` component by component: exact divisions on one-state components, a sparse
/// LU of the component's rows on larger ones.
template <Mdp M>
policy_evaluation_result evaluate_ordered(const M& m, const randomised_policy& pi, const state_set& unsafe, real gamma,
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

}  // namespace detail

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

/// Max expected reward subject to P(F unsafe) ≤ ε (see the file comment).
/// \tparam M any `Mdp`; states in `unsafe` end the run.
/// Throws `error` for an ε outside [0, 1], a discount outside (0, 1], a wrong-sized set, or (γ = 1)
/// a policy that never stops.
template <Mdp M>
[[nodiscard]] constrained_result solve_constrained(const M& m, const state_set& unsafe, const constrained_options& o = {}) {
  const auto start_time = std::chrono::steady_clock::now();
  const std::size_t n = m.num_states();
  if (unsafe.size() != n)
    throw error({.message = "constrained synthesis: the unsafe set does not fit the model",
                 .expected = std::to_string(n) + " states", .found = std::to_string(unsafe.size())});
  if (!(o.epsilon >= 0.0 && o.epsilon <= 1.0))
    throw error({.message = "constrained synthesis: epsilon must be a probability", .expected = "a value in [0, 1]",
                 .found = pctl::detail::number_text(o.epsilon)});
  const real gamma = o.discount.value_or(1.0);
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw error({.message = "constrained synthesis: invalid discount", .expected = "a value in (0, 1]",
                 .found = pctl::detail::number_text(gamma)});
  const sparse_distribution start = detail::start_distribution(m);
  constrained_result r;
  const min_risk_result least = min_risk(m, unsafe, o.precision);
  r.min_risk = least.value;

  struct candidate {
    deterministic_policy policy;
    detail::policy_evaluation_result eval;
    real lambda = 0.0;
    std::vector<real> values;  ///< of the relaxed problem, to warm-start the next one
  };
  // Warm start (topological method): the relaxed values at a bracketing multiplier solved before;
  // Gauss–Seidel converges to the same fixed point from any start, in fewer sweeps from a close one.

  const bool ordered = o.method == constrained_method::topological;
  const detail::mdp_components comps = ordered ? detail::components_of(m, unsafe) : detail::mdp_components{};
  r.cyclic_components = comps.cyclic;
  r.largest_component = comps.largest;
  std::vector<real> warm;
  auto relaxed = [&](real lambda) {
    auto sol = ordered ? detail::solve_relaxed_ordered(m, unsafe, comps, lambda, gamma, o.precision, o.max_sweeps, nullptr, warm)
                       : detail::solve_relaxed(m, unsafe, lambda, gamma, o.precision, o.max_sweeps, nullptr, {});
    ++r.relaxed_solves;
    r.sweeps += sol.sweeps;
    if (!sol.converged) r.status = constrained_status::iteration_limit;
    candidate c{std::move(sol.policy), {}, lambda, ordered ? std::move(sol.values) : std::vector<real>{}};
    ++r.evaluations;
    c.eval = ordered ? detail::evaluate_ordered(m, randomised_policy(c.policy), unsafe, gamma, start, comps)
                     : detail::evaluate_risk_reward(m, randomised_policy(c.policy), unsafe, gamma, start);
    return c;
  };
  auto evaluate = [&](const randomised_policy& p) {
    ++r.evaluations;
    return ordered ? detail::evaluate_ordered(m, p, unsafe, gamma, start, comps)
                   : detail::evaluate_risk_reward(m, p, unsafe, gamma, start);
  };
  auto dual = [&](const candidate& c) { return c.eval.reward_at_start - c.lambda * (c.eval.risk_at_start - o.epsilon); };
  auto finish = [&](randomised_policy p) {
    const auto e = evaluate(p);
    r.reward = e.reward_at_start;
    r.risk = e.risk_at_start;
    state_set unsafe_copy = unsafe;
    const std::vector<state_label> labels{{o.unsafe_label, [&unsafe_copy](state_index s) { return unsafe_copy.contains(s); }}};
    auto chain = induce(m, p, labels);
    verify_options copt;
    copt.precision = 1e-12;
    const check_result c = check(chain, "P=? [ F \"" + o.unsafe_label + "\" ]", copt);
    r.checked_risk = c.value;
    r.checked_risk_error = c.error_bound;
    r.meets_epsilon = c.value + c.error_bound <= o.epsilon * (1 + 1e-9) + 2 * copt.precision;
    r.policy = std::move(p);
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    return r;
  };

  candidate lo = relaxed(0.0);
  if (lo.eval.risk_at_start <= o.epsilon) {
    if (r.status != constrained_status::iteration_limit) r.status = constrained_status::unconstrained;
    r.feasible_policy = r.infeasible_policy = lo.policy;
    r.upper_bound = lo.eval.reward_at_start;
    return finish(randomised_policy(lo.policy));
  }
  if (least.value - least.error_bound > o.epsilon) {  // proved: even the least risk is above ε
    r.status = constrained_status::infeasible;
    r.feasible_policy = r.infeasible_policy = least.policy;
    return finish(randomised_policy(least.policy));
  }
  // A feasible multiplier: grow λ from the scale of the rewards.
  real scale = 1.0;
  for (state_index s = 0; s < n; ++s)
    for (action_index a = 0; a < m.num_actions(); ++a) scale = std::max(scale, std::abs(m.reward(s, a)));
  std::optional<candidate> hi;
  for (real lambda = scale; lambda < scale * 1e15; lambda *= 4) {
    warm = lo.values;
    candidate c = relaxed(lambda);
    if (c.eval.risk_at_start <= o.epsilon) {
      hi = std::move(c);
      break;
    }
    lo = std::move(c);
  }
  if (!hi) {
    // Only the lexicographic limit meets ε (Pmin = ε): take the risk-minimising policy.
    const min_risk_result mr = min_risk(m, unsafe, o.precision);
    hi = candidate{mr.policy, evaluate(randomised_policy(mr.policy)), std::numeric_limits<real>::infinity()};
  }
  for (std::size_t i = 0; i < o.max_bisections && std::isfinite(hi->lambda); ++i) {
    if (hi->lambda - lo.lambda <= o.bisection_tolerance * hi->lambda) break;
    if (lo.policy == hi->policy) break;
    warm = hi->values;
    candidate c = relaxed(lo.lambda + (hi->lambda - lo.lambda) / 2);
    if (c.eval.risk_at_start <= o.epsilon) hi = std::move(c);
    else lo = std::move(c);
  }
  r.lambda_low = lo.lambda;
  r.lambda_high = hi->lambda;
  r.feasible_policy = hi->policy;
  r.infeasible_policy = lo.policy;
  r.upper_bound = std::min(dual(lo), std::isfinite(hi->lambda) ? dual(*hi) : std::numeric_limits<real>::infinity());
  if (hi->eval.risk_at_start == o.epsilon) {
    if (r.status != constrained_status::iteration_limit) r.status = constrained_status::constrained;
    return finish(randomised_policy(hi->policy));
  }

  // Hybrids: π_lo's action on the first j differing states, π_hi's elsewhere.
  std::vector<state_index> differ;
  for (state_index s = 0; s < n; ++s)
    if (lo.policy[s] != hi->policy[s]) differ.push_back(s);
  if (differ.empty()) {  // π_lo = π_hi (the lexicographic limit): nothing to mix; meets_epsilon tells
    if (r.status != constrained_status::iteration_limit) r.status = constrained_status::constrained;
    return finish(randomised_policy(hi->policy));
  }
  auto hybrid = [&](std::size_t j) {
    deterministic_policy p = hi->policy;
    for (std::size_t i = 0; i < j; ++i) p.set(differ[i], lo.policy[differ[i]]);
    return p;
  };
  std::size_t a = 0, b = differ.size();  // risk(a) ≤ ε < risk(b)
  while (b - a > 1) {
    const std::size_t mid = a + (b - a) / 2;
    if (evaluate(randomised_policy(hybrid(mid))).risk_at_start <= o.epsilon) a = mid;
    else b = mid;
  }
  const deterministic_policy base = hybrid(a);
  const state_index s_mix = differ[a];
  const action_index a_lo = lo.policy[s_mix], a_hi = hi->policy[s_mix];
  auto mixed = [&](real q) {
    std::vector<sparse_distribution> rows;
    rows.reserve(n);
    for (state_index s = 0; s < n; ++s) {
      if (s != s_mix || q <= 0.0) rows.push_back(sparse_distribution::point(base[s]));
      else if (q >= 1.0) rows.push_back(sparse_distribution::point(a_lo));
      else {
        sparse_distribution d;
        d.add(a_hi, 1.0 - q);
        d.add(a_lo, q);
        rows.push_back(std::move(d));
      }
    }
    return randomised_policy(std::move(rows));
  };
  // risk(q) = (α + βq)/(1 + δq): from q = 0, 1/2, 1 solve risk(q) = ε in closed form.
  const real r0 = evaluate(mixed(0.0)).risk_at_start, r1 = evaluate(mixed(1.0)).risk_at_start;
  const real rh = evaluate(mixed(0.5)).risk_at_start;
  real q = 0.0;
  {
    const real delta = std::abs(rh - r1) > 0.0 ? (r1 + r0 - 2 * rh) / (rh - r1) : 0.0;
    const real beta = r1 - r0 + r1 * delta;
    const real denom = beta - o.epsilon * delta;
    q = denom != 0.0 ? (o.epsilon - r0) / denom : 0.0;
    if (!(q >= 0.0 && q <= 1.0)) q = 0.0;
  }
  // Rounding may put risk(q) a hair above ε: bisect between 0 and q for a feasible q
  // (a relative excess of 1e-12 is rounding, and accepted).
  real q_lo = 0.0, q_hi = q;
  if (evaluate(mixed(q)).risk_at_start > o.epsilon * (1 + 1e-12)) {
    for (int i = 0; i < 60; ++i) {
      const real mid = q_lo + (q_hi - q_lo) / 2;
      if (evaluate(mixed(mid)).risk_at_start <= o.epsilon) q_lo = mid;
      else q_hi = mid;
    }
    q = q_lo;
  }
  if (r.status != constrained_status::iteration_limit) r.status = constrained_status::constrained;
  r.mixing_state = s_mix;
  r.mixing_probability = q;
  return finish(mixed(q));
}

/// One point of the reward–risk trade-off.
struct tradeoff_point {
  real epsilon = 0.0;
  real reward = 0.0;
  real risk = 0.0;          ///< checked by the verifier
  constrained_status status = constrained_status::unconstrained;
};

/// `solve_constrained` for each ε of a grid: the reward–risk trade-off curve.
template <Mdp M>
[[nodiscard]] std::vector<tradeoff_point> tradeoff_curve(const M& m, const state_set& unsafe, std::span<const real> epsilons,
                                                         constrained_options o = {}) {
  std::vector<tradeoff_point> out;
  for (real e : epsilons) {
    o.epsilon = e;
    const constrained_result r = solve_constrained(m, unsafe, o);
    out.push_back({e, r.reward, r.checked_risk, r.status});
  }
  return out;
}

}  // namespace dtplan
