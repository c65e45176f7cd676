#pragma once
/// \file
/// `solve(value_iteration{...}, compact)`: Jacobi value iteration over a `compact_mdp` (probabilities
/// stored as `float`, 32-bit offsets), with a bound that holds for the model the copy was made from.
///
/// ## The bound
///
/// Let L be the Bellman operator of the original model and L̃ what a sweep over the copy computes:
/// every Q(s, a) uses Σ p̃ V + c·deficit instead of Σ p V, with c the middle of V's range. By
/// compact_mdp.hpp, |L̃V − LV| ≤ η = γ·e·(‖V − c‖∞ + u·|c|) componentwise. With W = L̃V and d = W − V,
/// LV − V lies in [d_min − η, d_max + η], and McQueen's bounds for L (value_iteration.hpp) give
///     W − η + γ/(1−γ)·(d_min − η) ≤ V* ≤ W + η + γ/(1−γ)·(d_max + η),
/// an interval of half-width γ/(1−γ)·(d_max − d_min)/2 + η/(1−γ) around W + γ/(1−γ)·(d_min + d_max)/2.
/// The solver stops when that half-width is at most ε and returns the midpoint and the greedy policy
/// (2ε-optimal, by the same argument for the fixed-policy operator).
///
/// η/(1−γ) is a floor: rounding to `float` costs about 2⁻²⁴ of V's range per row. When the floor is above
/// ε (values spread over a wide range, γ near 1), no number of sweeps certifies ε: the solver stops once
/// the McQueen part is a tenth of the floor and returns `iteration_limit` with the bound it reached, which
/// is still a proven bound. Use the `double` model for such ε.
///
/// Sweeps are Jacobi only (`order` is not consulted) and split across threads when compiled with OpenMP;
/// each state reads only the previous values, so the result does not depend on the number of threads.
/// γ = 1 is refused: the undiscounted certificate needs exact policy evaluation of the original model.
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/compact_mdp.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/mdp_solution.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace dtplan {

namespace detail {

/// What a compact sweep saw: the changes d (as `sweep_stats`) and the range of the new values.
struct compact_sweep_stats {
  sweep_stats changes;
  real v_min = std::numeric_limits<real>::infinity();
  real v_max = -std::numeric_limits<real>::infinity();
};

/// One Jacobi sweep over the copy: next = L̃(current) with the deficit term at `centre`. No allocation.
template <class P, class O>
compact_sweep_stats compact_jacobi_sweep(const compact_mdp<P, O>& m, real gamma, real centre, const real* current,
                                         real* next, action_index* actions) {
  const std::size_t n = m.num_states(), na = m.num_actions(), nnz = m.num_transitions();
  const O* offsets = m.row_offsets().data();
  const state_index* columns = m.columns().data();
  const P* probabilities = m.probabilities().data();
  const P* deficits = m.deficits().data();
  const real* rewards = m.rewards().data();
  real d_min = std::numeric_limits<real>::infinity(), d_max = -d_min, v_min = d_min, v_max = -d_min;
  bool nan = false;
  const auto count = static_cast<std::ptrdiff_t>(n);
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) reduction(min : d_min, v_min) reduction(max : d_max, v_max) \
    reduction(|| : nan) if (n >= parallel_sweep_threshold)
#endif
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    const auto s = static_cast<state_index>(i);
    real best = -std::numeric_limits<real>::infinity();
    action_index best_action = 0;
    for (std::size_t a = 0; a < na; ++a) {
      const std::size_t row = std::size_t{s} * na + a;
      const std::size_t first = offsets[row], last = offsets[row + 1];
      if (last + gather_prefetch_distance + 4 < nnz) {  // as bellman.hpp's CSR backups
        __builtin_prefetch(current + columns[first + gather_prefetch_distance]);
        __builtin_prefetch(current + columns[first + gather_prefetch_distance + 4]);
      }
      real a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
      std::size_t k = first;
      for (; k + 4 <= last; k += 4) {
        a0 += static_cast<real>(probabilities[k]) * current[columns[k]];
        a1 += static_cast<real>(probabilities[k + 1]) * current[columns[k + 1]];
        a2 += static_cast<real>(probabilities[k + 2]) * current[columns[k + 2]];
        a3 += static_cast<real>(probabilities[k + 3]) * current[columns[k + 3]];
      }
      for (; k < last; ++k) a0 += static_cast<real>(probabilities[k]) * current[columns[k]];
      const real q = rewards[row] + gamma * (((a0 + a1) + (a2 + a3)) + centre * static_cast<real>(deficits[row]));
      if (q > best) best = q, best_action = static_cast<action_index>(a);  // all NaN: best stays −∞, diverged
    }
    next[s] = best;
    actions[s] = best_action;
    const real d = best - current[s];
    d_min = std::min(d_min, d);
    d_max = std::max(d_max, d);
    v_min = std::min(v_min, best);
    v_max = std::max(v_max, best);
    nan = nan || std::isnan(d);
  }
  compact_sweep_stats st{{d_min, d_max}, v_min, v_max};
  if (nan) st.changes.d_min = st.changes.d_max = std::numeric_limits<real>::quiet_NaN();
  return st;
}

}  // namespace detail

/// Solves the model `m` was copied from, sweeping the copy; see the file comment for the bound.
///
/// Complexity: O(nnz) per sweep, streaming `m.memory_bytes()`; memory: two value vectors and one action per
/// state. Throws `error` on an invalid epsilon, discount or initial vector, and when γ = 1.
template <class P, class O>
[[nodiscard]] mdp_solution solve(const value_iteration& cfg, const compact_mdp<P, O>& m) {
  const stopwatch clock;
  detail::check_epsilon(cfg.epsilon);
  const real g = detail::checked_discount(cfg.discount, m.discount());
  if (g == 1.0)
    throw error({.message = "value iteration over a compact (rounded) copy needs a discounted model",
                 .found = "discount 1",
                 .hint = "solve the double-precision model: its undiscounted rule certifies by exact evaluation"});
  const std::size_t n = m.num_states();
  const stop_criteria stop = cfg.stop | iteration_limit{cfg.max_iterations};
  const real c = g / (1.0 - g);
  const real e = m.rounding_error(), u = compact_mdp<P, O>::unit_roundoff();

  mdp_solution out;
  std::vector<real> values = detail::initial_vector(m, cfg.initial_values);
  std::vector<real> scratch(n);
  std::vector<action_index> actions(n, 0);
  real v_min = n == 0 ? 0.0 : *std::min_element(values.begin(), values.end());
  real v_max = n == 0 ? 0.0 : *std::max_element(values.begin(), values.end());

  std::optional<solver_status> status;
  real shift = 0.0;
  while (!status) {
    const real centre = 0.5 * (v_min + v_max);
    const real rounding = g * e * (0.5 * (v_max - v_min) + u * std::abs(centre));  // η for this sweep's input
    detail::compact_sweep_stats st =
        detail::compact_jacobi_sweep(m, g, centre, values.data(), scratch.data(), actions.data());
    values.swap(scratch);
    ++out.iterations;
    if (n == 0) st.changes.d_min = st.changes.d_max = st.v_min = st.v_max = 0.0;
    if (!std::isfinite(st.changes.d_min) || !std::isfinite(st.changes.d_max)) {
      status = solver_status::diverged;
      out.residual = std::numeric_limits<real>::infinity();
      break;
    }
    v_min = st.v_min;
    v_max = st.v_max;
    out.residual = std::max(std::abs(st.changes.d_min), std::abs(st.changes.d_max));
    const detail::value_interval mcqueen = detail::mcqueen_interval(st.changes, c, true);
    const real floor = rounding / (1.0 - g);
    const real half_width = mcqueen.half_width + floor;
    shift = mcqueen.shift;
    out.bound = half_width;
    if (half_width <= cfg.epsilon)
      status = solver_status::converged;
    else if (floor > cfg.epsilon && mcqueen.half_width <= 0.1 * floor)
      status = solver_status::iteration_limit;  // the rounding floor is above epsilon: no sweep certifies it
    const double elapsed = clock.seconds();
    if (!status) status = stop.reached(out.iterations, elapsed, half_width);
    if (cfg.progress) {
      progress_report r{.stage = "value_iteration", .iteration = out.iterations, .elapsed_s = elapsed,
                        .residual = out.residual};
      if (n > 0) {
        real start = 0.0;
        for (auto [s, p] : m.initial_distribution()) start += p * values[s];
        r.lower = start + shift - half_width;
        r.upper = r.lower + 2.0 * half_width;
      }
      cfg.progress(r);
    }
  }
  if (*status != solver_status::diverged)
    for (real& v : values) v += shift;
  out.finish(deterministic_policy(std::move(actions)), std::move(values), *status, clock.seconds());
  return out;
}

}  // namespace dtplan
