#pragma once
/// \file
/// `human_forearm`: the human arm of the paper, a flat-ended cylinder (length 0.30 m,
/// radius 0.02 m) from the hand, which holds the ball, back to the elbow.
///
/// The paper parametrises the arm by one elbow angle φ ∈ [π/3, 2π/3], starting at 2π/3.
/// dtplan reads φ as the angle of the elbow-to-hand direction in the vertical plane
/// along the ball's line of motion: direction = cos φ · `along` + sin φ · `up`. With
/// the ball moving along +along, φ = 2π/3 points the forearm back against the motion
/// and π/3 forward; with the elbow held still, the hand then sweeps
/// 2·0.30·cos(π/3) = 0.30 m, the span of the paper's ball line (world x from −0.1 to
/// +0.2). The defaults of `along` and `up` are the simulator world's x and y axes
/// written in the robot root frame (facts icub.md §2.3: x_w → −y_r, y_w → +z_r).
#include <dtplan/core/error.hpp>
#include <dtplan/geometry/shape.hpp>

#include <cmath>
#include <string>

namespace dtplan {

/// Sizes and plane of the human forearm model.
struct human_forearm_params {
  real length = 0.30;             ///< m (paper, section 7)
  real radius = 0.02;             ///< m (paper, section 7)
  vec3 along{0.0, -1.0, 0.0};     ///< the ball's direction of motion (sim world +x, in root coordinates)
  vec3 up{0.0, 0.0, 1.0};         ///< vertical (sim world +y, in root coordinates)
};

/// The forearm cylinder with its hand end at `hand` and elbow angle `phi` (rad).
/// `a` is the hand end, `b` the elbow end. Throws for non-positive sizes or a
/// degenerate plane (along and up parallel or zero).
[[nodiscard]] inline cylinder human_forearm(const vec3& hand, real phi, const human_forearm_params& p = {}) {
  if (!(p.length > 0.0) || !(p.radius >= 0.0) || !std::isfinite(p.length) || !std::isfinite(p.radius))
    throw error({.message = "invalid human forearm size", .expected = "length > 0 and radius >= 0",
                 .found = "length " + std::to_string(p.length) + ", radius " + std::to_string(p.radius)});
  const vec3 e1 = p.along.normalized();
  vec3 e2 = p.up - p.up.dot(e1) * e1;  // Gram–Schmidt, so a slightly tilted `up` still spans the plane
  if (!(e2.norm() > 1e-9) || !e1.allFinite())
    throw error({.message = "human forearm plane is degenerate", .expected = "non-parallel, non-zero along and up",
                 .found = "parallel or zero axes"});
  e2.normalize();
  const vec3 dir = std::cos(phi) * e1 + std::sin(phi) * e2;  // elbow → hand
  return cylinder{.a = hand, .b = hand - p.length * dir, .radius = p.radius};
}

}  // namespace dtplan
