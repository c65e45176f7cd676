// Policy evaluation: Monte-Carlo simulation and exact evaluation agree with each other and
// with the solver's bounds (policy value ≤ V* ≤ U; the greedy policy of Γ is worth about L).
#include "problems.hpp"

#include <dtplan/solver/lookahead_policy.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <doctest/doctest.h>

#include <cmath>

using namespace dtplan;

TEST_CASE("exact evaluation of fixed policies on tiger has the closed forms") {
  const real g = 0.95;
  const auto m = test::tiger(g);
  // Always listen: −1/(1−γ).
  const alpha_vector_policy listen({alpha_vector{.action = 0, .values = {0.0, 0.0}}});
  const auto e = evaluate_policy_exact(m, listen, {.tolerance = 1e-6});
  CHECK(e.lower <= -1.0 / (1.0 - g) + 1e-9);
  CHECK(e.upper >= -1.0 / (1.0 - g) - 1e-9);
  CHECK(e.upper - e.lower <= 1e-6 + 1e-12);
  // Always open the left door: −45/(1−γ) from the uniform belief.
  const alpha_vector_policy open({alpha_vector{.action = 1, .values = {0.0, 0.0}}});
  const auto e2 = evaluate_policy_exact(m, open);
  CHECK((e2.lower + e2.upper) / 2 == doctest::Approx(-45.0 / (1.0 - g)).epsilon(1e-6));
}

TEST_CASE("the one-step lookahead acts on the vectors' value, not on their action tags") {
  const real g = 0.95;
  const auto m = test::tiger(g);
  // One vector, worth −20 = always listening, tagged open-left: the best-vector rule opens the left
  // door; the lookahead compares R(b, a) + γ·(−20) by hand: listen −1 − 19 = −20, open-left at b0
  // ½(−100) + ½·10 − 19 = −64, open-right at (0.99, 0.01) 0.99·10 − 0.01·100 − 19 = −10.1.
  const alpha_vector_policy values({alpha_vector{.action = 1, .values = {-20.0, -20.0}}});
  const lookahead_policy look(m, values);
  const belief b0 = initial_belief(m);
  CHECK(action(values, b0) == 1);
  CHECK(look.q_value(b0, 0) == doctest::Approx(-20.0));
  CHECK(look.q_value(b0, 1) == doctest::Approx(-64.0));
  CHECK(action(look, b0) == 0);
  belief left_likely;
  left_likely.add(0, 0.99);
  left_likely.add(1, 0.01);
  CHECK(look.q_value(left_likely, 2) == doctest::Approx(-10.1));
  CHECK(action(look, left_likely) == 2);
  // On SARSOP's converged Γ the lookahead is worth L too (Γ is uniformly improvable where it was
  // backed up), exactly evaluated.
  const auto r = solve(sarsop{.precision = 1e-3}, m);
  const auto e = evaluate_policy_exact(m, lookahead_policy(m, r.policy), {.tolerance = 1e-6});
  CHECK(e.lower >= r.lower - 1e-3);
  CHECK(e.upper <= r.upper + 1e-6);
}

TEST_CASE("the SARSOP policy: exact value, simulation and bounds agree") {
  const auto m = test::tiger(0.95);
  const auto r = solve(sarsop{.precision = 1e-3}, m);
  const auto e = evaluate_policy_exact(m, r.policy, {.tolerance = 1e-6});
  CHECK(e.upper <= r.upper + 1e-6);        // no policy beats V* ≤ U
  CHECK(e.lower >= r.lower - 1e-3);        // the greedy policy is worth its lower bound (within the gap)
  const auto sim = simulate_policy(m, r.policy, {.episodes = 4000, .horizon = 200, .seed = 7});
  CHECK(sim.episodes == 4000);
  CHECK(sim.half_width > 0.0);
  // The 95% interval covers the 200-step value (a fixed seed makes this deterministic), which differs from the
  // exact one by the tail γ^200·E[V(b_200)] ∈ γ^200·[−100, 10]/(1−γ) = [−0.0703, 0.0070].
  const real tail = std::pow(0.95, 200) / (1.0 - 0.95);
  CHECK(sim.low() <= e.upper + 100.0 * tail);
  CHECK(sim.high() >= e.lower - 10.0 * tail);
  // Same seed, same answer.
  const auto sim2 = simulate_policy(m, r.policy, {.episodes = 4000, .horizon = 200, .seed = 7});
  CHECK(sim2.mean == sim.mean);
  // The QMDP policy is worth no more than V* ≤ U either (on tiger it is close to optimal).
  const auto q = qmdp_upper_bound(m).as_policy();
  const auto eq = evaluate_policy_exact(m, q, {.tolerance = 1e-4});
  CHECK(eq.upper <= r.upper + 1e-4);
  MESSAGE("tiger.95: SARSOP policy " << e.lower << " .. " << e.upper << ", simulated " << sim.mean << " +- "
                                     << sim.half_width << ", QMDP policy " << eq.lower);
}
