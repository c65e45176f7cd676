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
/// With a Cartesian controller of the 10-link iCub arm (anything with `chain()` and a cached
/// joint vector per cell, `joints(cell)`), the robot is its whole arm instead of the hand point:
/// `mdp<Config>` asks for `robot_bodies(controller)` once (geometry's `icub_arm_shapes`: upper arm,
/// forearm, palm at each cell's cached posture), `shape_at(ball, progress)` once per ball sample,
/// and `body_distance(body, forearm)` once per (cell, sample) pair. The body's d_rh is measured
/// from the robot's surface to the human forearm's axis: d_rh = min_distance(body, forearm
/// cylinder) + r_h, so d_rh ≤ r_h exactly when the arm touches or enters the cylinder, the
/// contact test of the continuous simulator (sim/, signed distance ≤ 0), and for a lone point
/// d_rh is its distance to the axis, as in the point model.
///
/// Complexity: O(1) per point distance; at most three libccd-based distance queries per body.
/// Models `HumanModel`.
#include <dtplan/core/error.hpp>
#include <dtplan/geometry/arm_shapes.hpp>
#include <dtplan/geometry/distance.hpp>
#include <dtplan/geometry/shape.hpp>
#include <dtplan/space/box.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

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

  /// The forearm as a flat-ended cylinder: end `a` at the ball centre (the hand), `b` at the elbow.
  [[nodiscard]] cylinder shape_at(const point<3>& ball, real progress) const noexcept {
    const point<3> e = elbow(ball, progress);
    return cylinder{.a = vec3(ball[0], ball[1], ball[2]), .b = vec3(e[0], e[1], e[2]), .radius = arm_radius};
  }

  /// The robot's body in every workspace cell of a Cartesian controller of the 10-link iCub arm:
  /// the arm's shapes at the joint vector the controller caches for the cell (its reachability
  /// table), in the controller's (root) frame.
  template <class Ctrl>
    requires(Ctrl::num_links == 10) && requires(const Ctrl& c, std::size_t cell) {
      c.joints(cell);
      c.chain();
      { c.num_states() } -> std::convertible_to<std::size_t>;
    }
  [[nodiscard]] std::vector<std::array<shape, 3>> robot_bodies(const Ctrl& c) const {
    std::vector<std::array<shape, 3>> out;
    out.reserve(c.num_states());
    for (std::size_t cell = 0; cell < c.num_states(); ++cell) out.push_back(icub_arm_shapes(c.chain(), c.joints(cell)));
    return out;
  }

  /// d_rh of a robot body against the forearm: min over the body's shapes of the signed
  /// distance (geometry's `distance`, as `min_distance` takes it) plus r_h. Shapes whose
  /// bounding-sphere lower bound cannot beat the best distance so far are skipped (the minimum is
  /// unchanged; most cells are far from the arm).
  [[nodiscard]] real body_distance(const std::array<shape, 3>& body, const cylinder& forearm) const {
    const vec3 axis = forearm.b - forearm.a;
    const real axis2 = axis.squaredNorm();
    std::array<real, 3> bound{};
    for (std::size_t i = 0; i < 3; ++i) {
      vec3 c;
      real r = 0.0;
      if (const auto* cap = std::get_if<capsule>(&body[i])) {
        c = 0.5 * (cap->a + cap->b);
        r = 0.5 * (cap->b - cap->a).norm() + cap->radius;
      } else if (const auto* box = std::get_if<oriented_box>(&body[i])) {
        // The capsule around the box's longest axis contains it: a tighter bound than its sphere.
        Eigen::Index k = 0;
        const real longest = box->half_extents.maxCoeff(&k);
        const vec3 half = longest * box->rotation.col(k);
        const real rest = std::sqrt(std::max(0.0, box->half_extents.squaredNorm() - longest * longest));
        bound[i] = segment_distance(box->centre - half, box->centre + half, forearm.a, forearm.b).first - rest -
                   forearm.radius;
        continue;
      } else {
        bound[i] = -std::numeric_limits<real>::infinity();  // no bound: always measured
        continue;
      }
      const real t = axis2 > 0.0 ? std::clamp((c - forearm.a).dot(axis) / axis2, 0.0, 1.0) : 0.0;
      bound[i] = (forearm.a + t * axis - c).norm() - r - forearm.radius;
    }
    std::array<std::size_t, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return bound[x] < bound[y]; });
    real best = std::numeric_limits<real>::infinity();
    const shape human{forearm};
    for (std::size_t i : order) {
      if (bound[i] >= best) break;
      if (const auto* cap = std::get_if<capsule>(&body[i])) {
        // Closed form where it is exact: the closest axis point strictly inside the forearm's axis
        // and the shapes apart, so the nearest point of the cylinder is on its side.
        const auto [d, t] = segment_distance(cap->a, cap->b, forearm.a, forearm.b);
        if (t > 0.0 && t < 1.0 && d - forearm.radius - cap->radius > 0.0) {
          best = std::min(best, d - forearm.radius - cap->radius);
          continue;
        }
      }
      best = std::min(best, ::dtplan::distance(body[i], human).distance);  // the free function, not the member
    }
    return best + forearm.radius;
  }

  /// The distance between segments [p0, p1] and [q0, q1], and the parameter t ∈ [0, 1] of the
  /// closest point q0 + t (q1 − q0) on the second (closest points of two segments, clamped).
  [[nodiscard]] static std::pair<real, real> segment_distance(const vec3& p0, const vec3& p1, const vec3& q0,
                                                              const vec3& q1) noexcept {
    const vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const real a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    real s = 0.0, t = 0.0;
    if (a <= 1e-30 && e <= 1e-30) return {r.norm(), 0.0};
    if (a <= 1e-30) {
      t = std::clamp(f / e, 0.0, 1.0);
    } else {
      const real c = d1.dot(r);
      if (e <= 1e-30) {
        s = std::clamp(-c / a, 0.0, 1.0);
      } else {
        const real b = d1.dot(d2), denom = a * e - b * b;
        s = denom > 1e-30 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
        t = (b * s + f) / e;
        if (t < 0.0) {
          t = 0.0;
          s = std::clamp(-c / a, 0.0, 1.0);
        } else if (t > 1.0) {
          t = 1.0;
          s = std::clamp((b - c) / a, 0.0, 1.0);
        }
      }
    }
    return {(p0 + s * d1 - (q0 + t * d2)).norm(), t};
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
