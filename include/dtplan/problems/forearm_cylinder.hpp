#pragma once
/// \file
/// `forearm_cylinder`: the human arm of the catch task, in the simulator's world frame.
///
/// The human's hand holds the ball: the forearm is a cylinder (the paper: length 0.30 m,
/// radius 0.02 m) whose axis runs from the ball centre to the elbow. The elbow angle φ is
/// measured in the vertical plane through the ball's line of motion, from the direction of
/// motion (`along`, world +x) towards `up` (world +y): elbow = ball + length·(cos φ·along +
/// sin φ·up). The hand grips the ball from above and the forearm rises to the elbow, as in the
/// paper's own system, so the arm stands over the ball — exactly where a robot reaching for
/// the top of the ball must come: the collision experiments mean something.
///
/// φ is a function of the ball's position: it goes linearly from `phi_start` (the paper's
/// 2π/3, forearm leaning back against the motion) at the start of the trajectory to `phi_end`
/// (π/3, leaning forward) at its end; `progress` ∈ [0, 1] is that position along the
/// trajectory. The robot is unsafe when its smallest distance to the forearm axis is at most
/// the arm radius (the paper's d_rh ≤ r_h).
///
/// Complexity: O(1) per distance. Models `HumanModel`.
#include <dtplan/core/error.hpp>
#include <dtplan/space/box.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace dtplan {

struct forearm_cylinder {
  bool considered = true;                              ///< false: the arm is ignored (never unsafe)
  real length = 0.30;                                  ///< m
  real arm_radius = 0.02;                              ///< m (r_h)
  real phi_start = 2.0 * std::numbers::pi / 3.0;       ///< rad, at the trajectory's start
  real phi_end = std::numbers::pi / 3.0;               ///< rad, at its end
  point<3> along{1.0, 0.0, 0.0};                       ///< the ball's direction of motion (unit)
  point<3> up{0.0, 1.0, 0.0};                          ///< vertical (unit, orthogonal to `along`)

  [[nodiscard]] bool enabled() const noexcept { return considered; }
  [[nodiscard]] real radius() const noexcept { return arm_radius; }

  /// φ at `progress` ∈ [0, 1] along the trajectory (clamped).
  [[nodiscard]] real phi(real progress) const noexcept {
    return phi_start + (phi_end - phi_start) * std::clamp<real>(progress, 0.0, 1.0);
  }

  /// The elbow end of the forearm axis (the hand end is the ball centre).
  [[nodiscard]] point<3> elbow(const point<3>& ball, real progress) const noexcept {
    const real f = phi(progress);
    point<3> e = ball;
    for (int i = 0; i < 3; ++i) e[i] += length * (std::cos(f) * along[i] + std::sin(f) * up[i]);
    return e;
  }

  /// Distance from p to the forearm axis segment [ball, elbow] (closed form).
  [[nodiscard]] real distance(const point<3>& p, const point<3>& ball, real progress) const noexcept {
    const point<3> e = elbow(ball, progress);
    real dd = 0.0, t = 0.0;
    for (int i = 0; i < 3; ++i) {
      dd += (e[i] - ball[i]) * (e[i] - ball[i]);
      t += (p[i] - ball[i]) * (e[i] - ball[i]);
    }
    t = dd > 0.0 ? std::clamp<real>(t / dd, 0.0, 1.0) : 0.0;
    real d2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const real c = ball[i] + t * (e[i] - ball[i]) - p[i];
      d2 += c * c;
    }
    return std::sqrt(d2);
  }

  /// Throws `error` for a non-positive length, a negative radius, φ outside [0, π] or a plane
  /// that is not orthonormal.
  void validate() const {
    if (!(length > 0.0) || !(arm_radius >= 0.0) || !std::isfinite(length) || !std::isfinite(arm_radius))
      throw error({.message = "invalid human forearm size", .expected = "length > 0 and radius >= 0",
                   .found = "length " + std::to_string(length) + ", radius " + std::to_string(arm_radius)});
    for (real f : {phi_start, phi_end})
      if (!(f >= 0.0 && f <= std::numbers::pi))
        throw error({.message = "human elbow angle out of range", .expected = "phi in [0, pi]",
                     .found = std::to_string(f)});
    real aa = 0, uu = 0, au = 0;
    for (int i = 0; i < 3; ++i) aa += along[i] * along[i], uu += up[i] * up[i], au += along[i] * up[i];
    if (std::abs(aa - 1.0) > 1e-9 || std::abs(uu - 1.0) > 1e-9 || std::abs(au) > 1e-9)
      throw error({.message = "human forearm plane is not orthonormal", .expected = "|along| = |up| = 1, along.up = 0"});
  }
};

}  // namespace dtplan
