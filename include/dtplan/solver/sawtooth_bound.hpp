#pragma once
/// \file
/// `sawtooth_bound`: the point-set upper bound of HSVI and SARSOP.
///
/// With corner values v_c(s) (an upper bound on V* at each corner of the simplex, e.g.
/// from FIB) and points {(b_i, v_i)} with v_i ≥ V*(b_i), by the convexity of V*:
///   U(b) = min( v_c·b , min_i [ v_c·b + (v_i − v_c·b_i) · min_{s: b_i(s) > 0} b(s)/b_i(s) ] ).
/// The interpolation needs no LP. An optional Q table (FIB's) adds min(·, max_a Q_a·b),
/// which is an upper bound too and tighter than v_c·b away from the corners.
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace dtplan {

class sawtooth_bound {
 public:
  sawtooth_bound() = default;
  /// \param corner_values v_c(s) ≥ V*(e_s) for every state s.
  /// \param informed optionally a Q table with max_a Q_a·b ≥ V*(b) (FIB or QMDP).
  explicit sawtooth_bound(std::vector<real> corner_values, std::optional<q_bound> informed = std::nullopt)
      : corner_(std::move(corner_values)), informed_(std::move(informed)), dense_(corner_.size(), 0.0) {}

  /// v_c·b.
  [[nodiscard]] real corner_value(const belief& b) const {
    real v = 0.0;
    for (auto [s, p] : b) v += p * corner_[s];
    return v;
  }

  /// U(b). Complexity: O(nnz(b) + Σ_i nnz(b_i)), cut short at the first state a point has
  /// and b lacks. Uses a scratch vector: not thread-safe.
  [[nodiscard]] real value(const belief& b) const { return value_without(b, nullptr); }

  /// Adds (b, v) when it lowers U(b) by more than `margin`; returns whether it did.
  /// A point at a corner lowers that corner's value instead.
  bool add(belief b, real v, real margin = 1e-12) {
    if (!(v < value(b) - margin)) return false;
    if (b.size() == 1) {
      corner_[b.index(0)] = v;
      for (auto& pt : points_) pt.excess = pt.value - corner_value(pt.b);
      return true;
    }
    const real excess = v - corner_value(b);
    points_.push_back({std::move(b), v, excess});
    return true;
  }

  /// Removes points that the others (and the corners) already bound as tightly.
  /// Complexity: O(n · Σ_i nnz(b_i)). U does not rise anywhere by more than `margin`.
  void prune(real margin = 1e-12) {
    std::vector<unsigned char> removed(points_.size(), 0);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      removed[i] = 1;
      if (points_[i].value < value_without(points_[i].b, &removed) - margin) removed[i] = 0;
    }
    std::size_t out = 0;
    for (std::size_t i = 0; i < points_.size(); ++i)
      if (!removed[i]) {
        if (out != i) points_[out] = std::move(points_[i]);
        ++out;
      }
    points_.resize(out);
  }

  [[nodiscard]] std::size_t num_points() const noexcept { return points_.size(); }
  [[nodiscard]] const std::vector<real>& corner_values() const noexcept { return corner_; }

 private:
  real value_without(const belief& b, const std::vector<unsigned char>* removed) const {
    const real base = corner_value(b);
    real best = base;
    if (informed_) best = std::min(best, informed_->value(b));
    if (points_.empty()) return best;
    for (auto [s, p] : b) dense_[s] = p;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (removed && (*removed)[i]) continue;
      const auto& pt = points_[i];
      real ratio = std::numeric_limits<real>::infinity();
      for (auto [s, p] : pt.b) {
        const real r = dense_[s] / p;
        if (r < ratio) {
          ratio = r;
          if (ratio == 0.0) break;
        }
      }
      if (ratio > 0.0) best = std::min(best, base + pt.excess * ratio);
    }
    for (auto [s, p] : b) dense_[s] = 0.0;
    return best;
  }

  struct point {
    belief b;
    real value;
    real excess;  ///< v_i − v_c·b_i (≤ 0 for a useful point)
  };
  std::vector<real> corner_;
  std::optional<q_bound> informed_;
  std::vector<point> points_;
  mutable std::vector<real> dense_;
};

}  // namespace dtplan
