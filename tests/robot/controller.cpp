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
  CHECK_THROWS_WITH_AS(c.apply(60, {0, 0, 0}), doctest::Contains("not a workspace cell"), error);
}
