// The law harness of the task components: every trajectory, noise model and reward term
// passes its concept's laws, and each is checked against its closed form.
#include <dtplan/concepts/reward.hpp>
#include <dtplan/concepts/trajectory.hpp>
#include <dtplan/model/task_state.hpp>
#include <dtplan/problems/forearm_cylinder.hpp>
#include <dtplan/reward.hpp>
#include <dtplan/trajectory.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <vector>

using namespace dtplan;

static_assert(Trajectory<line_trajectory>);
static_assert(Trajectory<ellipse_trajectory>);
static_assert(Trajectory<polyline_trajectory>);
static_assert(Noise<gaussian_neighbours>);
static_assert(Noise<no_noise>);
static_assert(!Noise<line_trajectory>);
static_assert(!Trajectory<gaussian_neighbours>);
static_assert(Reward<distance_cost<l2>, task_state, task_action>);
static_assert(Reward<distance_cost<l1>, task_state, task_action>);
static_assert(Reward<unsafe_penalty, task_state, task_action>);
static_assert(Reward<goal_bonus, task_state, task_action>);
static_assert(Reward<weighted_sum<distance_cost<l2>, unsafe_penalty, goal_bonus>, task_state, task_action>);
static_assert(!Reward<distance_cost<l2>, int, int>);  // a state without a hand and a target

namespace {

real dist(const point<3>& a, const point<3>& b) { return l2::distance(a, b); }

/// The laws every Trajectory keeps: samples exist, positions are finite and repeatable.
template <class T>
void trajectory_laws(const T& t) {
  REQUIRE(t.num_samples() >= 1);
  for (std::size_t k = 0; k < t.num_samples(); ++k) {
    const point<3> p = t.position(k);
    for (real c : p) CHECK(std::isfinite(c));
    CHECK(t.position(k) == p);
  }
}

}  // namespace

TEST_CASE_TEMPLATE("Trajectory laws", T, line_trajectory, ellipse_trajectory, polyline_trajectory) {
  if constexpr (std::is_same_v<T, polyline_trajectory>) {
    trajectory_laws(polyline_trajectory({{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.2, 0}}, 7));
  } else {
    trajectory_laws(T{});
  }
}

TEST_CASE("line_trajectory: x = x^ + V k with y and z constant (the paper's line)") {
  const line_trajectory t{.start = {-0.10, 0.53, 0.35}, .direction = {1, 0, 0}, .velocity = 0.02, .samples = 9};
  t.validate();
  REQUIRE(t.num_samples() == 9);
  for (std::size_t k = 0; k < 9; ++k) {
    CHECK(t.position(k)[0] == doctest::Approx(-0.10 + 0.02 * static_cast<real>(k)));
    CHECK(t.position(k)[1] == 0.53);
    CHECK(t.position(k)[2] == 0.35);
  }
  CHECK(t.position(8)[0] == doctest::Approx(0.06));
  CHECK_THROWS_AS((line_trajectory{.direction = {1, 1, 0}}.validate()), error);
  CHECK_THROWS_AS((line_trajectory{.samples = 0}.validate()), error);
}

TEST_CASE("ellipse_trajectory: samples lie on the ellipse, in its plane, a fixed angle apart") {
  const ellipse_trajectory e{.centre = {0.1, 0.5, 0.3}, .semi_axis_u = 0.1, .semi_axis_v = 0.04,
                             .u = {1, 0, 0}, .v = {0, 0, 1}, .start_angle = 0.3, .angle_step = 0.25, .samples = 12};
  e.validate();
  for (std::size_t k = 0; k < e.num_samples(); ++k) {
    const point<3> p = e.position(k);
    const real x = (p[0] - 0.1) / 0.1, z = (p[2] - 0.3) / 0.04;
    CHECK(x * x + z * z == doctest::Approx(1.0));
    CHECK(p[1] == doctest::Approx(0.5));  // the normal of the x–z plane
    CHECK(std::atan2(z, x) == doctest::Approx(std::remainder(0.3 + 0.25 * static_cast<real>(k), 2 * std::numbers::pi)));
  }
  CHECK_THROWS_AS((ellipse_trajectory{.u = {1, 0, 0}, .v = {1, 0, 0}}.validate()), error);
}

TEST_CASE("polyline_trajectory: equal arc length between samples, ends on the recorded ends") {
  // An L-shaped path of length 0.3 (0.1 along x, then 0.2 along y), recorded unevenly.
  const polyline_trajectory p({{0, 0, 0}, {0.02, 0, 0}, {0.1, 0, 0}, {0.1, 0.2, 0}}, 7);
  CHECK(p.length() == doctest::Approx(0.3));
  CHECK(p.position(0) == point<3>{0, 0, 0});
  CHECK(dist(p.position(6), {0.1, 0.2, 0}) == doctest::Approx(0.0));
  // Sample k sits at arc length 0.05 k: on the first leg for k <= 2, then up the second.
  CHECK(dist(p.position(1), {0.05, 0, 0}) == doctest::Approx(0.0));
  CHECK(dist(p.position(2), {0.1, 0, 0}) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(dist(p.position(4), {0.1, 0.1, 0}) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(polyline_trajectory({{1, 2, 3}}, 4).position(3) == point<3>{1, 2, 3});
  CHECK_THROWS_AS(polyline_trajectory({}, 3), error);
  CHECK_THROWS_AS(polyline_trajectory({{0, 0, 0}}, 0), error);
}

TEST_CASE("gaussian_neighbours: a normalised Gaussian over neighbouring offsets") {
  for (real sigma : {0.5, 1.0, 2.0, 3.0}) {
    const gaussian_neighbours n{.mu = 0.0, .sigma = sigma, .neighbours = 5};
    n.validate();
    const auto w = n.offsets();
    REQUIRE(w.size() == 5);
    real total = 0.0;
    std::set<int> seen;
    for (const auto& e : w) {
      CHECK(e.probability >= 0.0);
      total += e.probability;
      seen.insert(e.offset);
    }
    CHECK(total == doctest::Approx(1.0));
    CHECK(seen == std::set<int>{-2, -1, 0, 1, 2});
    // Closed form: w(o) / w(0) = exp(-o^2 / 2 sigma^2), symmetric in o.
    for (const auto& e : w) CHECK(e.probability / w[2].probability == doctest::Approx(std::exp(-e.offset * e.offset / (2 * sigma * sigma))));
    CHECK(w[0].probability == doctest::Approx(w[4].probability));
  }
  // sigma = 0 is the point mass; a shifted mean centres the neighbours on round(mu).
  const auto point_mass = gaussian_neighbours{.sigma = 0.0}.offsets();
  REQUIRE(point_mass.size() == 1);
  CHECK(point_mass[0] == offset_weight{0, 1.0});
  const auto shifted = gaussian_neighbours{.mu = 1.6, .sigma = 1.0, .neighbours = 3}.offsets();
  REQUIRE(shifted.size() == 3);
  CHECK(shifted[0].offset == 1);
  CHECK(shifted[2].offset == 3);
  CHECK(shifted[1].probability > shifted[0].probability);  // 2 is nearer to 1.6 than 1 is
  CHECK_THROWS_AS((gaussian_neighbours{.neighbours = 4}.validate()), error);
  CHECK_THROWS_AS((gaussian_neighbours{.sigma = -1}.validate()), error);
  const auto none = no_noise{}.offsets();
  CHECK(none.size() == 1);
  CHECK(none[0] == offset_weight{0, 1.0});
}

TEST_CASE("gaussian_neighbours: the continuous sampler has mean mu and deviation sigma in metres") {
  const gaussian_neighbours n{.mu = 0.5, .sigma = 2.0, .neighbours = 5, .metres_per_step = 0.01};
  std::mt19937_64 rng(7);
  const int count = 40000;
  real sum = 0, sum2 = 0;
  for (int i = 0; i < count; ++i) {
    const real x = n.sample(rng);
    sum += x;
    sum2 += x * x;
  }
  const real mean = sum / count, sd = std::sqrt(sum2 / count - mean * mean);
  CHECK(std::abs(mean - 0.005) < 4 * 0.02 / std::sqrt(count));
  CHECK(sd == doctest::Approx(0.02).epsilon(0.02));
  std::mt19937_64 r2(1);
  CHECK(no_noise{}.sample(r2) == 0.0);
}

TEST_CASE("reward terms: the paper's R_s = -d, R_u = -c_u, R_g = c_g, and their weighted sum") {
  task_state s, next;
  next.hand = {0.03, 0.60, 0.35};
  next.target = {0.0, 0.56, 0.35};
  const task_action a{};
  CHECK(distance_cost<l2>{.scale = 1.0}(s, a, next) == doctest::Approx(-0.05));
  CHECK(distance_cost<l1>{.scale = 1.0}(s, a, next) == doctest::Approx(-0.07));
  CHECK(distance_cost<l2>{.scale = 0.1}(s, a, next) == doctest::Approx(-0.5));
  CHECK(unsafe_penalty{.cost = 50}(s, a, next) == 0.0);
  CHECK(goal_bonus{.bonus = 500}(s, a, next) == 0.0);
  next.unsafe = true;
  next.goal = true;
  CHECK(unsafe_penalty{.cost = 50}(s, a, next) == -50.0);
  CHECK(goal_bonus{.bonus = 500}(s, a, next) == 500.0);
  weighted_sum<distance_cost<l2>, unsafe_penalty, goal_bonus> r;
  r.term<0>().scale = 1.0;
  r.term<1>().cost = 50;
  r.term<2>().bonus = 500;
  CHECK(r(s, a, next) == doctest::Approx(-0.05 - 50 + 500));
  r.weights = {2.0, 0.5, 0.1};
  CHECK(r(s, a, next) == doctest::Approx(2 * -0.05 + 0.5 * -50 + 0.1 * 500));
}

TEST_CASE("forearm_cylinder: the elbow rises over the ball at phi, distances in closed form") {
  const forearm_cylinder f{};
  f.validate();
  const point<3> ball{0.0, 0.53, 0.35};
  CHECK(f.phi(0.0) == doctest::Approx(2 * std::numbers::pi / 3));
  CHECK(f.phi(1.0) == doctest::Approx(std::numbers::pi / 3));
  CHECK(f.phi(0.5) == doctest::Approx(std::numbers::pi / 2));
  const point<3> e = f.elbow(ball, 0.5);  // straight up
  CHECK(dist(e, {0.0, 0.83, 0.35}) == doctest::Approx(0.0).epsilon(1e-12));
  const point<3> e0 = f.elbow(ball, 0.0);  // leaning back against the motion
  CHECK(e0[0] == doctest::Approx(-0.15));
  CHECK(e0[1] == doctest::Approx(0.53 + 0.3 * std::sqrt(3.0) / 2));
  // Perpendicular distance to the vertical axis, beyond the hand end, beyond the elbow end.
  CHECK(f.distance({0.01, 0.60, 0.36}, ball, 0.5) == doctest::Approx(std::sqrt(2.0) * 0.01));
  CHECK(f.distance({0.0, 0.50, 0.35}, ball, 0.5) == doctest::Approx(0.03));
  CHECK(f.distance({0.0, 0.93, 0.35}, ball, 0.5) == doctest::Approx(0.10));
  CHECK_THROWS_AS((forearm_cylinder{.length = 0}.validate()), error);
  CHECK_THROWS_AS((forearm_cylinder{.phi_start = 4.0}.validate()), error);
}
