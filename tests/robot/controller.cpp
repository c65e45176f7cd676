#include <dtplan/concepts/controller.hpp>
#include <dtplan/controller.hpp>

#include <doctest/doctest.h>

using namespace dtplan;

namespace {
// 3 x 4 x 5 cells at 2 cm.
uniform_grid<3> small_workspace() {
  return uniform_grid<3>(box<3>{{-0.30, 0.0, -0.10}, {-0.26, 0.06, -0.02}}, {0.02, 0.02, 0.02});
}
}  // namespace

static_assert(Controller<ideal_controller>);

TEST_CASE("ideal_controller: interior moves are exact grid steps") {
  const ideal_controller c(small_workspace());
  const auto& g = c.workspace();
  REQUIRE(g.size() == 3 * 4 * 5);
  const std::size_t s = g.index_of({1, 1, 2});
  CHECK(c.next(s, {1, -1, 2}) == g.index_of({2, 0, 4}));
  CHECK(c.next(s, {0, 0, 0}) == s);
  const auto d = c.apply(s, {-1, 2, -2});
  REQUIRE(d.size() == 1);
  CHECK(d.index(0) == g.index_of({0, 3, 0}));
  CHECK(d.probability(0) == 1.0);
  // The reached cell's centre is the start centre plus the move times the step.
  const auto a = g.representative(s), b = g.representative(d.index(0));
  CHECK(b[0] - a[0] == doctest::Approx(-0.02));
  CHECK(b[1] - a[1] == doctest::Approx(0.04));
  CHECK(b[2] - a[2] == doctest::Approx(-0.04));
}

TEST_CASE("ideal_controller: the edge rule") {
  const auto g = small_workspace();
  const std::size_t corner = g.index_of({2, 3, 4});
  SUBCASE("clamp (default): each axis stops at the box on its own") {
    const ideal_controller c(g);
    CHECK(c.edge() == edge_rule::clamp);
    CHECK(c.next(corner, {1, 1, 1}) == corner);
    CHECK(c.next(corner, {1, -1, 0}) == g.index_of({2, 2, 4}));
    CHECK(c.next(g.index_of({0, 0, 0}), {-5, 7, 2}) == g.index_of({0, 3, 2}));
  }
  SUBCASE("stay: a move that leaves the box is rejected whole") {
    const ideal_controller c(g, edge_rule::stay);
    CHECK(c.next(corner, {1, -1, 0}) == corner);
    CHECK(c.next(corner, {0, -1, -1}) == g.index_of({2, 2, 3}));
    CHECK(c.next(g.index_of({0, 0, 0}), {-5, 7, 2}) == g.index_of({0, 0, 0}));
  }
}

TEST_CASE("ideal_controller: a state outside the workspace is an error") {
  const ideal_controller c(small_workspace());
  CHECK_THROWS_WITH_AS((void)c.apply(60, {0, 0, 0}), doctest::Contains("not a workspace cell"), error);
}

// ---------------------------------------------------------------------------
// cartesian_controller over the iCub right arm (v1, torso blocked).

#include <dtplan/kinematics.hpp>

#include <cmath>
#include <numbers>

namespace {
icub_arm::joint_vector sim_home() {
  icub_arm::joint_vector q;
  q << 0, 0, 0, -25, 20, 0, 50, 0, 0, 0;
  return q * (std::numbers::pi / 180);
}
// 11 x 5 x 5 cells in front of the right shoulder; the far x cells are out of reach.
uniform_grid<3> reach_workspace() {
  return uniform_grid<3>(box<3>{{-0.44, 0.10, -0.04}, {-0.24, 0.18, 0.04}}, {0.02, 0.02, 0.02});
}
const cartesian_controller<icub_arm>& shared_controller() {
  static const cartesian_controller<icub_arm> c(make_icub_arm(), reach_workspace(), sim_home());
  return c;
}
}  // namespace

static_assert(Controller<cartesian_controller<icub_arm>>);

TEST_CASE("cartesian_controller: the reachability table") {
  const auto& c = shared_controller();
  const auto& g = c.workspace();
  std::size_t reachable = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto x = g.representative(i);
    const real gap = (c.hand_position(i) - Eigen::Vector3d(x[0], x[1], x[2])).norm();
    CHECK(c.reachable(i) == (gap <= 1e-3));
    CHECK(c.chain().within_limits(c.joints(i)));
    CHECK((end_effector_pose(c.chain(), c.joints(i)).translation() - c.hand_position(i)).norm() < 1e-12);
    reachable += c.reachable(i);
  }
  CHECK(reachable + c.unreachable_cells().size() == g.size());
  MESSAGE(reachable << " of " << g.size() << " cells reachable");
  // The shoulder is at about (−0.011, 0.110, 0.175) and the straight arm about 0.37 m long:
  // the cell 0.52 m away cannot be reached, the ones near the home hand can.
  CHECK_FALSE(c.reachable(g.index({-0.44, 0.10, -0.04})));
  CHECK(c.reachable(g.index({-0.28, 0.16, 0.0})));
  for (std::size_t i : c.unreachable_cells()) {
    const auto x = g.representative(i);
    CHECK((Eigen::Vector3d(x[0], x[1], x[2]) - Eigen::Vector3d(-0.0108, 0.1101, 0.1753)).norm() > 0.25);
  }
}

TEST_CASE("cartesian_controller: moves between reachable cells agree with the ideal controller") {
  const auto& c = shared_controller();
  const ideal_controller ideal(c.workspace());
  int compared = 0;
  for (std::size_t i = 0; i < c.workspace().size(); ++i) {
    if (!c.reachable(i)) continue;
    for (const std::array<int, 3> m : {std::array{1, 0, 0}, std::array{-1, 0, 0}, std::array{0, 1, -1}, std::array{1, 1, 1}}) {
      const std::size_t target = ideal.next(i, m);
      if (!c.reachable(target)) continue;
      const auto s = c.step(i, m);
      CHECK(s.target_cell == target);
      CHECK(s.converged);
      CHECK(c.chain().within_limits(s.q));
      const auto d = c.apply(i, m);
      REQUIRE(d.size() == 1);
      CHECK(d.index(0) == target);
      ++compared;
    }
  }
  CHECK(compared > 50);
}

TEST_CASE("cartesian_controller: an unreachable target leaves the hand at the closest point it finds") {
  const auto& c = shared_controller();
  const auto& g = c.workspace();
  const std::size_t from = g.index({-0.30, 0.10, 0.0});
  REQUIRE(c.reachable(from));
  // Far out along -x: the reached cell lies between the start and the target.
  const auto s = c.step(from, {-7, 0, 0});
  CHECK(s.target_cell == g.index({-0.44, 0.10, 0.0}));
  CHECK_FALSE(s.converged);
  CHECK(s.position.x() < -0.30);
  CHECK(g.representative(s.reached_cell)[0] > -0.44);
}

TEST_CASE("cartesian_controller: Gaussian execution noise integrates over the cells") {
  const auto& base = shared_controller();
  const real sigma = 0.006;
  cartesian_controller_options o;
  o.noise_sigma = sigma;
  const cartesian_controller<icub_arm> c(make_icub_arm(), reach_workspace(), sim_home(), o);
  const auto& g = c.workspace();
  const std::size_t from = g.index({-0.30, 0.14, 0.0});
  const auto d = c.apply(from, {1, 0, 0});
  CHECK(d.sum() == doctest::Approx(1.0));
  CHECK_NOTHROW(d.check());
  // The mass on the target cell, an interior cell, is the product over the axes of the
  // normal mass of [centre − h/2, centre + h/2] around the reached position.
  const auto s = c.step(from, {1, 0, 0});
  const auto centre = g.representative(s.target_cell);
  real expected = 1;
  for (int k = 0; k < 3; ++k) {
    auto cdf = [&](real x) { return 0.5 * std::erfc(-(x - s.position[k]) / (sigma * std::sqrt(2.0))); };
    expected *= cdf(centre[k] + 0.01) - cdf(centre[k] - 0.01);
  }
  // 3σ truncation renormalises by at most 1/(0.9973^3) ≈ 1.008.
  CHECK(d[static_cast<std::uint32_t>(s.target_cell)] == doctest::Approx(expected).epsilon(0.01));
  CHECK(d.size() > 1);
  // Same table as the deterministic controller, so the same reachability.
  CHECK(c.unreachable_cells() == base.unreachable_cells());
  CHECK_THROWS_AS((cartesian_controller<icub_arm>(make_icub_arm(), reach_workspace(), sim_home(), {.noise_sigma = -1.0})),
                  error);
}

TEST_CASE("cartesian_controller: tabulate gives the same distributions as computing them") {
  cartesian_controller<icub_arm> c = shared_controller();
  const std::vector<std::array<int, 3>> moves{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
  std::vector<sparse_distribution> before;
  for (std::size_t i = 0; i < c.workspace().size(); i += 7)
    for (const auto& m : moves) before.push_back(c.apply(i, m));
  c.tabulate(moves);
  std::size_t k = 0;
  for (std::size_t i = 0; i < c.workspace().size(); i += 7)
    for (const auto& m : moves) CHECK(c.apply(i, m) == before[k++]);
  CHECK_THROWS_AS((void)c.apply(c.workspace().size(), {0, 0, 0}), error);
}
