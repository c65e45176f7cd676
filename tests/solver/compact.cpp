// Value iteration over a compact (float-probability) copy of a model: the bound it reports holds for the
// original model's V* (checked against exact policy iteration on the double model), including on models
// chosen so that rounding to float matters, and a floor above epsilon is reported, not hidden.
#include <dtplan/model/compact_mdp.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/solver/compact_value_iteration.hpp>
#include <dtplan/solver/policy_evaluation.hpp>
#include <dtplan/solver/policy_iteration.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include "../cli_support.hpp"
#include "../support.hpp"
#include "generators.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

using namespace dtplan;

namespace {
real max_abs_diff(const std::vector<real>& a, const std::vector<real>& b) {
  real d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// Probabilities 1/3 and 2/3 (not floats), rewards near 1000 and γ = 0.99: the rounding of T moves V* by
// far more than a tight epsilon, unless the deficit term takes it back.
sparse_mdp thirds_chain(state_index n, real discount) {
  sparse_mdp_builder b(n, 2);
  for (state_index s = 0; s < n; ++s) {
    b.add_transition(s, 0, (s + 1) % n, 1.0 / 3.0).add_transition(s, 0, (s + 7) % n, 2.0 / 3.0);
    b.add_transition(s, 1, (s * 5 + 3) % n, 0.1).add_transition(s, 1, s, 0.9);
    b.set_reward(s, 0, 1000.0 + static_cast<real>(s % 13) * 0.25).set_reward(s, 1, 1000.5 - static_cast<real>(s % 5));
  }
  b.set_discount(discount);
  return std::move(b).build();
}
}  // namespace

TEST_CASE("compact_mdp: float copy, 32-bit offsets, rounding error within the unit roundoff of each row") {
  const sparse_mdp m = test::random_sparse_mdp(3000, 4, 8, 7);
  const compact_mdp<float> c(m);
  CHECK(c.num_states() == m.num_states());
  CHECK(c.num_transitions() == m.num_transitions());
  // Each |p − p̃| ≤ 2⁻²⁴ p, so Σ |p − p̃| ≤ 2⁻²⁴ Σ p = 2⁻²⁴ (rows sum to one).
  CHECK(c.rounding_error() > 0.0);
  CHECK(c.rounding_error() <= std::ldexp(1.0, -24) * (1.0 + 1e-12));
  // 8 + 8 bytes per non-zero and 8 + 8 per row against 4 + 4 and 4 + 4 + 8.
  CHECK(static_cast<double>(c.memory_bytes()) < 0.72 * static_cast<double>(m.memory_bytes()));
  for (state_index s : {0u, 17u, 2999u})
    for (action_index a = 0; a < 4; ++a) {
      const auto exact = m.transition(s, a);
      const auto rounded = c.transition(s, a);
      REQUIRE(rounded.size() == exact.size());
      for (std::size_t k = 0; k < exact.size(); ++k) {
        CHECK(rounded.index(k) == exact.index(k));
        CHECK(rounded.probability(k) == static_cast<real>(static_cast<float>(exact.probability(k))));
      }
    }
  // A double copy loses nothing.
  CHECK(compact_mdp<double>(m).rounding_error() == 0.0);
}

TEST_CASE("compact_mdp: offsets too narrow for the non-zeros are refused with the count") {
  const sparse_mdp m = test::random_sparse_mdp(100, 2, 4, 3);  // 800 non-zeros
  CHECK_THROWS_WITH_AS((compact_mdp<float, std::uint8_t>(m)),
                       doctest::Contains("too many non-zeros for the compact copy's offsets"), error);
}

TEST_CASE("value iteration over the float copy: the bound holds for the original model's V*") {
  const sparse_mdp m = test::random_sparse_mdp(4000, 6, 8, 20240601);
  const mdp_solution truth = solve(policy_iteration{.epsilon = 1e-11, .exact_evaluation = true}, m);
  REQUIRE(truth.status == solver_status::converged);
  const compact_mdp<float> c(m);
  for (const real eps : {1e-3, 1e-6}) {
    CAPTURE(eps);
    const mdp_solution r = solve(value_iteration{.epsilon = eps}, c);
    REQUIRE(r.status == solver_status::converged);
    CHECK(r.bound <= eps);
    CHECK(max_abs_diff(r.values, truth.values) <= r.bound + 1e-11);
    // The greedy policy is 2ε-optimal in the original model.
    const std::vector<real> v_pi = evaluate_policy(m, r.policy, m.discount());
    CHECK(max_abs_diff(v_pi, truth.values) <= 2.0 * eps + 1e-9);
    // As many sweeps as the double model needs, give or take the floor's few.
    const mdp_solution d = solve(value_iteration{.epsilon = eps}, m);
    CHECK(r.iterations <= d.iterations + 3);
  }
}

TEST_CASE("value iteration over the float copy: rounding that matters is bounded, a floor above epsilon reported") {
  const sparse_mdp m = thirds_chain(500, 0.99);
  const mdp_solution truth = solve(policy_iteration{.epsilon = 1e-7, .exact_evaluation = true}, m);
  REQUIRE(truth.status == solver_status::converged);
  const compact_mdp<float> c(m);
  MESSAGE("rounding error ", c.rounding_error(), ", V in [", *std::min_element(truth.values.begin(), truth.values.end()),
          ", ", *std::max_element(truth.values.begin(), truth.values.end()), "]");
  // Values near 1e5: rounded probabilities without the deficit term would move V* by about
  // γ/(1−γ)·2⁻²⁴·1e5 ≈ 0.6; the bound must hold all the same.
  const mdp_solution loose = solve(value_iteration{.epsilon = 1e-2}, c);
  REQUIRE(loose.status == solver_status::converged);
  CHECK(max_abs_diff(loose.values, truth.values) <= loose.bound + 1e-7);
  // 1e-6 is below what float probabilities can certify for this model: the solver says so and still
  // returns a proven bound.
  const mdp_solution tight = solve(value_iteration{.epsilon = 1e-6}, c);
  MESSAGE("float copy to 1e-6: ", to_string(tight.status), ", bound ", tight.bound, ", ", tight.iterations, " sweeps");
  CHECK(tight.status == solver_status::iteration_limit);
  CHECK(tight.bound > 1e-6);
  CHECK(std::isfinite(tight.bound));
  CHECK(max_abs_diff(tight.values, truth.values) <= tight.bound + 1e-7);
  // The double copy certifies it.
  const mdp_solution exact_copy = solve(value_iteration{.epsilon = 1e-6}, compact_mdp<double>(m));
  CHECK(exact_copy.status == solver_status::converged);
  CHECK(max_abs_diff(exact_copy.values, truth.values) <= 1e-6 + 1e-7);
}

TEST_CASE("value iteration over a compact copy refuses an undiscounted model and a bad epsilon") {
  sparse_mdp_builder b(2, 1);
  b.add_transition(0, 0, 1, 1.0).add_transition(1, 0, 1, 1.0).set_reward(0, 0, 1.0).set_discount(1.0);
  const compact_mdp<float> c(std::move(b).build());
  CHECK_THROWS_WITH_AS((void)solve(value_iteration{}, c), doctest::Contains("needs a discounted model"), error);
  CHECK_THROWS_AS((void)solve(value_iteration{.epsilon = 0.0}, compact_mdp<float>(test::random_sparse_mdp(10, 2, 2, 1))),
                  error);
}

TEST_CASE("Jacobi sweeps split across threads give the bits of one thread") {
#if defined(_OPENMP)
  constexpr bool openmp = true;
#else
  constexpr bool openmp = false;
#endif
  DTPLAN_SKIP_UNLESS_BUILT(openmp, "built without OpenMP (DTPLAN_WITH_OPENMP off or no OpenMP in the compiler)");
#if defined(_OPENMP)
  // Above detail::parallel_sweep_threshold states, so the sweeps do split.
  const sparse_mdp m = test::random_sparse_mdp(60'000, 3, 4, 11);
  const compact_mdp<float> c(m);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const mdp_solution one = solve(value_iteration{.epsilon = 1e-6}, m);
  const mdp_solution one_float = solve(value_iteration{.epsilon = 1e-6}, c);
  omp_set_num_threads(std::max(2, threads));
  const mdp_solution two = solve(value_iteration{.epsilon = 1e-6}, m);
  const mdp_solution two_float = solve(value_iteration{.epsilon = 1e-6}, c);
  omp_set_num_threads(threads);
  CHECK(one.iterations == two.iterations);
  CHECK(one.values == two.values);
  CHECK(one.policy == two.policy);
  CHECK(one.bound == two.bound);
  CHECK(one_float.iterations == two_float.iterations);
  CHECK(one_float.values == two_float.values);
  CHECK(one_float.policy == two_float.policy);
#endif
}

TEST_CASE("dtplan solve --storage float: the float copy's bound, the same value, bad uses refused") {
  using dtplan::test::quoted;
  using dtplan::test::run;
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(dtplan::test::tool()), "the dtplan tool is not built");
  const auto grid = dtplan::test::data_dir() / "grid.mdp";
  const auto exact = run("solve " + quoted(grid) + " --mdp --algorithm vi --epsilon 1e-9 --json");
  const auto rounded = run("solve " + quoted(grid) + " --mdp --algorithm vi --storage float --epsilon 1e-4 --json");
  REQUIRE(exact.status == 0);
  REQUIRE(rounded.status == 0);
  const auto e = nlohmann::json::parse(exact.out), f = nlohmann::json::parse(rounded.out);
  CHECK(e["storage"] == "double");
  CHECK(f["storage"] == "float");
  CHECK(f["status"] == "converged");
  CHECK(f["bound"].get<double>() <= 1e-4);
  CHECK(std::abs(f["value_initial"].get<double>() - e["value_initial"].get<double>()) <= f["bound"].get<double>() + 1e-9);
  CHECK(run("solve " + quoted(grid) + " --mdp --algorithm gs --storage float").status == 2);
  CHECK(run("solve " + quoted(grid) + " --mdp --storage half").status == 2);
}
