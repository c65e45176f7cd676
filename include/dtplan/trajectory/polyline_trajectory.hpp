#pragma once
/// \file
/// `polyline_trajectory`: recorded points (e.g. a trajectory measured on a real human),
/// resampled at equal arc length into a fixed number of control steps.
#include <dtplan/core/error.hpp>
#include <dtplan/space/box.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace dtplan {

/// The path through `points` in order; control step k of K lies at arc length
/// k/(K−1) of the whole path (the first point when K = 1). Recorded points need not be
/// evenly spaced: the resampling makes the object's speed constant along the path.
/// Repeated consecutive points are allowed (zero-length pieces are skipped).
///
/// Complexity: O(n) construction, O(log n) per position. Models `Trajectory`.
class polyline_trajectory {
 public:
  using point_type = point<3>;

  polyline_trajectory() = default;

  /// Throws `error` when there are no points, a coordinate is not finite or `samples` is 0.
  polyline_trajectory(std::vector<point<3>> points, std::size_t samples)
      : points_(std::move(points)), samples_(samples) {
    if (points_.empty())
      throw error({.message = "a polyline trajectory needs points", .expected = "at least 1 point", .found = "none"});
    if (samples_ == 0)
      throw error({.message = "a polyline trajectory needs samples", .expected = "at least 1", .found = "0"});
    cumulative_.assign(points_.size(), 0.0);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      for (real c : points_[i])
        if (!std::isfinite(c)) throw error("polyline trajectory point " + std::to_string(i) + " is not finite");
      if (i > 0) cumulative_[i] = cumulative_[i - 1] + distance(points_[i - 1], points_[i]);
    }
  }

  [[nodiscard]] std::size_t num_samples() const noexcept { return samples_; }
  [[nodiscard]] const std::vector<point<3>>& points() const noexcept { return points_; }
  [[nodiscard]] real length() const noexcept { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

  [[nodiscard]] point<3> position(std::size_t k) const {
    if (points_.size() == 1 || samples_ == 1 || length() == 0.0) return points_.front();
    const real s = length() * static_cast<real>(std::min(k, samples_ - 1)) / static_cast<real>(samples_ - 1);
    // The piece [i-1, i] holding arc length s (the first with cumulative >= s).
    auto it = std::lower_bound(cumulative_.begin() + 1, cumulative_.end(), s);
    if (it == cumulative_.end()) return points_.back();
    const auto i = static_cast<std::size_t>(it - cumulative_.begin());
    const real piece = cumulative_[i] - cumulative_[i - 1];
    const real t = piece > 0.0 ? (s - cumulative_[i - 1]) / piece : 1.0;
    point<3> p{};
    for (std::size_t d = 0; d < 3; ++d) p[d] = points_[i - 1][d] + t * (points_[i][d] - points_[i - 1][d]);
    return p;
  }

 private:
  static real distance(const point<3>& a, const point<3>& b) {
    real s = 0.0;
    for (std::size_t d = 0; d < 3; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
    return std::sqrt(s);
  }

  std::vector<point<3>> points_;
  std::vector<real> cumulative_;
  std::size_t samples_ = 0;
};

}  // namespace dtplan
