#pragma once
/// \file
/// `engine::interval_iteration(system, settings)`: the default engine. It walks the system's components
/// sinks first; a one-state component is solved exactly (a division when it has a self-loop), so acyclic
/// systems are solved exactly; a larger one by
/// - interval iteration for probabilities: Gauss–Seidel sweeps of a lower vector from 0 and an upper
///   vector from 1, both sound (a monotone operator from sound starts), stopped when they differ by at
///   most 2·precision at every row, so the midpoint is within `precision` of the exact value (not a
///   relative-change heuristic);
/// - sound value iteration for expected rewards (sound_value_iteration.hpp), which has no upper start.
/// Complexity: O(nnz) on acyclic parts; O(sweeps · nnz_C) on a cyclic component C.
#include <dtplan/fwd.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>
#include <dtplan/verify/engine/sound_value_iteration.hpp>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace dtplan::engine {

/// Row i alone, exactly, from the bounds of the rows it points to (solved before it).
inline void solve_one_state(const fixpoint_system& m, std::size_t i, std::vector<real>& lo, std::vector<real>& hi) {
  real self = 0.0, sum_lo = m.b[i], sum_hi = m.b[i];
  for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) {
    const state_index j = m.columns[e];
    if (j == i) {
      self += m.values[e];
    } else {
      sum_lo += m.values[e] * lo[j];
      sum_hi += m.values[e] * hi[j];
    }
  }
  if (self == 0.0) {
    lo[i] = sum_lo;
    hi[i] = sum_hi;
  } else {
    lo[i] = sum_lo / (1.0 - self);
    hi[i] = sum_hi / (1.0 - self);
  }
}

/// What one sweep saw: the largest upper − lower after it, and whether any bound moved.
struct interval_sweep_stats {
  real width = 0.0;
  bool moved = false;
};

/// One Gauss–Seidel sweep of rows [first, last): both vectors in place. They stay sound bounds (a
/// monotone operator from sound starts).
inline interval_sweep_stats interval_sweep(const fixpoint_system& m, std::size_t first, std::size_t last, real* lo,
                                           real* hi) {
  interval_sweep_stats st;
  for (std::size_t i = first; i < last; ++i) {
    real l = m.b[i], h = m.b[i];
    for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) {
      l += m.values[e] * lo[m.columns[e]];
      h += m.values[e] * hi[m.columns[e]];
    }
    if (l > lo[i]) lo[i] = l, st.moved = true;
    if (h < hi[i]) hi[i] = h, st.moved = true;
    st.width = std::max(st.width, hi[i] - lo[i]);
  }
  return st;
}

/// Interval iteration on rows [first, last), one `sweep(first, last, lo, hi)` (returning
/// `interval_sweep_stats`) at a time from lo = 0, hi = 1: the loop every storage of the system shares.
template <class Sweep>
component_outcome iterate_intervals(std::size_t first, std::size_t last, const engine_settings& settings,
                                    std::vector<real>& lo, std::vector<real>& hi, Sweep&& sweep) {
  component_outcome out{check_status::converged, 0};
  for (std::size_t i = first; i < last; ++i) lo[i] = 0.0, hi[i] = 1.0;
  const real target = 2 * settings.precision;
  for (std::size_t it = 0;; ++it) {
    if (it >= settings.max_iterations) {
      out.status = check_status::iteration_limit;
      return out;
    }
    const interval_sweep_stats st = sweep(first, last, lo.data(), hi.data());
    ++out.iterations;
    if (st.width <= target) return out;
    // Both sequences stuck in floating point (a precision near rounding, or a float copy's rounding
    // floor above it): more sweeps change nothing.
    if (!st.moved) {
      out.status = check_status::iteration_limit;
      return out;
    }
  }
}

/// Interval iteration on rows [first, last) of a probability system (see the file comment).
inline component_outcome interval_iteration(const fixpoint_system& m, std::size_t first, std::size_t last,
                                            const engine_settings& settings, std::vector<real>& lo,
                                            std::vector<real>& hi) {
  return iterate_intervals(first, last, settings, lo, hi, [&](std::size_t f, std::size_t l, real* lo_, real* hi_) {
    return interval_sweep(m, f, l, lo_, hi_);
  });
}

/// The whole system, component by component, sinks first: a one-state component exactly, a larger one
/// of probabilities by `probability_component(first, last, lo, hi)`, of rewards by sound value iteration.
template <class ProbabilityComponent>
[[nodiscard]] interval_solution solve_by_components(const fixpoint_system& m, const engine_settings& settings,
                                                    ProbabilityComponent&& probability_component) {
  const bool probabilities = settings.kind == quantity_kind::probability;
  interval_solution out;
  out.lo.assign(m.size(), 0.0);
  out.hi.assign(m.size(), probabilities ? 1.0 : 0.0);
  for (std::size_t c = 0; c + 1 < m.components.size(); ++c) {
    const std::size_t first = m.components[c], last = m.components[c + 1];
    if (last - first == 1) {
      solve_one_state(m, first, out.lo, out.hi);
      continue;
    }
    const component_outcome o = probabilities ? probability_component(first, last, out.lo, out.hi)
                                              : sound_value_iteration(m, first, last, settings, out.lo, out.hi);
    out.status = worse(out.status, o.status);
    out.iterations += o.iterations;
  }
  return out;
}

/// The whole system, component by component (see the file comment).
[[nodiscard]] inline interval_solution interval_iteration(const fixpoint_system& m, const engine_settings& settings) {
  return solve_by_components(m, settings, [&](std::size_t first, std::size_t last, std::vector<real>& lo,
                                              std::vector<real>& hi) {
    return interval_iteration(m, first, last, settings, lo, hi);
  });
}

}  // namespace dtplan::engine
