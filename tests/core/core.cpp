#include <dtplan/core.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace dtplan;

TEST_CASE("sparse_distribution: add keeps indices sorted and sums duplicates") {
  sparse_distribution d;
  d.add(5, 0.25);
  d.add(1, 0.25);
  d.add(5, 0.25);
  d.add(3, 0.25);
  REQUIRE(d.size() == 3);
  CHECK(d.index(0) == 1);
  CHECK(d.index(1) == 3);
  CHECK(d.index(2) == 5);
  CHECK(d[5] == doctest::Approx(0.5));
  CHECK(d[4] == 0.0);
  CHECK(d.sum() == doctest::Approx(1.0));
  CHECK_NOTHROW(d.check());
  real total = 0;
  for (auto [i, p] : d) total += i * p;
  CHECK(total == doctest::Approx(0.25 * 1 + 0.25 * 3 + 0.5 * 5));
}

TEST_CASE("sparse_distribution: check names the offending entry and the sum") {
  sparse_distribution d;
  d.add(2, 0.5);
  d.add(7, 1.5);
  try {
    d.check();
    FAIL("check accepted a probability of 1.5");
  } catch (const error& e) {
    CHECK(std::string(e.what()) == "entry 1 (index 7) is not a probability: expected a value in [0, 1], found 1.500000");
  }
  sparse_distribution short_sum;
  short_sum.add(0, 0.5);
  short_sum.add(1, 0.4);
  CHECK_THROWS_WITH_AS(short_sum.check(), doctest::Contains("do not sum to one"), error);
  CHECK_NOTHROW(short_sum.check(0.2));
  short_sum.normalise();
  CHECK(short_sum[0] == doctest::Approx(5.0 / 9.0));
  CHECK_NOTHROW(short_sum.check());
  CHECK_THROWS_AS(sparse_distribution{}.normalise(), error);
}

TEST_CASE("sparse_distribution: constructors") {
  const auto u = sparse_distribution::uniform(4);
  CHECK(u.size() == 4);
  CHECK(u[3] == doctest::Approx(0.25));
  const auto p = sparse_distribution::point(9);
  CHECK(p.size() == 1);
  CHECK(p[9] == 1.0);
  const std::vector<real> dense{0.0, 0.3, 0.0, 0.7};
  const auto d = sparse_distribution::from_dense(dense);
  CHECK(d.size() == 2);
  CHECK(d.index(0) == 1);
  CHECK(d.index(1) == 3);
  sparse_distribution z;
  z.add(0, 0.0);
  z.add(1, 1.0);
  z.prune_zeros();
  CHECK(z.size() == 1);
  const sparse_row_view view = d;
  CHECK(view.size() == 2);
  CHECK(view.probability(1) == 0.7);
}

TEST_CASE("error: formats location, expectation, finding and hint") {
  const error e({.message = "bad token",
                 .where = source_location{.file = "tiger.pomdp", .line = 12, .column = 7},
                 .expected = "a number",
                 .found = "'abc'",
                 .hint = "probabilities are decimal numbers"});
  CHECK(std::string(e.what()) == "tiger.pomdp:12:7: bad token: expected a number, found 'abc'; hint: probabilities are decimal numbers");
  CHECK(e.where().line == 12);
  CHECK(e.expected() == "a number");
  CHECK(std::string(error("plain").what()) == "plain");
  CHECK(std::string(error({.message = "m", .where = source_location{.file = "f"}}).what()) == "f: m");
  CHECK(std::string(error({.message = "m", .where = source_location{.file = "", .line = 3}}).what()) == "line 3: m");
}

TEST_CASE("stop_criteria compose to the tightest limit of each kind") {
  const stop_criteria none;
  CHECK_FALSE(none.reached(1'000'000, 1e9, 0.0).has_value());
  const stop_criteria c = time_limit{5.0} | iteration_limit{100} | gap_limit{1e-3} | time_limit{2.0};
  CHECK(c.seconds == 2.0);
  CHECK(c.iterations == 100);
  CHECK_FALSE(c.reached(10, 1.0, 0.5).has_value());
  CHECK(c.reached(10, 1.0, 1e-4) == solver_status::gap_reached);
  CHECK(c.reached(100, 1.0, 0.5) == solver_status::iteration_limit);
  CHECK(c.reached(10, 2.5, 0.5) == solver_status::time_limit);
  CHECK(c.reached(100, 2.5, 1e-4) == solver_status::gap_reached);  // precision reached counts first
  CHECK(to_string(solver_status::time_limit) == "time_limit");
  CHECK(succeeded(solver_status::converged));
  CHECK_FALSE(succeeded(solver_status::iteration_limit));
}

TEST_CASE("state_set: membership, counting and set operations") {
  state_set a(130);
  a.insert(0);
  a.insert(64);
  a.insert(129);
  CHECK(a.count() == 3);
  CHECK(a.contains(64));
  CHECK_FALSE(a.contains(63));
  const state_set c = a.complement();
  CHECK(c.count() == 127);
  CHECK_FALSE(c.contains(129));
  state_set b(130);
  b.insert(64);
  b.insert(5);
  CHECK((a & b).members() == std::vector<state_index>{64});
  CHECK((a | b).count() == 4);
  state_set d = a;
  d.subtract(b);
  CHECK(d.members() == std::vector<state_index>{0, 129});
  CHECK(state_set(70, true).count() == 70);
  a.erase(0);
  CHECK(a.count() == 2);
}
