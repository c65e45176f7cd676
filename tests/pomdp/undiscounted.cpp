// Undiscounted POMDPs (γ = 1): SARSOP on models whose absorbing goal makes the total reward
// finite, against hand-solved values, and the refusal (with the reason) of the others.
#include "../support.hpp"
#include "exact_values.hpp"
#include "problems.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/model/check_model.hpp>
#include <dtplan/model/unroll_horizon.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/undiscounted_pomdp.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace dtplan;

namespace {
// Tiger that ends: states tiger-left (0), tiger-right (1), done (2, absorbing); listen (0) costs 1
// and hears the tiger's side with 0.85; opening a door (1 left, 2 right) ends the problem, paying 10
// for the free door and −100 for the tiger's. "Always listen" never ends (a cost of 1 per step forever).
sparse_pomdp tiger_that_ends() {
  sparse_pomdp_builder b(3, 3, 2);
  for (state_index s = 0; s < 2; ++s) {
    b.add_transition(s, 0, s, 1.0).add_transition(s, 1, 2, 1.0).add_transition(s, 2, 2, 1.0);
    b.set_reward(s, 0, -1.0);
    b.set_reward(s, 1, s == 0 ? -100.0 : 10.0);
    b.set_reward(s, 2, s == 1 ? -100.0 : 10.0);
  }
  for (action_index a = 0; a < 3; ++a) b.add_transition(2, a, 2, 1.0);
  for (state_index s = 0; s < 3; ++s) {
    if (s < 2) b.add_observation(0, s, s, 0.85).add_observation(0, s, 1 - s, 0.15);
    else b.add_observation(0, s, 0, 1.0);
    b.add_observation(1, s, 0, 1.0).add_observation(2, s, 0, 1.0);
  }
  b.set_discount(1.0);
  b.set_initial_belief(sparse_distribution::from_dense(std::vector<real>{0.5, 0.5, 0.0}));
  return std::move(b).build();
}

// Its optimal value by hand: the belief is a function of k = #hear-left − #hear-right, P(left | k) =
// 1 / (1 + r^k), r = 0.15/0.85. Value iteration over k ∈ [−K, K] (opening forced at ±K; K = 40 makes the
// truncation negligible: the belief there is 1 − 1e-30 sure).
real tiger_that_ends_value() {
  const int k_max = 40;
  const real r = 0.15 / 0.85;
  std::vector<real> v(2 * k_max + 1, 0.0), open(v.size());
  for (int k = -k_max; k <= k_max; ++k) {
    const real p = 1.0 / (1.0 + std::pow(r, k));
    open[k + k_max] = std::max(10.0 * p - 100.0 * (1 - p), 10.0 * (1 - p) - 100.0 * p);
  }
  v = open;
  for (int it = 0; it < 100000; ++it) {
    real diff = 0.0;
    for (int k = -k_max + 1; k < k_max; ++k) {
      const real p = 1.0 / (1.0 + std::pow(r, k));
      const real hear_left = 0.85 * p + 0.15 * (1 - p);
      const real listen = -1.0 + hear_left * v[k + 1 + k_max] + (1 - hear_left) * v[k - 1 + k_max];
      const real x = std::max(open[k + k_max], listen);
      diff = std::max(diff, std::abs(x - v[k + k_max]));
      v[k + k_max] = x;
    }
    if (diff < 1e-14) break;
  }
  return v[k_max];
}
}  // namespace

TEST_CASE("the tiger that ends: hand-solved value, threshold 3 by gambler's ruin") {
  const real v = tiger_that_ends_value();
  // Listen until one side leads by 3, then open: P(right door) = 1/(1+r³), E[listens] = 3/0.7·(1−r³)/(1+r³).
  const real r3 = std::pow(0.15 / 0.85, 3);
  const real win = 1.0 / (1.0 + r3), steps = 3.0 / 0.7 * (1.0 - r3) / (1.0 + r3);
  CHECK(v == doctest::Approx(-steps + 10.0 * win - 100.0 * (1.0 - win)).epsilon(1e-12));
  CHECK(v == doctest::Approx(5.160).epsilon(1e-3));
}

TEST_CASE("SARSOP on an undiscounted model whose goal absorbs: the tiger that ends") {
  const auto m = tiger_that_ends();
  const auto a = analyse_undiscounted(m);
  REQUIRE(a.solvable);
  CHECK(a.absorption.absorbing.contains(2));
  CHECK_FALSE(a.absorption.all_policies_proper());  // listening forever
  CHECK(a.proper_actions == std::vector<action_index>{1, 2});
  const real exact = tiger_that_ends_value();
  const auto r = solve(sarsop{.precision = 1e-4, .timeout_s = 10.0}, m);
  CHECK(r.status == solver_status::gap_reached);
  CHECK(r.lower <= exact + 1e-9);
  CHECK(r.upper >= exact - 1e-9);
  CHECK(r.upper - r.lower <= 1e-4);
  // The policy, executed, earns at least L and at most V*: its exact value by a linear solve on its policy
  // graph (listen until one side leads by the threshold, then open), not the α·b of its own vectors.
  const auto executed = test::policy_graph_value(m, r.policy);
  REQUIRE(executed);
  CHECK(executed->value >= r.lower - 1e-7);
  CHECK(executed->value <= exact + 1e-7);
  // The policy ends every episode and earns about L.
  const auto sim = simulate_policy(m, r.policy, {.episodes = 4000, .horizon = 500, .seed = 3});
  CHECK(std::abs(sim.mean - r.lower) <= sim.half_width);
}

TEST_CASE("undiscounted models without a finite total reward are refused with the reason") {
  // No absorbing state: tiger with γ = 1 resets forever.
  const auto t = test::tiger(1.0);
  CHECK_FALSE(analyse_undiscounted(t).solvable);
  CHECK(analyse_undiscounted(t).reason.find("absorbing") != std::string::npos);
  CHECK_THROWS_AS((void)solve(sarsop{}, t), error);
  // A free loop that avoids the goal: listening costs nothing.
  sparse_pomdp_builder b(2, 2, 1);
  b.add_transition(0, 0, 0, 1.0).add_transition(0, 1, 1, 1.0).add_transition(1, 0, 1, 1.0).add_transition(1, 1, 1, 1.0);
  b.set_reward(0, 0, 0.0).set_reward(0, 1, 1.0);
  for (action_index a = 0; a < 2; ++a) b.add_observation(a, 0, 0, 1.0).add_observation(a, 1, 0, 1.0);
  b.set_discount(1.0);
  b.set_initial_belief(sparse_distribution::point(0));
  const auto free_loop = std::move(b).build();
  const auto fa = analyse_undiscounted(free_loop);
  CHECK_FALSE(fa.solvable);
  CHECK(fa.reason.find("forever") != std::string::npos);
  try {
    (void)solve(sarsop{}, free_loop);
    FAIL("expected a refusal");
  } catch (const error& e) {
    CHECK(std::string(e.what()).find("forever") != std::string::npos);
  }
}

TEST_CASE("SARSOP on the undiscounted benchmark files with an absorbing goal") {
  const auto line4 = test::benchmark_file("pomdp/pomdpfiles-jl/line4-2goals.POMDP");
  DTPLAN_SKIP_UNLESS(line4, "benchmark files absent");
  {
    // One observation: a blind problem. By hand, from the uniform start: always-left is worth
    // (V1 + V2)/4 with V1 = 0.8 + 0.1 V1 + 0.1 V2, V2 = 0.8 V1 + 0.1 V2, i.e. 34/73; the MDP's
    // optimum (left in 1, right in 2) is 1 from both, so QMDP = (1 + 0.9)/4 = 0.475.
    const auto m = read_pomdp(*line4);
    const auto a = analyse_undiscounted(m);
    REQUIRE(a.solvable);
    CHECK(a.absorption.all_policies_proper());
    const belief b0 = initial_belief(m);
    CHECK(undiscounted_qmdp_bound(m, a).value(b0) == doctest::Approx(0.475).epsilon(1e-12));
    real blind = -1e300;
    for (const auto& v : undiscounted_blind_lower_bound(m, a)) blind = std::max(blind, v.dot(b0));
    CHECK(blind == doctest::Approx(34.0 / 73.0).epsilon(1e-12));
    const auto r = solve(sarsop{.timeout_s = 10.0}, m);
    CHECK(r.status == solver_status::gap_reached);
    CHECK(r.lower >= 34.0 / 73.0 - 1e-9);
    CHECK(r.lower <= r.upper);
    CHECK(r.upper <= 0.475 + 1e-9);
    const auto sim = simulate_policy(m, r.policy, {.episodes = 4000, .horizon = 400, .seed = 5});
    CHECK(std::abs(sim.mean - r.lower) <= sim.half_width);
  }
  const auto bulkhead = test::benchmark_file("pomdp/pomdpfiles-jl/bulkhead.A.POMDP");
  REQUIRE(bulkhead);
  {
    // Inspections repeat forever if the policy never ships or scraps: every such loop costs, so the
    // model is accepted. Its beliefs under repeated inspection converge without repeating, and
    // without discounting the upper bound tightens slowly there: only soundness is checked here
    // (SARSOP itself aborts on this file), and that the policy earns its lower bound.
    const auto m = read_pomdp(*bulkhead);
    const auto a = analyse_undiscounted(m);
    REQUIRE(a.solvable);
    CHECK_FALSE(a.absorption.all_policies_proper());
    const belief b0 = initial_belief(m);
    real blind = -1e300;
    for (const auto& v : undiscounted_blind_lower_bound(m, a)) blind = std::max(blind, v.dot(b0));
    const real fib = undiscounted_fib_bound(m, undiscounted_qmdp_bound(m, a)).value(b0);
    const auto r = solve(sarsop{.timeout_s = 1.0}, m);
    CHECK(r.lower <= r.upper);
    CHECK(r.lower > blind + 1.0);  // backups found plans better than shipping or scrapping at once
    CHECK(r.upper < fib - 1.0);
    const auto sim = simulate_policy(m, r.policy, {.episodes = 4000, .horizon = 200, .seed = 7});
    MESSAGE("bulkhead.A: L " << r.lower << ", U " << r.upper << " (blind " << blind << ", FIB " << fib
                             << "), simulated " << sim.mean << " +- " << sim.half_width);
    CHECK(std::abs(sim.mean - r.lower) <= sim.half_width);
  }
  // The other undiscounted files are refused with a reason, never an assertion.
  for (const char* f : {"pomdp/cassandra/concert.POMDP", "pomdp/pomdpfiles-jl/learning.c2.POMDP",
                        "pomdp/pomdpfiles-jl/cheng.D3-1.POMDP", "pomdp/cassandra/bridge-repair.POMDP"}) {
    CAPTURE(f);
    const auto path = test::benchmark_file(f);
    REQUIRE(path);
    const auto m = read_pomdp(*path);
    CHECK_FALSE(analyse_undiscounted(m).solvable);
    CHECK_THROWS_AS((void)solve(sarsop{}, m), error);
  }
}

TEST_CASE("a finite horizon given by the user: SARSOP on the unrolled model brackets the exhaustive H-step value") {
  for (real g : {1.0, 0.95}) {
    const auto m = test::tiger(g);
    test::exhaustive_solver exact(m);
    for (std::size_t h : {1u, 2u, 3u, 6u}) {
      CAPTURE(g);
      CAPTURE(h);
      const sparse_pomdp u = unroll_horizon(m, h);
      CHECK(u.num_states() == h * m.num_states() + 1);
      CHECK(check_model(u).ok());
      const real v = exact.value(test::dense(initial_belief(m), m.num_states()), h);
      const auto r = solve(sarsop{.precision = 1e-6}, u);
      CHECK(r.status == solver_status::gap_reached);
      CHECK(r.lower <= v + 1e-9);
      CHECK(r.upper >= v - 1e-9);
      CHECK(r.upper - r.lower <= 1e-6);
    }
  }
  // Hand-solved undiscounted tiger: one step, listen (−1); two, listen twice (−2): one listen
  // leaves 0.85, where opening is worth 0.85·10 − 0.15·100 = −6.5.
  const auto t = test::tiger(1.0);
  CHECK(solve(sarsop{.precision = 1e-9}, unroll_horizon(t, 1)).lower == doctest::Approx(-1.0).epsilon(1e-9));
  CHECK(solve(sarsop{.precision = 1e-9}, unroll_horizon(t, 2)).lower == doctest::Approx(-2.0).epsilon(1e-9));
  CHECK_THROWS_AS((void)unroll_horizon(t, 0), error);
  CHECK_THROWS_AS((void)unroll_horizon(t, std::size_t{1} << 31), error);
}

namespace {
// Goal 0 (absorbing); from i = 1..n, "jump" (action 0) reaches the goal at cost C, "step" (action 1)
// moves to i − 1 at cost 1. V*(i) = −i (C > n). Policy iteration from the proper policy "jump
// everywhere" improves one state per step, from the goal outwards: it needs n steps.
sparse_pomdp jump_or_step(state_index n, real cost) {
  sparse_pomdp_builder b(n + 1, 2, 1);
  for (action_index a = 0; a < 2; ++a) b.add_transition(0, a, 0, 1.0);
  for (state_index s = 1; s <= n; ++s) {
    b.add_transition(s, 0, 0, 1.0).set_reward(s, 0, -cost);
    b.add_transition(s, 1, s - 1, 1.0).set_reward(s, 1, -1.0);
  }
  for (action_index a = 0; a < 2; ++a)
    for (state_index s = 0; s <= n; ++s) b.add_observation(a, s, 0, 1.0);
  b.set_discount(1.0).set_initial_belief(sparse_distribution::point(n));
  return std::move(b).build();
}
}  // namespace

TEST_CASE("undiscounted SARSOP brackets V* when the QMDP bound needs more than 1,000 policy-iteration steps") {
  const state_index n = 1100;
  const sparse_pomdp m = jump_or_step(n, 1e4);
  const real v_star = -static_cast<real>(n);  // transitions are deterministic: the belief stays a point
  const auto r = solve(sarsop{}, m);
  CHECK(r.lower <= v_star + 1e-9);
  CHECK(r.upper >= v_star - 1e-9);
}

TEST_CASE("undiscounted QMDP: policy iteration cut short by its cap is no upper bound, and says so") {
  const state_index n = 200;
  const sparse_pomdp m = jump_or_step(n, 1e4);
  const real v_star = -static_cast<real>(n);
  const undiscounted_analysis a = analyse_undiscounted(m);
  REQUIRE(a.solvable);
  const belief b0 = initial_belief(m);
  // At a cap below n steps the table is a policy's value, below V*: it says it is no bound.
  const q_bound cut = undiscounted_qmdp_bound(m, a, 50);
  CHECK(cut.status == solver_status::iteration_limit);
  CHECK_FALSE(cut.sound);
  CHECK(cut.value(b0) < v_star);
  CHECK_FALSE(undiscounted_fib_bound(m, cut).sound);
  const q_bound full = undiscounted_qmdp_bound(m, a, 2 * n);
  CHECK(full.status == solver_status::converged);
  CHECK(full.sound);
  CHECK(full.value(b0) == doctest::Approx(v_star).epsilon(1e-12));
  CHECK(undiscounted_fib_bound(m, full).sound);
  // SARSOP refuses to start from a table that is no bound, and says which limit to raise.
  CHECK_THROWS_WITH_AS((void)solve(sarsop{.bounds = {.max_iterations = 50}}, m), doctest::Contains("max_iterations"),
                       error);
}
