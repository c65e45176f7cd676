// Policies in APPL's .policy format: dtplan's survive a write/read round trip, and SARSOP's own
// Tiger policy, read by dtplan, is worth what SARSOP says (exactly and in simulation).
#include "../support.hpp"
#include "problems.hpp"

#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <doctest/doctest.h>

#include <sstream>

using namespace dtplan;

TEST_CASE("a SARSOP policy written by dtplan reads back to the same policy") {
  const auto m = test::tiger(0.95);
  const auto r = solve(sarsop{}, m);
  std::ostringstream out;
  write_appl_policy(r.policy, out, {.model = "tiger.95.POMDP"});
  const std::string text = out.str();
  CHECK(text.find("<Policy version=\"0.1\" type=\"value\" model=\"tiger.95.POMDP\"") != std::string::npos);
  CHECK(text.find("numVectors=\"" + std::to_string(r.policy.size()) + "\"") != std::string::npos);
  const auto back = parse_appl_policy(text, "round-trip");
  REQUIRE(back.size() == r.policy.size());
  belief_updater u(m);
  belief b = initial_belief(m);
  for (int k = 0; k < 5; ++k) {
    CHECK(value(back, b) == doctest::Approx(value(r.policy, b)).epsilon(1e-12));
    CHECK(action(back, b) == action(r.policy, b));
    b = update(u, b, 0, 0);
  }
}

TEST_CASE("SARSOP's Tiger policy evaluated by dtplan agrees with SARSOP's bounds") {
  const auto model = test::benchmark_file("pomdp/sarsop/Tiger.pomdp");
  const auto policy = test::benchmark_file("pomdp/example-policies/Tiger.policy");
  DTPLAN_SKIP_UNLESS(model && policy, "Tiger.pomdp or Tiger.policy not found");
  const auto m = read_pomdp(*model);
  const auto p = read_appl_policy(*policy);
  REQUIRE(p.num_states() == m.num_states());
  const belief b0 = initial_belief(m);
  // Its lower bound at b0 is SARSOP's LB, 19.3711 (facts/sarsop.md).
  CHECK(value(p, b0) == doctest::Approx(19.3711).epsilon(1e-5));
  // Executed greedily, the policy is worth at least its bound and at most V* ≤ dtplan's U.
  const auto exact = evaluate_policy_exact(m, p, {.tolerance = 1e-6});
  const auto r = solve(sarsop{}, m);
  CHECK(exact.lower >= value(p, b0) - 1e-4);
  CHECK(exact.upper <= r.upper + 1e-6);
  // Simulation (pomdpsim reports 20.0499 ± 1.823 over 1000 runs of 135 steps) covers the exact value.
  const auto sim = simulate_policy(m, p, {.episodes = 1000, .horizon = 135, .seed = 1});
  CHECK(sim.low() <= exact.upper);
  CHECK(sim.high() >= exact.lower - 0.95 * 110.0 * std::pow(0.95, 135) / 0.05);
}
