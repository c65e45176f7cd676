#pragma once
/// \file
/// Convex shapes for collision queries, each given by its support function.
///
/// Every shape is a *core* swept by a sphere of radius `margin(s)`: a sphere is a
/// point core, a capsule a segment core; a flat-ended cylinder and a box have no
/// margin (the core is the whole shape). Distances are computed between cores and
/// the margins subtracted afterwards, which is exact for sphere-swept shapes and
/// makes the GJK loop finite on polytope cores (points, segments, boxes).
///
/// Points and directions are `Eigen::Vector3d` in one common frame (for the
/// robot, the root frame of the kinematic chain).
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <variant>

namespace dtplan {

using vec3 = Eigen::Vector3d;

/// A ball: centre and radius.
struct sphere {
  vec3 centre = vec3::Zero();
  real radius = 0.0;
};

/// A capsule: the points within `radius` of the segment [a, b] (zero length: a sphere).
struct capsule {
  vec3 a = vec3::Zero();
  vec3 b = vec3::Zero();
  real radius = 0.0;
};

/// A cylinder with flat ends: the discs of `radius` at a and b and everything between.
/// The human forearm is one (length 0.30 m, radius 0.02 m in the paper).
struct cylinder {
  vec3 a = vec3::Zero();
  vec3 b = vec3::Zero();
  real radius = 0.0;
};

/// A box of half extents `half_extents` along the columns of `rotation`, centred at `centre`.
/// (Named `oriented_box` because `dtplan::box<N>` is the axis-aligned continuous space.)
struct oriented_box {
  vec3 centre = vec3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  vec3 half_extents = vec3::Zero();
};

/// Any of the convex shapes; `min_distance` takes ranges of these.
using shape = std::variant<sphere, capsule, cylinder, oriented_box>;

namespace detail {
inline vec3 unit_or_zero(const vec3& d) {
  const real n = d.norm();
  return n > 0.0 ? vec3(d / n) : vec3::Zero();
}
inline void require_radius(real r, const char* what) {
  if (!(r >= 0.0) || !std::isfinite(r))
    throw error({.message = std::string("invalid ") + what + " radius", .expected = "a finite radius >= 0",
                 .found = std::to_string(r)});
}
inline void require_finite(const vec3& p, const char* what) {
  if (!p.allFinite())
    throw error({.message = std::string("non-finite ") + what + " coordinates", .expected = "finite coordinates",
                 .found = "NaN or infinity", .hint = "check the frame or joint vector the shape was built from"});
}
}  // namespace detail

/// The sphere-sweep radius of a shape (0 for cylinders and boxes).
[[nodiscard]] inline real margin(const shape& s) {
  return std::visit(
      [](const auto& x) -> real {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, sphere> || std::is_same_v<T, capsule>) return x.radius;
        else return 0.0;
      },
      s);
}

/// The support point of the core of `s` in direction d (any point of the core when d = 0).
[[nodiscard]] inline vec3 core_support(const shape& s, const vec3& d) {
  struct visitor {
    const vec3& d;
    vec3 operator()(const sphere& x) const { return x.centre; }
    vec3 operator()(const capsule& x) const { return d.dot(x.b - x.a) > 0.0 ? x.b : x.a; }
    vec3 operator()(const cylinder& x) const {
      const vec3 axis = x.b - x.a;
      const real len2 = axis.squaredNorm();
      vec3 radial = d;
      if (len2 > 0.0) radial -= (d.dot(axis) / len2) * axis;
      const vec3 end = d.dot(axis) > 0.0 ? x.b : x.a;
      // An axial d leaves only rounding noise in `radial`: the whole end disc supports it
      // then, and its centre is the answer that does not depend on the noise.
      if (radial.squaredNorm() <= 1e-24 * d.squaredNorm()) return end;
      return end + x.radius * detail::unit_or_zero(radial);
    }
    vec3 operator()(const oriented_box& x) const {
      vec3 p = x.centre;
      for (int k = 0; k < 3; ++k) {
        const vec3 axis = x.rotation.col(k);
        p += (axis.dot(d) >= 0.0 ? 1.0 : -1.0) * x.half_extents[k] * axis;
      }
      return p;
    }
  };
  return std::visit(visitor{d}, s);
}

/// The support point of the whole shape: the core's plus the margin along d.
[[nodiscard]] inline vec3 support(const shape& s, const vec3& d) {
  return core_support(s, d) + margin(s) * detail::unit_or_zero(d);
}

/// A point inside the shape (its centre), as MPR needs.
[[nodiscard]] inline vec3 centre(const shape& s) {
  struct visitor {
    vec3 operator()(const sphere& x) const { return x.centre; }
    vec3 operator()(const capsule& x) const { return 0.5 * (x.a + x.b); }
    vec3 operator()(const cylinder& x) const { return 0.5 * (x.a + x.b); }
    vec3 operator()(const oriented_box& x) const { return x.centre; }
  };
  return std::visit(visitor{}, s);
}

/// Throws `error` for negative or non-finite sizes and non-finite coordinates.
inline void validate(const shape& s) {
  struct visitor {
    void operator()(const sphere& x) const {
      detail::require_radius(x.radius, "sphere");
      detail::require_finite(x.centre, "sphere");
    }
    void operator()(const capsule& x) const {
      detail::require_radius(x.radius, "capsule");
      detail::require_finite(x.a, "capsule");
      detail::require_finite(x.b, "capsule");
    }
    void operator()(const cylinder& x) const {
      detail::require_radius(x.radius, "cylinder");
      detail::require_finite(x.a, "cylinder");
      detail::require_finite(x.b, "cylinder");
    }
    void operator()(const oriented_box& x) const {
      detail::require_finite(x.centre, "box");
      if (!x.half_extents.allFinite() || (x.half_extents.array() < 0.0).any())
        throw error({.message = "invalid box half extents", .expected = "finite half extents >= 0",
                     .found = "a negative or non-finite extent"});
      if (!x.rotation.allFinite() || !(x.rotation.transpose() * x.rotation).isIdentity(1e-6))
        throw error({.message = "box rotation is not orthonormal", .expected = "RᵀR = I within 1e-6",
                     .found = "a matrix that is not a rotation"});
    }
  };
  std::visit(visitor{}, s);
}

}  // namespace dtplan
