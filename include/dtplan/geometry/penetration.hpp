#pragma once
/// \file
/// `intersect(a, b)` and `penetration(a, b)` by libccd: MPR (Minkowski portal
/// refinement, the default) or GJK + EPA (expanding polytope).
#include <dtplan/geometry/ccd_adapter.hpp>
#include <dtplan/geometry/shape.hpp>

#include <cstddef>

namespace dtplan {

/// Which libccd algorithm computes a penetration.
enum class penetration_method {
  /// MPR: fast; the depth is measured along the direction its portal converges to,
  /// which is the minimum translation for spheres and for polytope faces met head on,
  /// and an upper bound on it otherwise (e.g. two crossing capsules).
  mpr,
  /// GJK + EPA: the minimum translation distance, exact for polytopes and within the
  /// tolerance for curved shapes (at more iterations).
  epa,
};

/// Options of libccd's penetration and intersection queries.
struct penetration_options {
  penetration_method method = penetration_method::mpr;
  real tolerance = 1e-9;              ///< MPR portal / EPA boundary tolerance (m)
  std::size_t max_iterations = 1000;  ///< bound on refinement steps (libccd's default has none)
};

/// True when the shapes overlap or touch, by MPR (or GJK when `method` is epa).
/// Exactly touching shapes may be reported either way. Complexity: a few support
/// calls for clearly separated shapes; O(max_iterations) at worst.
[[nodiscard]] inline bool intersect(const shape& a, const shape& b, const penetration_options& options = {}) {
  const ccd_t c = detail::make_ccd(static_cast<ccd_real_t>(options.tolerance), options.max_iterations);
  return (options.method == penetration_method::mpr ? ccdMPRIntersect(&a, &b, &c) : ccdGJKIntersect(&a, &b, &c)) == 1;
}

/// The result of `penetration`.
struct penetration_result {
  bool intersecting = false;      ///< false: the shapes are disjoint and the other fields are zero
  real depth = 0.0;               ///< how far b must move along `direction` to separate (m)
  vec3 direction = vec3::Zero();  ///< unit direction in which to translate b by `depth` to separate the shapes
  vec3 contact = vec3::Zero();    ///< libccd's contact point: midway between the two deepest points
};

namespace detail {
inline penetration_result ccd_penetration(const shape& a, const shape& b, const penetration_options& o, bool cores) {
  const ccd_t c = make_ccd(static_cast<ccd_real_t>(o.tolerance), o.max_iterations, cores);
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  ccdVec3Set(&dir, 0, 0, 0);
  ccdVec3Set(&pos, 0, 0, 0);
  const int ret = o.method == penetration_method::mpr ? ccdMPRPenetration(&a, &b, &c, &depth, &dir, &pos)
                                                      : ccdGJKPenetration(&a, &b, &c, &depth, &dir, &pos);
  if (ret != 0) return {};
  return {.intersecting = true, .depth = static_cast<real>(depth), .direction = from_ccd(&dir),
          .contact = from_ccd(&pos)};
}
}  // namespace detail

/// Penetration depth, direction and contact point of two overlapping shapes, by libccd
/// (MPR unless `options.method` says otherwise; see `penetration_method`).
[[nodiscard]] inline penetration_result penetration(const shape& a, const shape& b,
                                                    const penetration_options& options = {}) {
  return detail::ccd_penetration(a, b, options, false);
}

}  // namespace dtplan
