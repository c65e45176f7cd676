#pragma once
/// \file
/// Sound value iteration (Quatmann & Katoen 2018) on one component of an expected-reward system:
/// x_k = Σ_{j<k} Aʲ·b and y_k = Aᵏ·1 give x_k + y_k·min x_k/(1−y_k) ≤ x* ≤ x_k + y_k·max x_k/(1−y_k)
/// once every y_k < 1, so it needs no a-priori upper bound (which interval iteration would).
/// Jacobi form: the bounds hold for the k-step vectors of one and the same k.
#include <dtplan/fwd.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace dtplan::engine {

/// How one component's solve ended.
struct component_outcome {
  check_status status = check_status::exact;
  std::size_t iterations = 0;
};

/// Rows [first, last) of `system`, whose entries outside the range point to rows already solved in
/// `lo` / `hi`; writes the component's bounds there. b ≥ 0 and A ≥ 0 (expected rewards).
inline component_outcome sound_value_iteration(const fixpoint_system& m, std::size_t first, std::size_t last,
                                               const engine_settings& settings, std::vector<real>& lo,
                                               std::vector<real>& hi) {
  component_outcome out{check_status::converged, 0};
  const std::size_t size = last - first;
  // The rest of the chain is solved: its bounds enter each row as a constant.
  std::vector<real> b_lo(size), b_hi(size);
  for (std::size_t i = first; i < last; ++i) {
    real l = m.b[i], h = m.b[i];
    for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) {
      const std::size_t j = m.columns[e];
      if (j < first || j >= last) l += m.values[e] * lo[j], h += m.values[e] * hi[j];
    }
    b_lo[i - first] = l;
    b_hi[i - first] = h;
  }
  std::vector<real> x_lo(size, 0.0), x_hi(size, 0.0), y(size, 1.0), n_lo(size), n_hi(size), n_y(size);
  const real target = 2 * settings.precision;
  for (std::size_t it = 0;; ++it) {
    if (it >= settings.max_iterations) {
      out.status = check_status::iteration_limit;
      for (std::size_t i = 0; i < size; ++i) {
        lo[first + i] = x_lo[i];  // x_k is a lower bound for non-negative rewards
        hi[first + i] = std::numeric_limits<real>::infinity();
      }
      return out;
    }
    for (std::size_t i = 0; i < size; ++i) {
      real l = b_lo[i], h = b_hi[i], stay = 0.0;
      const std::size_t row = first + i;
      for (std::size_t e = m.offsets[row]; e < m.offsets[row + 1]; ++e) {
        const std::size_t j = m.columns[e];
        if (j < first || j >= last) continue;
        l += m.values[e] * x_lo[j - first];
        h += m.values[e] * x_hi[j - first];
        stay += m.values[e] * y[j - first];
      }
      n_lo[i] = l, n_hi[i] = h, n_y[i] = stay;
    }
    x_lo.swap(n_lo), x_hi.swap(n_hi), y.swap(n_y);
    ++out.iterations;
    real min_ratio = std::numeric_limits<real>::infinity(), max_ratio = 0.0;
    bool bounded = true;
    for (std::size_t i = 0; i < size; ++i) {
      if (!(y[i] < 1.0)) {
        bounded = false;
        break;
      }
      min_ratio = std::min(min_ratio, x_lo[i] / (1.0 - y[i]));
      max_ratio = std::max(max_ratio, x_hi[i] / (1.0 - y[i]));
    }
    if (!bounded) continue;
    real width = 0.0;
    for (std::size_t i = 0; i < size; ++i)
      width = std::max(width, (x_hi[i] + y[i] * max_ratio) - (x_lo[i] + y[i] * min_ratio));
    // Stuck in floating point (a precision near rounding): the bounds are as tight as they get.
    const bool stuck = x_lo == n_lo && x_hi == n_hi && y == n_y;
    if (width <= target || stuck) {
      if (stuck) out.status = check_status::iteration_limit;
      for (std::size_t i = 0; i < size; ++i) {
        lo[first + i] = x_lo[i] + y[i] * min_ratio;
        hi[first + i] = x_hi[i] + y[i] * max_ratio;
      }
      return out;
    }
  }
}

}  // namespace dtplan::engine
