#pragma once
/// \file
/// `engine::compact_interval_iteration(system, settings)`: interval iteration (interval_iteration.hpp) whose
/// sweeps read a `compact_fixpoint_system` (A's entries as `float`, 32-bit offsets: 8 bytes per non-zero),
/// with bounds that hold for the system as read, not only for the rounded one.
///
/// ## Why the bounds hold
///
/// The copy has Ã ≤ A elementwise and, per row, deficits d_lo ≤ d = Σ_j (A_ij − Ã_ij) ≤ d_hi
/// (compact_fixpoint_system.hpp). For any x ≥ 0, the part of A·x that rounding removed is
/// Σ_j (A_ij − Ã_ij)·x_j, a combination of row i's x_j with non-negative weights summing to d, so
///     Ã_i·x + d_lo·min_j x_j  ≤  A_i·x  ≤  Ã_i·x + d_hi·max_j x_j      (j over row i's columns).
/// Let x* be the least fixed point of x = b + A·x (the probabilities sought, in [0, 1]). The sweeps are
///     l_i ← b_i + Ã_i·l + d_lo,i·min(1, min_j l_j),    u_i ← b_i + Ã_i·u + d_hi,i·max(0, max_j u_j),
/// from l = 0 and u = 1 on the component, the rows of earlier components fixed at their bounds. If
/// 0 ≤ l ≤ x* ≤ u then, by the inequalities above and the monotonicity of b + A·x,
///     new l ≤ b + A·l ≤ b + A·x* = x*   and   new u ≥ b + A·u ≥ b + A·x* = x*,
/// so every iterate brackets x*, Jacobi or Gauss–Seidel (a row reads values that are each sound). The
/// clamps (min with 1, max with 0) only weaken the deficit terms. This is the bound for the chain as
/// read, however the iteration stops. (Dropping the min term, l ← b + Ã·l, and taking u's global maximum
/// are the cruder forms of the same argument; the per-row terms cost no memory traffic, as the x_j are
/// read anyway, and shrink the floor below from d·x* to d times the spread of x over a row.)
///
/// ## The rounding floor
///
/// The two sequences converge to the fixed points of the two rounded operators, which differ by about
/// (I − Ã)⁻¹·(d·spread): roughly 2⁻²⁴ per step times the expected number of steps spent in the component
/// times how much x varies over a row. When that is above 2·precision the bounds never close: the sweeps
/// go on until neither moves in floating point (or max_iterations), and the component ends
/// `iteration_limit` with the bounds reached, never `converged`. Use double storage for such precisions.
///
/// As in interval_iteration.hpp: Gauss–Seidel sweeps in place, components sinks first, one-state
/// components solved exactly (in `double`, from the system as read), the rounding of the sums themselves
/// not counted. Expected-reward systems have no a-priori upper start: they are solved by the double
/// engine's sound value iteration, unchanged.
/// Complexity: O(sweeps · nnz_C) per cyclic component, streaming 8 bytes per non-zero and 20 per row.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/engine/compact_fixpoint_system.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>
#include <dtplan/verify/engine/interval_iteration.hpp>
#include <dtplan/verify/engine/sound_value_iteration.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace dtplan::engine {

/// One Gauss–Seidel sweep of rows [first, last) of the copy, `lo` / `hi` in place (file comment); the
/// double engine's `interval_sweep` with the deficit terms.
template <class V, class O>
interval_sweep_stats compact_interval_sweep(const compact_fixpoint_system<V, O>& c, std::size_t first,
                                            std::size_t last, real* lo, real* hi) {
  const O* offsets = c.offsets().data();
  const state_index* columns = c.columns().data();
  const V* values = c.values().data();
  const real* b = c.b().data();
  const V* d_lo = c.deficit_lo().data();
  const V* d_hi = c.deficit_hi().data();
  interval_sweep_stats st;
  for (std::size_t i = first; i < last; ++i) {
    real l = b[i], h = b[i], low = 1.0, high = 0.0;
    for (std::size_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      const real a = static_cast<real>(values[e]);
      const real lj = lo[columns[e]], hj = hi[columns[e]];
      l += a * lj;
      h += a * hj;
      low = std::min(low, lj);
      high = std::max(high, hj);
    }
    l += static_cast<real>(d_lo[i]) * low;
    h += static_cast<real>(d_hi[i]) * high;
    if (l > lo[i]) lo[i] = l, st.moved = true;
    if (h < hi[i]) hi[i] = h, st.moved = true;
    st.width = std::max(st.width, hi[i] - lo[i]);
  }
  return st;
}

/// Interval iteration on rows [first, last) of a probability system, sweeping the copy.
template <class V, class O>
component_outcome compact_interval_iteration(const compact_fixpoint_system<V, O>& c, std::size_t first,
                                             std::size_t last, const engine_settings& settings,
                                             std::vector<real>& lo, std::vector<real>& hi) {
  return iterate_intervals(first, last, settings, lo, hi, [&](std::size_t f, std::size_t l, real* lo_, real* hi_) {
    return compact_interval_sweep(c, f, l, lo_, hi_);
  });
}

/// The whole system `m`, its cyclic probability components swept on `c` (a copy of `m`): see the file
/// comment. Throws `error` when `c` does not have `m`'s shape.
template <class V, class O>
[[nodiscard]] interval_solution compact_interval_iteration(const fixpoint_system& m,
                                                           const compact_fixpoint_system<V, O>& c,
                                                           const engine_settings& settings) {
  if (c.size() != m.size() || c.num_entries() != m.values.size()) {
    std::string expected = std::to_string(m.size());  // appended: GCC 12's -Wrestrict misfires on literal + string
    expected += " rows and ";
    expected += std::to_string(m.values.size());
    expected += " entries (the system it was copied from)";
    std::string found = std::to_string(c.size());
    found += " rows and ";
    found += std::to_string(c.num_entries());
    found += " entries";
    throw error({.message = "the compact copy does not fit the equation system", .expected = std::move(expected),
                 .found = std::move(found)});
  }
  return solve_by_components(m, settings, [&](std::size_t first, std::size_t last, std::vector<real>& lo,
                                              std::vector<real>& hi) {
    return compact_interval_iteration(c, first, last, settings, lo, hi);
  });
}

/// The whole system, copied with `float` entries and 32-bit offsets first when it has a cyclic component
/// of probabilities to sweep (the copy costs about two sweeps); otherwise the double engine, which then
/// does the same work.
[[nodiscard]] inline interval_solution compact_interval_iteration(const fixpoint_system& m,
                                                                  const engine_settings& settings) {
  bool cyclic = false;
  for (std::size_t k = 0; k + 1 < m.components.size(); ++k) cyclic = cyclic || m.components[k + 1] - m.components[k] > 1;
  if (settings.kind != quantity_kind::probability || !cyclic) return interval_iteration(m, settings);
  return compact_interval_iteration(m, compact_fixpoint_system<>(m), settings);
}

}  // namespace dtplan::engine
