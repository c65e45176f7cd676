#pragma once
/// \file
/// `ellipse_trajectory`: a planar ellipse travelled at a constant angular step per control step.
#include <dtplan/core/error.hpp>
#include <dtplan/space/box.hpp>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

namespace dtplan {

/// position(k) = centre + a·cos(θ0 + k·Δθ)·u + b·sin(θ0 + k·Δθ)·v, the ellipse with semi-axes
/// a and b in the plane spanned by the orthonormal vectors u and v. The defaults are a
/// horizontal ellipse (world x–z plane of the simulator, y up) sampled 16 times per turn.
///
/// Complexity: O(1) per position. Models `Trajectory`.
struct ellipse_trajectory {
  using point_type = point<3>;

  point<3> centre{0.0, 0.53, 0.35};
  real semi_axis_u = 0.10;                          ///< a, along u (metres)
  real semi_axis_v = 0.05;                          ///< b, along v (metres)
  point<3> u{1.0, 0.0, 0.0};                        ///< first in-plane axis (unit)
  point<3> v{0.0, 0.0, 1.0};                        ///< second in-plane axis (unit, orthogonal to u)
  real start_angle = 0.0;                           ///< θ0 (radians)
  real angle_step = std::numbers::pi / 8.0;         ///< Δθ per control step (radians)
  std::size_t samples = 16;

  [[nodiscard]] std::size_t num_samples() const noexcept { return samples; }

  [[nodiscard]] point<3> position(std::size_t k) const noexcept {
    const real t = start_angle + static_cast<real>(k) * angle_step;
    const real cu = semi_axis_u * std::cos(t), sv = semi_axis_v * std::sin(t);
    point<3> p = centre;
    for (std::size_t i = 0; i < 3; ++i) p[i] += cu * u[i] + sv * v[i];
    return p;
  }

  /// Throws `error` unless there are samples, the semi-axes are non-negative and u, v are orthonormal.
  void validate() const {
    if (samples == 0)
      throw error({.message = "an ellipse trajectory needs samples", .expected = "at least 1", .found = "0"});
    if (!(semi_axis_u >= 0.0) || !(semi_axis_v >= 0.0) || !std::isfinite(semi_axis_u) || !std::isfinite(semi_axis_v))
      throw error("ellipse trajectory: semi-axes must be finite and non-negative");
    real uu = 0, vv = 0, uv = 0;
    for (std::size_t i = 0; i < 3; ++i) uu += u[i] * u[i], vv += v[i] * v[i], uv += u[i] * v[i];
    if (std::abs(uu - 1.0) > 1e-9 || std::abs(vv - 1.0) > 1e-9 || std::abs(uv) > 1e-9)
      throw error({.message = "ellipse trajectory plane axes are not orthonormal",
                   .expected = "|u| = |v| = 1 and u.v = 0",
                   .found = "|u|^2 = " + std::to_string(uu) + ", |v|^2 = " + std::to_string(vv) +
                            ", u.v = " + std::to_string(uv)});
  }
};

}  // namespace dtplan
