// Law tests of the discretisers and of mixed-radix indexing.
#include <dtplan/discretise.hpp>
#include <dtplan/space.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <random>

using namespace dtplan;

namespace {
template <std::size_t N>
void check_grid_laws(const uniform_grid<N>& grid) {
  for (std::size_t i = 0; i < grid.size(); ++i) REQUIRE(grid.index(grid.representative(i)) == i);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    point<N> x{};
    for (std::size_t k = 0; k < N; ++k)
      x[k] = std::uniform_real_distribution<real>(grid.region().lower[k], grid.region().upper[k])(rng);
    const point<N> r = grid.representative(grid.index(x));
    for (std::size_t k = 0; k < N; ++k) REQUIRE(std::abs(r[k] - x[k]) <= 0.5 * grid.step()[k] + 1e-12);
  }
}
}  // namespace

TEST_CASE("uniform_grid: counts include both ends, as the paper's system does") {
  // x in [-0.13, 0.13] step 0.02, y in [0.57, 0.60] step 0.01, z in [0.22, 0.48] step 0.02.
  const uniform_grid<3> grid({{-0.13, 0.57, 0.22}, {0.13, 0.60, 0.48}}, {0.02, 0.01, 0.02});
  CHECK(grid.count(0) == 14);
  CHECK(grid.count(1) == 4);
  CHECK(grid.count(2) == 14);
  CHECK(grid.size() == 14 * 4 * 14);
  check_grid_laws(grid);
}

TEST_CASE("uniform_grid: laws in one, two and four dimensions") {
  check_grid_laws(uniform_grid<1>({{0.0}, {1.0}}, {0.1}));
  check_grid_laws(uniform_grid<2>({{-1.0, 2.0}, {1.0, 3.0}}, {0.5, 0.25}));
  check_grid_laws(uniform_grid<4>({{0, 0, 0, 0}, {1, 2, 3, 4}}, {1, 1, 1, 1}));
}

TEST_CASE("uniform_grid: neighbours stay inside the grid") {
  const uniform_grid<2> grid({{0.0, 0.0}, {2.0, 1.0}}, {1.0, 1.0});  // 3 x 2
  const std::size_t corner = grid.index({0.0, 0.0});
  CHECK(grid.neighbours(corner).size() == 2);
  const std::size_t middle = grid.index({1.0, 0.0});
  CHECK(grid.neighbours(middle).size() == 3);
  CHECK(grid.neighbour(middle, 0, +1) == grid.index({2.0, 0.0}));
  CHECK_FALSE(grid.neighbour(middle, 1, -1).has_value());
  CHECK(grid.neighbour(middle, 0, 2) == std::nullopt);
}

TEST_CASE("uniform_grid: out-of-box points and bad grids are rejected with clear errors") {
  const uniform_grid<2> grid({{0.0, 0.0}, {1.0, 1.0}}, {0.5, 0.5});
  CHECK_FALSE(grid.contains({1.2, 0.5}));
  CHECK_THROWS_WITH_AS((void)grid.index({1.2, 0.5}), doctest::Contains("point outside the grid"), error);
  CHECK_THROWS_WITH_AS((uniform_grid<1>({{0.0}, {1.0}}, {0.3})), doctest::Contains("not a whole number of steps"), error);
  CHECK_THROWS_WITH_AS((uniform_grid<1>({{0.0}, {1.0}}, {0.0})), doctest::Contains("not positive"), error);
  CHECK_THROWS_WITH_AS((uniform_grid<1>({{1.0}, {0.0}}, {0.1})), doctest::Contains("invalid box"), error);
}

TEST_CASE("mixed_radix: index and digits are inverse, first digit fastest") {
  const mixed_radix<3> r({14 * 4 * 14, 2, 10});
  CHECK(r.size() == 14 * 4 * 14 * 2 * 10);
  for (std::size_t i = 0; i < r.size(); i += 37) REQUIRE(r.index(r.digits(i)) == i);
  CHECK(r.index({1, 0, 0}) == 1);
  CHECK(r.index({0, 1, 0}) == 784);
  CHECK(r.index({0, 0, 1}) == 1568);
  CHECK_THROWS_AS(mixed_radix<2>({3, 0}), error);
}
