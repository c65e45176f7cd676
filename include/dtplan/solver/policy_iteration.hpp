#pragma once
/// \file
/// `solve(policy_iteration{...}, m)`: modified policy iteration (k partial-evaluation sweeps per
/// improvement) or classical policy iteration (exact evaluation by sparse LU), with the same sound
/// stopping rule as value iteration.
///
/// Each improvement step is one Jacobi Bellman sweep W = LV that also yields the greedy policy π.
/// McQueen's bounds (proved in value_iteration.hpp) hold for any V, so after every improvement
///     W + γ/(1−γ)·min(W − V) ≤ V* ≤ W + γ/(1−γ)·max(W − V),
/// and the solver stops when the half-width is at most ε, returning the midpoint (error ≤ ε) and π,
/// which is 2ε-optimal as for value iteration. Between improvements, V is moved towards V_π by k in-place
/// sweeps of V ← R_π + γ P_π V (each reads one row per state instead of |A|), or set to V_π exactly.
/// V₀ defaults to min R / (1 − γ), which satisfies LV₀ ≥ V₀, so the iterates increase monotonically to V*
/// (Puterman, Theorem 6.5.5). With exact evaluation, a policy that no longer changes gives W = V,
/// a zero-width interval: V* up to rounding. When rounding keeps that interval wider than ε (ε below the
/// precision of doubles at the model's scale), it stops there with status `iteration_limit` and the bound reached.
///
/// For γ = 1 the solver delegates to `value_iteration`, whose undiscounted rule ends in exact policy
/// iteration when every policy is proper, and reports no guarantee otherwise.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/mdp_solution.hpp>
#include <dtplan/solver/policy_evaluation.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace dtplan {

/// Policy iteration. `solve(policy_iteration{.evaluation_sweeps = 20}, m)`; `.exact_evaluation = true`
/// for classical policy iteration (for models whose sparse LU factorisation fits, up to about 10⁵ states).
struct policy_iteration {
  real epsilon = 1e-6;                     ///< on `converged`, ‖values − V*‖∞ ≤ epsilon
  std::size_t evaluation_sweeps = 20;      ///< k of modified policy iteration
  bool exact_evaluation = false;           ///< evaluate each policy exactly (sparse LU) instead
  std::optional<real> discount{};          ///< overrides `m.discount()` when set
  std::size_t max_iterations = 100'000;    ///< improvement steps
  stop_criteria stop{};                    ///< time / iteration / gap limits
  std::span<const real> initial_values{};  ///< V₀ (empty: min R / (1 − γ))
  progress_callback progress{};            ///< called after every improvement step
};

/// Solves `m` by (modified) policy iteration; see the file comment.
///
/// \tparam M any `Mdp` (CSR fast path for a `TabularMdp`).
/// Complexity per improvement: O(nnz) plus k·O(nnz / |A|) for the partial evaluation, or a sparse LU.
template <Mdp M>
[[nodiscard]] mdp_solution solve(const policy_iteration& cfg, const M& m) {
  const stopwatch clock;
  detail::check_epsilon(cfg.epsilon);
  const real g = detail::checked_discount(cfg.discount, static_cast<real>(m.discount()));
  if (g == 1.0)
    return solve(value_iteration{.epsilon = cfg.epsilon, .discount = g, .stop = cfg.stop,
                                 .initial_values = cfg.initial_values, .progress = cfg.progress},
                 m);
  const std::size_t n = m.num_states();
  const bellman_operator<M> op(m, g);
  const stop_criteria stop = cfg.stop | iteration_limit{cfg.max_iterations};
  const real c = g / (1.0 - g);

  std::vector<real> values;
  if (cfg.initial_values.empty()) {
    real r_min = std::numeric_limits<real>::infinity();
    for (state_index s = 0; s < n; ++s)
      for (action_index a = 0; a < op.num_actions(); ++a) r_min = std::min(r_min, op.reward(s, a));
    values.assign(n, n == 0 ? 0.0 : r_min / (1.0 - g));
  } else {
    values = detail::initial_vector(m, cfg.initial_values);
  }
  std::vector<real> next(n);
  std::vector<action_index> actions(n, 0);
  deterministic_policy pi(n, 0);

  mdp_solution out;
  std::optional<solver_status> status;
  real shift = 0.0;
  for (;;) {
    detail::sweep_stats st = detail::jacobi_sweep(op, values.data(), next.data(), actions.data(), n);
    values.swap(next);
    ++out.iterations;
    if (n == 0) st.d_min = st.d_max = 0.0;
    if (!std::isfinite(st.d_min) || !std::isfinite(st.d_max)) {
      status = solver_status::diverged;
      break;
    }
    out.residual = std::max(std::abs(st.d_min), std::abs(st.d_max));
    const auto [half_width, interval_shift] = detail::mcqueen_interval(st, c, true);
    shift = interval_shift;
    out.bound = half_width;
    if (half_width <= cfg.epsilon) status = solver_status::converged;
    // Exact evaluation of an unchanged policy: W = V up to rounding, nothing more can be gained; the
    // result carries the bound reached (below epsilon only if rounding allows it).
    if (!status && cfg.exact_evaluation && out.iterations > 1 &&
        std::equal(actions.begin(), actions.end(), pi.actions().begin()))
      status = solver_status::iteration_limit;
    const double elapsed = clock.seconds();
    if (!status) status = stop.reached(out.iterations, elapsed, half_width);
    if (cfg.progress) {
      progress_report r{.stage = "policy_iteration", .iteration = out.iterations, .elapsed_s = elapsed,
                        .residual = out.residual};
      if (n > 0) {
        r.lower = start_value(m, std::span<const real>(values)) + shift - half_width;
        r.upper = r.lower + 2.0 * half_width;
      }
      cfg.progress(r);
    }
    if (status) break;
    // Evaluation of the greedy policy of the last improvement.
    for (state_index s = 0; s < n; ++s) pi.set(s, actions[s]);
    if (cfg.exact_evaluation)
      values = evaluate_policy(m, pi, g);
    else
      evaluate_policy_sweeps(op, pi, std::span<real>(values), cfg.evaluation_sweeps);
  }
  if (*status != solver_status::diverged)
    for (real& v : values) v += shift;
  out.finish(deterministic_policy(std::move(actions)), std::move(values), *status, clock.seconds());
  return out;
}

}  // namespace dtplan
