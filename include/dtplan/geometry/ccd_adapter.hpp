#pragma once
/// \file
/// The bridge to libccd: support and centre callbacks over `dtplan::shape`, and a
/// configured `ccd_t`. This folder is the only place in dtplan that includes <ccd/ccd.h>.
#include <dtplan/geometry/shape.hpp>

#include <ccd/ccd.h>

namespace dtplan::detail {

inline vec3 from_ccd(const ccd_vec3_t* v) { return {ccdVec3X(v), ccdVec3Y(v), ccdVec3Z(v)}; }
inline void to_ccd(const vec3& p, ccd_vec3_t* out) {
  ccdVec3Set(out, static_cast<ccd_real_t>(p.x()), static_cast<ccd_real_t>(p.y()), static_cast<ccd_real_t>(p.z()));
}

/// `ccd_support_fn` over a `const shape*`: the support of the whole shape (core plus margin).
inline void ccd_shape_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  to_ccd(support(*static_cast<const shape*>(obj), from_ccd(dir)), out);
}

/// `ccd_support_fn` over a `const shape*`: the support of its core only (no margin).
inline void ccd_core_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  to_ccd(core_support(*static_cast<const shape*>(obj), from_ccd(dir)), out);
}

/// `ccd_center_fn` over a `const shape*`.
inline void ccd_shape_centre(const void* obj, ccd_vec3_t* out) { to_ccd(centre(*static_cast<const shape*>(obj)), out); }

/// A `ccd_t` for two `shape` objects (whole shapes, or their cores). libccd's default
/// iteration limit is unbounded; ours is finite so that no input can hang a query.
inline ccd_t make_ccd(ccd_real_t tolerance, unsigned long max_iterations, bool cores = false) {
  ccd_t c;
  CCD_INIT(&c);
  c.support1 = cores ? ccd_core_support : ccd_shape_support;
  c.support2 = c.support1;
  c.center1 = ccd_shape_centre;
  c.center2 = ccd_shape_centre;
  c.max_iterations = max_iterations;
  c.mpr_tolerance = tolerance;
  c.epa_tolerance = tolerance;
  c.dist_tolerance = tolerance;
  return c;
}

}  // namespace dtplan::detail
