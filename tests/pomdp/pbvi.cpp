// PBVI and Perseus: sound lower bounds that approach V* on tiger; PBVI's finite horizon
// against exhaustive finite-horizon VI, also on an undiscounted model.
#include "../support.hpp"
#include "problems.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/solver/pbvi.hpp>

#include <doctest/doctest.h>

using namespace dtplan;

using test::dense;

TEST_CASE("PBVI and Perseus on tiger: below V*, and close to it") {
  const auto m = test::tiger(0.95);
  test::exhaustive_solver exact(m);
  const auto [lo, hi] = exact.bracket(dense(initial_belief(m), 2), 400);
  const auto p = solve(pbvi{.expansions = 6}, m);
  CHECK(p.lower <= hi + 1e-9);
  CHECK(p.upper >= lo - 1e-9);
  CHECK(p.lower >= lo - 0.5);
  CHECK(p.beliefs > 1);
  const auto q = solve(perseus{.beliefs = 200, .iterations = 300}, m);
  CHECK(q.lower <= hi + 1e-9);
  CHECK(q.lower >= lo - 0.5);
  CHECK(q.status != solver_status::time_limit);
  CHECK_THROWS_AS((void)solve(perseus{}, test::tiger(1.0)), error);
  CHECK_THROWS_AS((void)solve(pbvi{}, test::tiger(1.0)), error);
}

TEST_CASE("PBVI with a horizon solves the finite-horizon problem, discounted or not") {
  for (real g : {0.95, 1.0}) {
    CAPTURE(g);
    const auto m = test::tiger(g);
    test::exhaustive_solver exact(m);
    const real v = exact.value(dense(initial_belief(m), 2), 6);
    const auto r = solve(pbvi{.expansions = 6, .horizon = 6}, m);
    CHECK(r.status == solver_status::converged);
    CHECK(r.lower <= v + 1e-9);
    CHECK(r.upper >= v - 1e-9);
    // Tiger's 6-step beliefs are few (listening counts): the expanded set reaches the optimum.
    CHECK(r.lower == doctest::Approx(v).epsilon(1e-6));
  }
  const auto path = test::benchmark_file("pomdp/cassandra/concert.POMDP");
  DTPLAN_SKIP_UNLESS(path, "concert.POMDP not found");
  const auto m = read_pomdp(*path);
  REQUIRE(m.discount() == 1.0);
  test::exhaustive_solver exact(m);
  const real v = exact.value(dense(initial_belief(m), m.num_states()), 5);
  const auto r = solve(pbvi{.horizon = 5}, m);
  CHECK(r.lower <= v + 1e-9);
  CHECK(r.upper >= v - 1e-9);
}
