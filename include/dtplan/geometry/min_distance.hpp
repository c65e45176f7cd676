#pragma once
/// \file
/// `min_distance(robot_shapes, human_shapes)`: the smallest signed distance between two
/// sets of convex shapes: the paper's d_rh, "the smallest distance between robot arm and
/// human arm". A pair is unsafe in the paper when d_rh ≤ r_h (the arm radius).
#include <dtplan/geometry/distance.hpp>
#include <dtplan/geometry/shape.hpp>

#include <cstddef>
#include <limits>
#include <span>

namespace dtplan {

/// The closest pair of `min_distance`.
struct min_distance_result {
  real distance = std::numeric_limits<real>::infinity();  ///< signed; +inf when either set is empty
  std::size_t index_a = 0;       ///< which shape of the first set
  std::size_t index_b = 0;       ///< which shape of the second set
  vec3 point_a = vec3::Zero();   ///< closest (or deepest) point on it
  vec3 point_b = vec3::Zero();
  distance_status status = distance_status::separated;  ///< of the closest pair
  [[nodiscard]] bool empty() const noexcept { return distance == std::numeric_limits<real>::infinity(); }
};

/// The minimum over all |a|·|b| pairs of `distance`. Complexity: |a|·|b| distance queries.
[[nodiscard]] inline min_distance_result min_distance(std::span<const shape> a, std::span<const shape> b,
                                                      const distance_options& options = {}) {
  min_distance_result best;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const auto r = distance(a[i], b[j], options);
      if (r.distance < best.distance)
        best = {.distance = r.distance, .index_a = i, .index_b = j, .point_a = r.point_a, .point_b = r.point_b,
                .status = r.status};
    }
  return best;
}

}  // namespace dtplan
