#pragma once
/// \file
/// `distance(a, b)`: the signed distance between two convex shapes.
///
/// libccd 2.x computes intersection and penetration but no separation distance for
/// disjoint shapes. dtplan adds it on libccd's support-function interface: a GJK
/// distance loop (Gilbert–Johnson–Keerthi) over the Minkowski difference of the two
/// *cores* (see shape.hpp), with the closest point of each simplex found by the
/// Voronoi-region tests of Ericson's "Real-Time Collision Detection" §5.1. The
/// margins are then subtracted. When the cores themselves overlap, the depth is
/// libccd's GJK + EPA depth of the cores plus the margins: the offset of a convex set
/// deepens every interior point by the offset, so this is exact for polytope cores
/// (EPA rather than MPR because MPR's depth is only an upper bound for, e.g., two
/// crossing capsules; see `penetration_method`).
///
/// Sign: positive is the gap between the surfaces, negative the penetration depth.
#include <dtplan/geometry/penetration.hpp>
#include <dtplan/geometry/shape.hpp>

#include <array>
#include <cstddef>
#include <limits>

namespace dtplan {

/// Options of `distance`.
struct distance_options {
  real tolerance = 1e-10;           ///< GJK stops once its upper and lower bounds on the core distance differ by this (m)
  std::size_t max_iterations = 128; ///< GJK iterations; polytope cores converge in a handful
  penetration_options cores{.method = penetration_method::epa};  ///< for the depth of overlapping cores
};

/// How a distance query ended.
enum class distance_status {
  separated,        ///< the shapes are disjoint (distance > 0) or touch
  penetrating,      ///< the shapes overlap; distance is minus the depth
  iteration_limit,  ///< GJK stopped at max_iterations: distance is an upper bound within the last gap
};

/// The result of `distance`.
struct distance_result {
  real distance = std::numeric_limits<real>::infinity();  ///< signed: negative is penetration depth (m)
  vec3 point_a = vec3::Zero();  ///< closest point on a (separated) or deepest point of a in b (penetrating)
  vec3 point_b = vec3::Zero();  ///< closest point on b, or deepest point of b in a
  std::size_t iterations = 0;   ///< GJK iterations
  distance_status status = distance_status::separated;
};

namespace detail {

struct gjk_vertex {
  vec3 w;   // support point of the Minkowski difference a − b
  vec3 pa;  // its support point on a
  vec3 pb;  // its support point on b
};

struct gjk_simplex {
  std::array<gjk_vertex, 4> v;
  std::array<real, 4> lambda{};  // barycentric weights of the closest point
  int size = 0;
};

/// Replaces the simplex by the smallest sub-simplex that holds its point closest to the
/// origin, with the barycentric weights of that point. Returns false when the origin
/// is inside a full tetrahedron (the cores intersect).
inline bool reduce_to_closest(gjk_simplex& s) {
  auto keep = [&s](std::initializer_list<std::pair<int, real>> entries) {
    std::array<gjk_vertex, 4> v;  // Eigen members are not zeroed: only the n kept are read back
    int n = 0;
    for (auto [i, l] : entries) {
      v[n] = s.v[i];
      s.lambda[n] = l;
      ++n;
    }
    for (int k = 0; k < n; ++k) s.v[k] = v[k];
    s.size = n;
  };
  auto segment = [&](int ia, int ib) {
    const vec3 &a = s.v[ia].w, &b = s.v[ib].w;
    const vec3 ab = b - a;
    const real t = -a.dot(ab);
    if (t <= 0.0) return keep({{ia, 1.0}});
    const real len2 = ab.squaredNorm();
    if (t >= len2) return keep({{ib, 1.0}});
    const real u = t / len2;
    keep({{ia, 1.0 - u}, {ib, u}});
  };
  // Ericson's ClosestPtPointTriangle with the query point at the origin.
  auto triangle = [&](int ia, int ib, int ic) {
    const vec3 &a = s.v[ia].w, &b = s.v[ib].w, &c = s.v[ic].w;
    const vec3 ab = b - a, ac = c - a;
    const real d1 = -ab.dot(a), d2 = -ac.dot(a);
    if (d1 <= 0.0 && d2 <= 0.0) return keep({{ia, 1.0}});
    const real d3 = -ab.dot(b), d4 = -ac.dot(b);
    if (d3 >= 0.0 && d4 <= d3) return keep({{ib, 1.0}});
    const real vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
      const real u = d1 / (d1 - d3);
      return keep({{ia, 1.0 - u}, {ib, u}});
    }
    const real d5 = -ab.dot(c), d6 = -ac.dot(c);
    if (d6 >= 0.0 && d5 <= d6) return keep({{ic, 1.0}});
    const real vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
      const real u = d2 / (d2 - d6);
      return keep({{ia, 1.0 - u}, {ic, u}});
    }
    const real va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
      const real u = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      return keep({{ib, 1.0 - u}, {ic, u}});
    }
    const real denom = va + vb + vc;
    if (!(denom > 0.0)) return segment(ia, ib);  // degenerate (collinear) triangle
    const real v = vb / denom, w = vc / denom;
    keep({{ia, 1.0 - v - w}, {ib, v}, {ic, w}});
  };
  switch (s.size) {
    case 1: s.lambda[0] = 1.0; return true;
    case 2: segment(0, 1); return true;
    case 3: triangle(0, 1, 2); return true;
    default: break;
  }
  // Tetrahedron: the closest point lies on a face whose plane separates the origin from
  // the opposite vertex; none such means the origin is inside.
  constexpr int faces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
  gjk_simplex best = s;
  real best_d2 = std::numeric_limits<real>::infinity();
  bool outside_any = false;
  for (const auto& f : faces) {
    const vec3 &a = s.v[f[0]].w, &b = s.v[f[1]].w, &c = s.v[f[2]].w, &d = s.v[f[3]].w;
    const vec3 n = (b - a).cross(c - a);
    const real side_origin = -a.dot(n), side_d = (d - a).dot(n);
    const real scale = n.norm() * ((d - a).norm() + a.norm()) + std::numeric_limits<real>::min();
    const bool degenerate = std::abs(side_d) <= 1e-12 * scale;
    if (!(degenerate || side_origin * side_d < 0.0)) continue;
    outside_any = true;
    gjk_simplex t = s;
    t.v = {s.v[f[0]], s.v[f[1]], s.v[f[2]], s.v[f[3]]};
    t.size = 3;
    reduce_to_closest(t);
    vec3 p = vec3::Zero();
    for (int i = 0; i < t.size; ++i) p += t.lambda[i] * t.v[i].w;
    if (p.squaredNorm() < best_d2) {
      best_d2 = p.squaredNorm();
      best = t;
    }
  }
  if (!outside_any) return false;
  s = best;
  return true;
}

/// GJK over the cores. Returns the core distance (0 when they intersect) and witnesses.
struct core_distance {
  real distance = 0.0;
  vec3 pa = vec3::Zero(), pb = vec3::Zero();
  std::size_t iterations = 0;
  bool intersecting = false;
  bool converged = true;
};

inline core_distance gjk_core_distance(const shape& a, const shape& b, const distance_options& o) {
  auto support_ab = [&](const vec3& d) {
    gjk_vertex v;
    v.pa = core_support(a, d);
    v.pb = core_support(b, -d);
    v.w = v.pa - v.pb;
    return v;
  };
  gjk_simplex s;
  vec3 d0 = centre(a) - centre(b);
  if (d0.squaredNorm() == 0.0) d0 = vec3::UnitX();
  s.v[0] = support_ab(-d0);
  s.size = 1;
  s.lambda[0] = 1.0;
  vec3 v = s.v[0].w;
  core_distance out;
  const real tiny = 1e-14;
  for (std::size_t it = 1; it <= o.max_iterations; ++it) {
    out.iterations = it;
    const real v2 = v.squaredNorm();
    if (v2 <= tiny * tiny) {
      out.intersecting = true;
      return out;
    }
    const gjk_vertex w = support_ab(-v);
    // v·w / |v| is a lower bound on the distance, |v| an upper bound.
    const real vn = std::sqrt(v2);
    const real gap = vn - v.dot(w.w) / vn;
    bool duplicate = false;
    for (int i = 0; i < s.size; ++i) duplicate = duplicate || (s.v[i].w - w.w).squaredNorm() <= tiny * tiny;
    if (gap <= o.tolerance || duplicate) break;
    s.v[s.size++] = w;
    if (!reduce_to_closest(s)) {
      out.intersecting = true;
      return out;
    }
    vec3 next = vec3::Zero();
    for (int i = 0; i < s.size; ++i) next += s.lambda[i] * s.v[i].w;
    if (next.squaredNorm() >= v2) break;  // no progress: rounding floor reached
    v = next;
    if (it == o.max_iterations) out.converged = false;
  }
  out.pa = vec3::Zero();
  out.pb = vec3::Zero();
  for (int i = 0; i < s.size; ++i) {
    out.pa += s.lambda[i] * s.v[i].pa;
    out.pb += s.lambda[i] * s.v[i].pb;
  }
  out.distance = (out.pa - out.pb).norm();
  if (out.distance <= tiny) out.intersecting = true;
  return out;
}

}  // namespace detail

/// The signed distance between a and b, with the closest (or deepest) points.
///
/// Complexity: a few GJK iterations of O(1) each for polytope cores (point, segment,
/// box); curved cores (cylinders) converge to `tolerance` in tens. Exact to rounding
/// for spheres and capsules. Throws `error` for invalid shapes (negative radius, NaN).
[[nodiscard]] inline distance_result distance(const shape& a, const shape& b, const distance_options& options = {}) {
  validate(a);
  validate(b);
  const auto core = detail::gjk_core_distance(a, b, options);
  const real ma = margin(a), mb = margin(b);
  distance_result r;
  r.iterations = core.iterations;
  if (!core.intersecting) {
    const vec3 n = (core.pb - core.pa) / core.distance;  // from a towards b
    r.distance = core.distance - ma - mb;
    r.point_a = core.pa + ma * n;
    r.point_b = core.pb - mb * n;
    r.status = !core.converged ? distance_status::iteration_limit
                               : (r.distance < 0.0 ? distance_status::penetrating : distance_status::separated);
    return r;
  }
  // The cores overlap: the depth is the margins plus the cores' own penetration depth.
  const auto p = detail::ccd_penetration(a, b, options.cores, true);
  r.status = distance_status::penetrating;
  if (!p.intersecting) {  // the cores only touch
    r.distance = -(ma + mb);
    r.point_a = r.point_b = core.pa;
    return r;
  }
  r.distance = -(p.depth + ma + mb);
  r.point_a = p.contact + (0.5 * p.depth + ma) * p.direction;
  r.point_b = p.contact - (0.5 * p.depth + mb) * p.direction;
  return r;
}

}  // namespace dtplan
