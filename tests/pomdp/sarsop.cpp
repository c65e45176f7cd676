// The SARSOP-like solver against independent truth: exhaustive belief-space value
// iteration (tiger, random POMDPs), the MDP value on a fully observable POMDP, and
// SARSOP's own recorded bounds.
#include "exact_values.hpp"
#include "problems.hpp"

#include <dtplan/model/unroll_horizon.hpp>
#include <dtplan/solver/detail/chunked_vector.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <doctest/doctest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

using namespace dtplan;

using test::dense;

TEST_CASE("SARSOP on tiger brackets the exact value from exhaustive belief-space VI") {
  for (real g : {0.75, 0.95}) {
    CAPTURE(g);
    const auto m = test::tiger(g);
    test::exhaustive_solver exact(m);
    const int horizon = g < 0.9 ? 80 : 400;
    const auto [lo, hi] = exact.bracket(dense(initial_belief(m), 2), horizon);
    REQUIRE(hi - lo < 1e-4);
    const auto r = solve(sarsop{.precision = 1e-3, .timeout_s = 20.0}, m);
    CHECK(r.status == solver_status::gap_reached);
    CHECK(r.upper - r.lower <= 1e-3);
    CHECK(r.lower <= hi + 1e-9);
    CHECK(r.upper >= lo - 1e-9);
    // The policy, executed, earns at least L and at most V* ≤ U: its exact value by a linear solve on its
    // policy graph, not the α·b of its own vectors.
    const auto executed = test::policy_graph_value(m, r.policy);
    REQUIRE(executed);
    CHECK(executed->value >= r.lower - 1e-7);
    CHECK(executed->value <= hi + 1e-7);
  }
  // SARSOP's recorded bounds for tiger.95 (facts/sarsop.md): 19.3711 .. 19.3721.
  const auto r = solve(sarsop{}, test::tiger(0.95));
  CHECK(r.lower <= 19.3721 + 1e-6);
  CHECK(r.upper >= 19.3711 - 1e-6);
}

TEST_CASE("SARSOP on random POMDPs brackets exhaustive finite-horizon VI") {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    CAPTURE(seed);
    const auto m = test::random_pomdp(3, 2, 2, 0.3, seed);
    test::exhaustive_solver exact(m);
    const auto [lo, hi] = exact.bracket(dense(initial_belief(m), 3), 9);
    const auto r = solve(sarsop{.precision = 1e-5, .timeout_s = 20.0}, m);
    CHECK(r.status == solver_status::gap_reached);
    CHECK(r.lower <= hi + 1e-9);
    CHECK(r.upper >= lo - 1e-9);
    CHECK(r.upper - r.lower <= 1e-5);
  }
}

TEST_CASE("SARSOP with leaf beliefs dropped and recomputed: the same bounds, still sound") {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    CAPTURE(seed);
    const auto m = test::random_pomdp(6, 3, 4, 0.9, seed);
    // Six steps of exhaustive VI ended at the blind and QMDP bounds: V* within γ⁶·(U0 − L0), about 1.4 wide
    // here, where ending at the reward range (exhaustive_solver::bracket) left 8 to 10, more than |V*|.
    const auto [lo, hi] = test::tight_bracket(m, dense(initial_belief(m), 6), 6);
    CHECK(hi - lo < 1.6);
    const auto kept = solve(sarsop{.precision = 1e-12, .stop = iteration_limit{60}}, m);
    const auto dropped = solve(sarsop{.precision = 1e-12, .stop = iteration_limit{60}, .leaf_belief_budget_mb = 0.0}, m);
    CHECK(dropped.iterations == kept.iterations);
    CHECK(dropped.lower == doctest::Approx(kept.lower).epsilon(1e-9));
    CHECK(dropped.upper == doctest::Approx(kept.upper).epsilon(1e-9));
    CHECK(dropped.lower <= hi + 1e-9);
    CHECK(dropped.upper >= lo - 1e-9);
    // The 6-step problem itself has an exact value (exhaustive VI, no tail): SARSOP on the unrolled model,
    // with leaf beliefs kept or dropped, reaches it within 1e-6.
    const real v6 = test::exhaustive_solver(m).value(dense(initial_belief(m), 6), 6);
    const sparse_pomdp u = unroll_horizon(m, 6);
    for (double budget_mb : {64.0, 0.0}) {
      CAPTURE(budget_mb);
      const auto r = solve(sarsop{.precision = 1e-6, .timeout_s = 20.0, .leaf_belief_budget_mb = budget_mb}, u);
      CHECK(r.status == solver_status::gap_reached);
      CHECK(r.lower <= v6 + 1e-9);
      CHECK(r.upper >= v6 - 1e-9);
    }
  }
}

TEST_CASE("a fully observable POMDP gives the MDP's value") {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    CAPTURE(seed);
    const auto m = test::fully_observable(12, 3, 0.9, seed);
    const auto v = test::mdp_values(m);
    const auto r = solve(sarsop{.precision = 1e-4, .timeout_s = 20.0}, m);
    CHECK(r.status == solver_status::gap_reached);
    CHECK(r.lower <= v[0] + 1e-9);
    CHECK(r.upper >= v[0] - 1e-9);
    CHECK(r.lower == doctest::Approx(v[0]).epsilon(1e-4));
  }
}

TEST_CASE("SARSOP stops at its limits with sound bounds and reports progress") {
  const auto m = test::tiger(0.95);
  std::vector<progress_report> reports;
  const auto r = solve(sarsop{.precision = 1e-12,
                              .stop = iteration_limit{5},
                              .progress_interval_s = 0.0,
                              .progress = [&](const progress_report& p) { reports.push_back(p); }},
                       m);
  CHECK(r.status == solver_status::iteration_limit);
  CHECK(r.iterations == 5);
  CHECK(r.lower <= r.upper);
  REQUIRE(reports.size() >= 2);
  CHECK(reports.back().stage == "sarsop");
  CHECK(reports.back().lower == doctest::Approx(r.lower));
  CHECK(reports.back().size == r.policy.size());
  CHECK(sarsop_progress_line(reports.back()).size() > 20);
  // A longer run only tightens the bounds (both stay sound).
  const auto r2 = solve(sarsop{.precision = 1e-12, .stop = iteration_limit{50}}, m);
  CHECK(r2.lower >= r.lower - 1e-9);
  CHECK(r2.upper <= r.upper + 1e-9);
  CHECK(r2.lower <= r.upper + 1e-9);
  const auto r3 = solve(sarsop{.timeout_s = 0.0}, m);
  CHECK(r3.status == solver_status::time_limit);
  CHECK_THROWS_AS((void)solve(sarsop{}, test::tiger(1.0)), error);
}

TEST_CASE("SARSOP with delta-dominance pruning keeps sound bounds and reaches the gap") {
  const auto m = test::tiger(0.95);
  test::exhaustive_solver exact(m);
  const auto [lo, hi] = exact.bracket(dense(initial_belief(m), 2), 400);
  for (real delta : {0.0, 0.01, 0.1}) {
    CAPTURE(delta);
    const auto r = solve(sarsop{.precision = 1e-3, .timeout_s = 20.0, .prune_growth = 1.1, .delta = delta}, m);
    CHECK(r.status == solver_status::gap_reached);
    CHECK(r.lower <= hi + 1e-9);
    CHECK(r.upper >= lo - 1e-9);
    const auto executed = test::policy_graph_value(m, r.policy);
    REQUIRE(executed);
    CHECK(executed->value >= r.lower - 1e-7);
    CHECK(executed->value <= hi + 1e-7);
  }
  // At one prune δ-dominance keeps a superset of what plain pruning keeps; with δ = 2 (the simplex's L1
  // diameter) it keeps almost everything, so the run ends with at least as many vectors.
  const auto plain = solve(sarsop{.precision = 1e-3, .stop = iteration_limit{40}, .prune_growth = 1.1}, m);
  const auto wide = solve(sarsop{.precision = 1e-3, .stop = iteration_limit{40}, .prune_growth = 1.1, .delta = 2.0}, m);
  CHECK(wide.policy.size() >= plain.policy.size());
}

TEST_CASE("the belief tree's pooled storage: runs stay contiguous across chunks, indices stay valid") {
  detail::chunked_vector<std::uint32_t> pool(100, 8);  // chunks of 256: a run of up to 100 never straddles two
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t n = 1; n <= 100; n += 7) {
    const std::size_t first = pool.append(n);
    CHECK(first / 256 == (first + n - 1) / 256);
    for (std::size_t k = 0; k < n; ++k) pool[first + k] = static_cast<std::uint32_t>(n * 1000 + k);
    runs.emplace_back(first, n);
  }
  for (auto [first, n] : runs) {
    const auto r = pool.run(first, n);
    REQUIRE(r.size() == n);
    for (std::size_t k = 0; k < n; ++k) CHECK(r[k] == n * 1000 + k);
  }
  const std::size_t keep = runs[3].first + runs[3].second;
  pool.truncate(keep);
  CHECK(pool.size() == keep);
  const std::size_t again = pool.append(5);
  CHECK(again >= keep);
  CHECK(pool[runs[2].first] == runs[2].second * 1000);
}
