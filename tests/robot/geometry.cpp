// Geometry: distances checked against closed forms that do not use GJK or libccd.
#include <dtplan/geometry.hpp>
#include <dtplan/kinematics/icub_arm.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace dtplan;

namespace {

// Closest distance between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
// Detection §5.1.9): the independent truth for capsules.
real segment_segment_distance(const vec3& p1, const vec3& q1, const vec3& p2, const vec3& q2) {
  const vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const real a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  real s = 0, t = 0;
  const real eps = 1e-300;
  if (a <= eps && e <= eps) return r.norm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const real c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const real b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

real point_segment_distance(const vec3& p, const vec3& a, const vec3& b) {
  const vec3 ab = b - a;
  const real len2 = ab.squaredNorm();
  const real t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

struct sampler {
  std::mt19937_64 rng{20261213};
  vec3 point(real half = 0.25) {
    std::uniform_real_distribution<real> u(-half, half);
    return {u(rng), u(rng), u(rng)};
  }
  real uniform(real lo, real hi) { return std::uniform_real_distribution<real>(lo, hi)(rng); }
  Eigen::Matrix3d rotation() {
    Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    return q.normalized().toRotationMatrix();
  }
};

}  // namespace

TEST_CASE("distance: capsule-capsule against the closed-form segment distance on 10,000 random pairs") {
  sampler s;
  real worst = 0;
  int penetrating = 0;
  for (int k = 0; k < 10000; ++k) {
    const capsule a{s.point(), s.point(), s.uniform(0.0, 0.05)};
    const capsule b{s.point(), s.point(), s.uniform(0.0, 0.05)};
    const real core = segment_segment_distance(a.a, a.b, b.a, b.b);
    if (core < 1e-6) continue;  // crossing cores: the depth is MPR's, tested below
    const real truth = core - a.radius - b.radius;
    const auto r = distance(a, b);
    penetrating += truth < 0;
    worst = std::max(worst, std::abs(r.distance - truth));
    // The reported points realise the distance and lie on the surfaces.
    CHECK((r.point_a - r.point_b).norm() == doctest::Approx(std::abs(truth)).epsilon(0).scale(0).epsilon(1e-6));
    CHECK(point_segment_distance(r.point_a, a.a, a.b) == doctest::Approx(a.radius).epsilon(0).scale(1).epsilon(1e-6));
  }
  MESSAGE("largest error " << worst << " m; " << penetrating << " pairs with overlapping capsules");
  CHECK(worst < 1e-6);
  CHECK(penetrating > 100);  // the sample covers the sign change
}

TEST_CASE("distance: sphere-capsule against the closed-form point-segment distance") {
  sampler s;
  real worst = 0;
  for (int k = 0; k < 10000; ++k) {
    const sphere a{s.point(), s.uniform(0.0, 0.05)};
    const capsule b{s.point(), s.point(), s.uniform(0.0, 0.05)};
    const real truth = point_segment_distance(a.centre, b.a, b.b) - a.radius - b.radius;
    worst = std::max(worst, std::abs(distance(a, b).distance - truth));
    worst = std::max(worst, std::abs(distance(b, a).distance - truth));  // symmetric
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("distance: degenerate cases") {
  SUBCASE("parallel segments, overlapping in extent") {
    const capsule a{{0, 0, 0}, {1, 0, 0}, 0.1}, b{{0.5, 0.5, 0}, {1.5, 0.5, 0}, 0.1};
    CHECK(distance(a, b).distance == doctest::Approx(0.3).epsilon(1e-12));
  }
  SUBCASE("parallel and collinear, end to end") {
    const capsule a{{0, 0, 0}, {1, 0, 0}, 0.1}, b{{1.5, 0, 0}, {2.5, 0, 0}, 0.2};
    CHECK(distance(a, b).distance == doctest::Approx(0.2).epsilon(1e-12));
  }
  SUBCASE("zero-length segments are spheres") {
    const capsule a{{0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}, 0.05};
    const capsule b{{0.1, 0.2, 0.6}, {0.1, 0.2, 0.6}, 0.05};
    CHECK(distance(a, b).distance == doctest::Approx(0.2).epsilon(1e-12));
    const sphere c{{0.5, 0.2, 0.3}, 0.1};
    CHECK(distance(a, c).distance == doctest::Approx(0.25).epsilon(1e-12));
  }
  SUBCASE("touching shapes have distance zero") {
    const sphere a{{0, 0, 0}, 0.5}, b{{1, 0, 0}, 0.5};
    CHECK(std::abs(distance(a, b).distance) < 1e-12);
    CHECK(intersect(a, sphere{{1 - 1e-9, 0, 0}, 0.5}));
    const oriented_box c{{0, 0, 0}, Eigen::Matrix3d::Identity(), {0.5, 0.5, 0.5}};
    const oriented_box d{{1, 0.2, 0.1}, Eigen::Matrix3d::Identity(), {0.5, 0.5, 0.5}};
    CHECK(std::abs(distance(c, d).distance) < 1e-9);
  }
  SUBCASE("identical shapes") {
    const capsule a{{0, 0, 0}, {1, 0, 0}, 0.1};
    const auto r = distance(a, a);
    CHECK(r.status == distance_status::penetrating);
    CHECK(r.distance < 0);
  }
  SUBCASE("invalid shapes are rejected") {
    CHECK_THROWS_AS((void)distance(sphere{{0, 0, 0}, -1.0}, sphere{{1, 0, 0}, 0.1}), error);
    CHECK_THROWS_AS((void)distance(sphere{{NAN, 0, 0}, 1.0}, sphere{{1, 0, 0}, 0.1}), error);
  }
}

TEST_CASE("distance: cylinder-cylinder lies between the enclosing and the enclosed capsules") {
  // A cylinder of radius r on [a, b] contains the capsule of radius r on the segment
  // shortened by r at each end, and is contained in the capsule of radius r on [a, b].
  sampler s;
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    auto make = [&] {
      const real r = s.uniform(0.005, 0.04);
      const vec3 c = s.point(0.2), u = s.point(1.0).normalized();
      const real h = s.uniform(r, 0.2);
      return cylinder{c - h * u, c + h * u, r};
    };
    const cylinder a = make(), b = make();
    auto inner = [](const cylinder& c) {
      const vec3 u = (c.b - c.a).normalized();
      return capsule{c.a + c.radius * u, c.b - c.radius * u, c.radius};
    };
    const real outer_d = distance(capsule{a.a, a.b, a.radius}, capsule{b.a, b.b, b.radius}).distance;
    if (outer_d <= 1e-4) continue;
    const real inner_d = distance(inner(a), inner(b)).distance;
    const auto r = distance(a, b);
    CHECK(r.status == distance_status::separated);
    CHECK(r.distance >= outer_d - 1e-9);
    CHECK(r.distance <= inner_d + 1e-9);
    ++checked;
  }
  CHECK(checked > 1000);
}

TEST_CASE("distance: cylinder and box against closed forms") {
  SUBCASE("parallel cylinders side by side, and coaxial end to end") {
    const cylinder a{{0, 0, 0}, {0, 0, 0.3}, 0.02}, b{{0.1, 0, -0.1}, {0.1, 0, 0.2}, 0.02};
    CHECK(distance(a, b).distance == doctest::Approx(0.06).epsilon(1e-9));
    const cylinder c{{0, 0, 0.4}, {0, 0, 0.7}, 0.05};
    CHECK(distance(a, c).distance == doctest::Approx(0.1).epsilon(1e-9));
  }
  SUBCASE("sphere beyond the rim of a cylinder: distance to the rim circle") {
    const cylinder a{{0, 0, 0}, {0, 0, 0.3}, 0.02};
    const sphere b{{0.1, 0.0, 0.4}, 0.01};
    const real truth = std::hypot(0.1 - 0.02, 0.1) - 0.01;
    CHECK(distance(a, b).distance == doctest::Approx(truth).epsilon(1e-8));
  }
  SUBCASE("sphere-box against the clamped point on 2,000 random pairs") {
    sampler s;
    real worst = 0;
    for (int k = 0; k < 2000; ++k) {
      const oriented_box b{s.point(), s.rotation(), {s.uniform(0.005, 0.05), s.uniform(0.005, 0.05), s.uniform(0.005, 0.05)}};
      const sphere a{s.point(), s.uniform(0.0, 0.03)};
      const vec3 local = b.rotation.transpose() * (a.centre - b.centre);
      const vec3 clamped = local.cwiseMax(-b.half_extents).cwiseMin(b.half_extents);
      const real core = (local - clamped).norm();
      if (core < 1e-6) continue;
      worst = std::max(worst, std::abs(distance(a, b).distance - (core - a.radius)));
    }
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("penetration: depths of intersecting pairs") {
  SUBCASE("spheres: r1 + r2 - |c1 - c2|, along the centre line") {
    const sphere a{{0, 0, 0}, 0.3}, b{{0.5, 0, 0}, 0.3};
    const auto p = penetration(a, b);
    REQUIRE(p.intersecting);
    CHECK(p.depth == doctest::Approx(0.1).epsilon(1e-9));
    CHECK(p.direction.x() == doctest::Approx(1.0));
    CHECK(distance(a, b).distance == doctest::Approx(-0.1).epsilon(1e-9));
  }
  SUBCASE("axis-aligned boxes: the smallest overlap") {
    const oriented_box a{{0, 0, 0}, Eigen::Matrix3d::Identity(), {1, 1, 1}};
    const oriented_box b{{1.5, 0.2, 0.1}, Eigen::Matrix3d::Identity(), {1, 1, 1}};
    const auto p = penetration(a, b);
    REQUIRE(p.intersecting);
    CHECK(p.depth == doctest::Approx(0.5).epsilon(1e-9));
    CHECK(distance(a, b).distance == doctest::Approx(-0.5).epsilon(1e-9));
  }
  SUBCASE("crossing capsules: their two radii along the common normal") {
    const capsule a{{-1, 0, 0}, {1, 0, 0}, 0.05}, b{{0, -1, 0.01}, {0, 1, 0.01}, 0.04};
    // Cores 0.01 apart: exact by the margin rule.
    CHECK(distance(a, b).distance == doctest::Approx(0.01 - 0.09).epsilon(1e-12));
    const capsule c{{0, -1, 0}, {0, 1, 0}, 0.04};  // cores cross: depth by MPR
    const auto r = distance(a, c);
    CHECK(r.status == distance_status::penetrating);
    CHECK(r.distance == doctest::Approx(-0.09).epsilon(1e-6));
  }
  SUBCASE("disjoint shapes report no penetration") {
    CHECK_FALSE(penetration(sphere{{0, 0, 0}, 0.1}, sphere{{1, 0, 0}, 0.1}).intersecting);
    CHECK_FALSE(intersect(sphere{{0, 0, 0}, 0.1}, sphere{{1, 0, 0}, 0.1}));
  }
  SUBCASE("intersect agrees with the sign of the distance") {
    sampler s;
    int agreed = 0, total = 0;
    for (int k = 0; k < 2000; ++k) {
      const capsule a{s.point(), s.point(), s.uniform(0.0, 0.05)};
      const cylinder b{s.point(), s.point(), s.uniform(0.005, 0.05)};
      const real d = distance(a, b).distance;
      if (std::abs(d) < 1e-6) continue;
      ++total;
      agreed += intersect(a, b) == (d < 0);
    }
    CHECK(agreed == total);
  }
}

TEST_CASE("min_distance: the closest pair of two sets") {
  const std::vector<shape> robot{capsule{{0, 0, 0}, {0, 0, 0.15}, 0.026}, capsule{{0, 0, 0.15}, {0.14, 0, 0.15}, 0.02},
                                 sphere{{0.2, 0, 0.15}, 0.03}};
  const std::vector<shape> human{cylinder{{0.2, 0.3, 0.0}, {0.2, 0.3, 0.3}, 0.02}, sphere{{0.0, -0.5, 0.0}, 0.1}};
  const auto r = min_distance(robot, human);
  CHECK(r.index_a == 2);
  CHECK(r.index_b == 0);
  CHECK(r.distance == doctest::Approx(0.3 - 0.03 - 0.02).epsilon(1e-9));
  CHECK(min_distance(robot, std::vector<shape>{}).empty());
}

TEST_CASE("human_forearm: a 0.30 m cylinder from the hand at elbow angle phi") {
  const vec3 hand{-0.376, 0.1, -0.0676};
  const auto up = human_forearm(hand, std::numbers::pi / 2);
  CHECK((up.a - hand).norm() == 0.0);
  CHECK((up.b - vec3(-0.376, 0.1, -0.0676 - 0.30)).norm() < 1e-12);  // elbow straight below
  CHECK(up.radius == 0.02);
  // At the paper's start (2π/3) the elbow is ahead of the hand along the ball's motion
  // (sim world +x is root −y), at π/3 behind it; the forearm length never changes.
  const auto start = human_forearm(hand, 2 * std::numbers::pi / 3), end = human_forearm(hand, std::numbers::pi / 3);
  CHECK(start.b.y() == doctest::Approx(hand.y() - 0.15));
  CHECK(end.b.y() == doctest::Approx(hand.y() + 0.15));
  CHECK((start.a - start.b).norm() == doctest::Approx(0.30));
  CHECK_THROWS_AS((void)human_forearm(hand, 1.0, {.length = 0.0}), error);
}

TEST_CASE("icub_arm_shapes: capsules and palm on the FK frames, and their distance to a forearm") {
  const auto arm = make_icub_arm();
  const auto shapes = icub_arm_shapes(arm, icub_arm::joint_vector::Zero());
  const auto& upper = std::get<capsule>(shapes[0]);
  const auto& fore = std::get<capsule>(shapes[1]);
  const auto& palm = std::get<oriented_box>(shapes[2]);
  // Frame origins at q = 0 (facts icub.md §2.2): shoulder, elbow, wrist, palm.
  CHECK((upper.a - vec3(-0.0108, 0.1101, 0.1753)).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((upper.b - vec3(-0.0108, 0.1101, 0.0230)).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((fore.a - vec3(-0.0258, 0.1101, 0.0230)).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((fore.b - vec3(-0.0108, 0.1101, -0.1143)).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((palm.centre - vec3(-0.0108, 0.0941, -0.1768)).cwiseAbs().maxCoeff() < 1e-4);
  CHECK(upper.radius == 0.026);
  CHECK(fore.radius == 0.02);
  CHECK((upper.a - upper.b).norm() == doctest::Approx(0.15228).epsilon(1e-3));  // the upper-arm DH length
  // A vertical human forearm in front of the hanging arm: its side faces the robot
  // forearm's elbow end, so the closed-form segment distance minus both radii is exact.
  const cylinder human{{-0.3, 0.1101, -0.3}, {-0.3, 0.1101, 0.2}, 0.02};
  const std::array<shape, 1> humans{human};
  const auto r = min_distance(shapes, humans);
  CHECK(r.index_a == 1);
  CHECK(r.distance == doctest::Approx(segment_segment_distance(fore.a, fore.b, human.a, human.b) - 0.04).epsilon(1e-9));
  // Moving the human forearm through the robot's forearm makes the distance negative.
  const std::array<shape, 1> through{cylinder{{-0.02, 0.1101, -0.05}, {-0.02, 0.3, -0.05}, 0.02}};
  CHECK(min_distance(shapes, through).distance < 0.0);
}
