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
/// ## Solving each step: one topological pass
/// The strongly connected components of the MDP's graph (the successors under every action; unsafe
/// states end the run) are computed once, by Tarjan's algorithm, and every relaxed solve and every
/// policy evaluation walks them sinks first. A one-state component is solved exactly: the value of
/// action a is (c_a + γΣ_{t≠s} p(t)V(t)) / (1 − γ p(s)), the max over actions is the state's value
/// (a fixed point of the one-state Bellman equation). A larger component is solved by Gauss–Seidel
/// sweeps restricted to it (relaxed problems) or by a sparse LU of its rows alone (evaluations).
/// On the catch task the time index makes the graph acyclic apart from absorbing states, so each
/// relaxed solve and each evaluation is one exact pass over the transitions.
/// The plain method (Gauss–Seidel over all states, one sparse LU of I − γP_π per evaluation) is the same
/// code on one block of all states (`detail::solve_constrained_over` with `mdp_components::single_block`),
/// measured against this one in benchmarks/synthesis.cpp.
///
/// Every candidate policy is evaluated exactly, and the final one is checked by the verifier
/// (`check` on `induce(m, π)`). The inner solves are in detail/lagrangian_relaxation.hpp, Pmin in min_risk.hpp.
/// Complexity: O(nnz) to build the components; per relaxed solve O(nnz) on acyclic parts and
/// O(sweeps · nnz_C) on a cyclic component C; O(log) solves for the bisections.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/detail/lagrangian_relaxation.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/min_risk.hpp>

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
  std::size_t sweeps = 0;  ///< Gauss–Seidel sweeps of all relaxed solves (of their slowest component)
  std::size_t cyclic_components = 0, largest_component = 0;  ///< of the MDP's graph
  double time_s = 0.0;
};

namespace detail {

/// The discount, after the checks every entry point makes (ε a probability, γ ∈ (0, 1], `unsafe` sized).
template <Mdp M>
real constrained_discount(const M& m, const state_set& unsafe, const constrained_options& o) {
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
  return gamma;
}

/// max_π [J_R − λ(J_U − ε)] at the candidate's λ: an upper bound on the constrained optimum (weak duality).
inline real dual_value(const candidate& c, real epsilon) {
  return c.eval.reward_at_start - c.lambda * (c.eval.risk_at_start - epsilon);
}

/// The first multiplier, from the scale of the rewards up by factors of 4, whose relaxed policy meets ε;
/// `lo` ends as the last one that did not. None when only the lexicographic limit (λ → ∞) meets ε.
template <Mdp M>
std::optional<candidate> bracket_multiplier(relaxation<M>& relax, candidate& lo, real epsilon) {
  real scale = 1.0;
  for (state_index s = 0; s < relax.m.num_states(); ++s)
    for (action_index a = 0; a < relax.m.num_actions(); ++a) scale = std::max(scale, std::abs(relax.m.reward(s, a)));
  for (real lambda = scale; lambda < scale * 1e15; lambda *= 4) {
    candidate c = relax.solve(lambda, lo.values);
    if (c.eval.risk_at_start <= epsilon) return c;
    lo = std::move(c);
  }
  return std::nullopt;
}

/// Bisection on λ between `lo` (risk > ε) and `hi` (risk ≤ ε), until the two are close relative to λ_hi
/// or their policies agree.
template <Mdp M>
void bisect_multiplier(relaxation<M>& relax, candidate& lo, candidate& hi, const constrained_options& o) {
  for (std::size_t i = 0; i < o.max_bisections && std::isfinite(hi.lambda); ++i) {
    if (hi.lambda - lo.lambda <= o.bisection_tolerance * hi.lambda) break;
    if (lo.policy == hi.policy) break;
    candidate c = relax.solve(lo.lambda + (hi.lambda - lo.lambda) / 2, hi.values);
    if (c.eval.risk_at_start <= o.epsilon) hi = std::move(c);
    else lo = std::move(c);
  }
}

/// The one state randomised between π_lo's action and π_hi's, with the policy elsewhere.
struct mixing_site {
  deterministic_policy base;
  state_index state = 0;
  action_index low = 0, high = 0;  ///< π_lo's and π_hi's action there

  /// The policy taking `low` with probability q at `state`.
  [[nodiscard]] randomised_policy mixed(real q) const {
    const std::size_t n = base.num_states();
    std::vector<sparse_distribution> rows;
    rows.reserve(n);
    for (state_index s = 0; s < n; ++s) {
      if (s != state || q <= 0.0) rows.push_back(sparse_distribution::point(base[s]));
      else if (q >= 1.0) rows.push_back(sparse_distribution::point(low));
      else {
        sparse_distribution d;
        d.add(high, 1.0 - q);
        d.add(low, q);
        rows.push_back(std::move(d));
      }
    }
    return randomised_policy(std::move(rows));
  }
};

/// Among the hybrids that take π_lo's action on the first j of the states `differ` where the two policies
/// differ (π_hi's elsewhere), bisection on j for the step where the risk crosses ε.
template <Mdp M>
mixing_site find_mixing_state(relaxation<M>& relax, const deterministic_policy& lo, const deterministic_policy& hi,
                              const std::vector<state_index>& differ, real epsilon) {
  auto hybrid = [&](std::size_t j) {
    deterministic_policy p = hi;
    for (std::size_t i = 0; i < j; ++i) p.set(differ[i], lo[differ[i]]);
    return p;
  };
  std::size_t a = 0, b = differ.size();  // risk(a) ≤ ε < risk(b)
  while (b - a > 1) {
    const std::size_t mid = a + (b - a) / 2;
    if (relax.evaluate(randomised_policy(hybrid(mid))).risk_at_start <= epsilon) a = mid;
    else b = mid;
  }
  const state_index s = differ[a];
  return {hybrid(a), s, lo[s], hi[s]};
}

/// The probability q of π_lo's action at the mixing state that makes the risk ε. The risk is
/// linear-fractional in q, (α + βq)/(1 + δq): q = 0, 1/2, 1 give it in closed form; rounding may leave
/// risk(q) a hair above ε, and bisection between 0 and q then finds a feasible q (a relative excess
/// of 1e-12 is rounding, and accepted).
template <Mdp M>
real mixing_probability(relaxation<M>& relax, const mixing_site& site, real epsilon) {
  auto risk = [&](real q) { return relax.evaluate(site.mixed(q)).risk_at_start; };
  const real r0 = risk(0.0), r1 = risk(1.0), rh = risk(0.5);
  const real delta = std::abs(rh - r1) > 0.0 ? (r1 + r0 - 2 * rh) / (rh - r1) : 0.0;
  const real beta = r1 - r0 + r1 * delta;
  const real denom = beta - epsilon * delta;
  real q = denom != 0.0 ? (epsilon - r0) / denom : 0.0;
  if (!(q >= 0.0 && q <= 1.0)) q = 0.0;
  if (risk(q) <= epsilon * (1 + 1e-12)) return q;
  real q_lo = 0.0, q_hi = q;
  for (int i = 0; i < 60; ++i) {
    const real mid = q_lo + (q_hi - q_lo) / 2;
    if (risk(mid) <= epsilon) q_lo = mid;
    else q_hi = mid;
  }
  return q_lo;
}

/// The answer `p`: evaluated exactly, checked by the verifier, and the solve counts and time recorded.
template <Mdp M>
constrained_result finish(relaxation<M>& relax, constrained_result r, randomised_policy p, const constrained_options& o,
                          std::chrono::steady_clock::time_point start_time) {
  const policy_evaluation_result e = relax.evaluate(p);
  r.reward = e.reward_at_start;
  r.risk = e.risk_at_start;
  const state_set& unsafe = relax.unsafe;
  const std::vector<state_label> labels{{o.unsafe_label, [&unsafe](state_index s) { return unsafe.contains(s); }}};
  verify_options copt;
  copt.precision = 1e-12;
  const check_result c = check(induce(relax.m, p, labels), "P=? [ F \"" + o.unsafe_label + "\" ]", copt);
  r.checked_risk = c.value;
  r.checked_risk_error = c.error_bound;
  r.meets_epsilon = c.value + c.error_bound <= o.epsilon * (1 + 1e-9) + 2 * copt.precision;
  r.policy = std::move(p);
  r.relaxed_solves = relax.solves;
  r.evaluations = relax.evaluations;
  r.sweeps = relax.sweeps;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return r;
}

/// `solve_constrained` with the relaxed solves and evaluations walking `parts` (the MDP's components,
/// or `mdp_components::single_block` for the plain method).
template <Mdp M>
[[nodiscard]] constrained_result solve_constrained_over(const M& m, const state_set& unsafe, const constrained_options& o,
                                                        mdp_components parts) {
  const auto start_time = std::chrono::steady_clock::now();
  const real gamma = constrained_discount(m, unsafe, o);
  constrained_result r;
  r.cyclic_components = parts.cyclic;
  r.largest_component = parts.largest;
  relaxation<M> relax{m, unsafe, std::move(parts), start_distribution(m), gamma, o.precision, o.max_sweeps};
  const min_risk_result least = min_risk(m, unsafe, o.precision);
  r.min_risk = least.value;
  // A relaxed solve that hit its sweep limit names the result, unless infeasibility is proved.
  auto done = [&](constrained_status s, randomised_policy p) {
    r.status = relax.converged || s == constrained_status::infeasible ? s : constrained_status::iteration_limit;
    return finish(relax, std::move(r), std::move(p), o, start_time);
  };

  candidate lo = relax.solve(0.0);
  if (lo.eval.risk_at_start <= o.epsilon) {
    r.feasible_policy = r.infeasible_policy = lo.policy;
    r.upper_bound = lo.eval.reward_at_start;
    return done(constrained_status::unconstrained, randomised_policy(lo.policy));
  }
  if (least.value - least.error_bound > o.epsilon) {  // proved: even the least risk is above ε
    r.feasible_policy = r.infeasible_policy = least.policy;
    return done(constrained_status::infeasible, randomised_policy(least.policy));
  }
  std::optional<candidate> bracket = bracket_multiplier(relax, lo, o.epsilon);
  // Only the lexicographic limit meets ε (Pmin = ε): take the risk-minimising policy.
  candidate hi = bracket ? std::move(*bracket)
                         : candidate{least.policy, relax.evaluate(randomised_policy(least.policy)),
                                     std::numeric_limits<real>::infinity(), {}};
  bisect_multiplier(relax, lo, hi, o);
  r.lambda_low = lo.lambda;
  r.lambda_high = hi.lambda;
  r.feasible_policy = hi.policy;
  r.infeasible_policy = lo.policy;
  r.upper_bound = std::min(dual_value(lo, o.epsilon),
                           std::isfinite(hi.lambda) ? dual_value(hi, o.epsilon) : std::numeric_limits<real>::infinity());
  std::vector<state_index> differ;
  for (state_index s = 0; s < m.num_states(); ++s)
    if (lo.policy[s] != hi.policy[s]) differ.push_back(s);
  // At risk exactly ε, or π_lo = π_hi (the lexicographic limit): nothing to mix; meets_epsilon tells.
  if (hi.eval.risk_at_start == o.epsilon || differ.empty())
    return done(constrained_status::constrained, randomised_policy(hi.policy));
  const mixing_site site = find_mixing_state(relax, lo.policy, hi.policy, differ, o.epsilon);
  const real q = mixing_probability(relax, site, o.epsilon);
  r.mixing_state = site.state;
  r.mixing_probability = q;
  return done(constrained_status::constrained, site.mixed(q));
}

}  // namespace detail

/// Max expected reward subject to P(F unsafe) ≤ ε (see the file comment).
/// \tparam M any `Mdp`; states in `unsafe` end the run.
/// Throws `error` for an ε outside [0, 1], a discount outside (0, 1], a wrong-sized set, or (γ = 1)
/// a policy that never stops.
template <Mdp M>
[[nodiscard]] constrained_result solve_constrained(const M& m, const state_set& unsafe, const constrained_options& o = {}) {
  (void)detail::constrained_discount(m, unsafe, o);  // before the components read `unsafe`
  return detail::solve_constrained_over(m, unsafe, o, detail::components_of(m, unsafe));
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
