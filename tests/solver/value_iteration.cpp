// Value iteration (Jacobi, Gauss–Seidel): closed forms, hand-solved chains, the tabular fast
// path against the generic path on the same model, the undiscounted rules, and the AI-Toolbox
// generator and values of ../shared/facts/aitoolbox.md.
#include <dtplan/model.hpp>
#include <dtplan/solver.hpp>

#include "../support.hpp"
#include "generators.hpp"

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <span>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

// The same model seen only through the Mdp concept (no CSR access): the generic path.
struct implicit_view {
  const sparse_mdp* m;
  std::size_t num_states() const { return m->num_states(); }
  std::size_t num_actions() const { return m->num_actions(); }
  real discount() const { return m->discount(); }
  real reward(state_index s, action_index a) const { return m->reward(s, a); }
  sparse_distribution transition(state_index s, action_index a) const {  // a copy, as an implicit model would
    sparse_distribution d;
    for (auto [t, p] : m->transition(s, a)) d.add(t, p);
    return d;
  }
  state_index initial_state() const { return m->initial_state(); }
};
static_assert(Mdp<implicit_view>);
static_assert(!TabularMdp<implicit_view>);
static_assert(TabularMdp<sparse_mdp>);

// Chain 0 → 1 → … → n−1: action 0 "forward" (succeeds with probability p, else stays),
// action 1 "stay". Reward 1 on arriving in the last state (R(s, forward) = p for s = n−2), and
// the last state is absorbing with reward 0.
sparse_mdp chain(state_index n, real p, real gamma) {
  sparse_mdp_builder b(n, 2);
  for (state_index s = 0; s + 1 < n; ++s) {
    b.add_transition(s, 0, s + 1, p).add_transition(s, 0, s, 1.0 - p);
    b.add_transition(s, 1, s, 1.0);
  }
  b.add_transition(n - 1, 0, n - 1, 1.0).add_transition(n - 1, 1, n - 1, 1.0);
  b.set_reward(n - 2, 0, p);
  b.set_discount(gamma);
  return std::move(b).build();
}

// Closed form of the chain: from s, the expected discount of the arrival time in n−1 is
// (γp / (1 − γ(1−p)))^(n−1−s); V(s) = that to the power (n−2−s) times V(n−2), V(n−2) = p/(1 − γ(1−p)).
real chain_value(state_index n, real p, real gamma, state_index s) {
  if (s == n - 1) return 0.0;
  const real step = gamma * p / (1.0 - gamma * (1.0 - p));
  return std::pow(step, static_cast<real>(n - 2 - s)) * p / (1.0 - gamma * (1.0 - p));
}

real max_abs_diff(const std::vector<real>& a, const std::vector<real>& b) {
  real d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// V_π = (I − γ P_π)⁻¹ R_π by a dense LU (Eigen), written here: independent of the library's solvers.
std::vector<real> dense_policy_value(const sparse_mdp& m, std::span<const action_index> pi) {
  const auto n = static_cast<Eigen::Index>(m.num_states());
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd r(n);
  for (state_index s = 0; s < m.num_states(); ++s) {
    r[s] = m.reward(s, pi[s]);
    for (auto [t, p] : m.transition(s, pi[s])) A(s, t) -= m.discount() * p;
  }
  const Eigen::VectorXd v = A.partialPivLu().solve(r);
  return {v.data(), v.data() + n};
}

real q_value(const sparse_mdp& m, const std::vector<real>& v, state_index s, action_index a) {
  real q = m.reward(s, a);
  for (auto [t, p] : m.transition(s, a)) q += m.discount() * p * v[t];
  return q;
}

// V* by policy iteration over dense_policy_value, written here: stops when no action improves any state
// by more than 1e-12 (then V* − V_π ≤ 1e-12/(1−γ) by the Bellman optimality residual).
std::vector<real> optimal_values_by_lu(const sparse_mdp& m) {
  std::vector<action_index> pi(m.num_states(), 0);
  for (;;) {
    const std::vector<real> v = dense_policy_value(m, pi);
    bool improved = false;
    for (state_index s = 0; s < m.num_states(); ++s)
      for (action_index a = 0; a < m.num_actions(); ++a)
        if (q_value(m, v, s, a) > q_value(m, v, s, pi[s]) + 1e-12) pi[s] = a, improved = true;
    if (!improved) return v;
  }
}

}  // namespace

TEST_CASE("value iteration: one state with a self-loop, V = r / (1 − γ)") {
  sparse_mdp_builder b(1, 2);
  b.add_transition(0, 0, 0, 1.0).add_transition(0, 1, 0, 1.0);
  b.set_reward(0, 0, 1.0).set_reward(0, 1, 2.0).set_discount(0.9);
  const sparse_mdp m = std::move(b).build();
  for (auto order : {sweep_order::jacobi, sweep_order::gauss_seidel}) {
    const auto r = solve(value_iteration{.epsilon = 1e-9, .order = order}, m);
    CHECK(r.status == solver_status::converged);
    CHECK(r.policy[0] == 1);
    CHECK(std::abs(r.values[0] - 20.0) <= 1e-9);
    CHECK(r.bound <= 1e-9);
  }
  // One state: d_min = d_max after the first sweep, so McQueen's bounds are exact at once.
  const auto r = solve(value_iteration{.epsilon = 1e-9}, m);
  CHECK(r.iterations == 1);
}

TEST_CASE("value iteration: chain with slip against its closed form, Jacobi and Gauss–Seidel") {
  const state_index n = 20;
  const real p = 0.7, gamma = 0.9;
  const sparse_mdp m = chain(n, p, gamma);
  for (auto order : {sweep_order::jacobi, sweep_order::gauss_seidel}) {
    CAPTURE(static_cast<int>(order));
    const auto r = solve(value_iteration{.epsilon = 1e-10, .order = order}, m);
    REQUIRE(r.status == solver_status::converged);
    CHECK(r.bound <= 1e-10);
    for (state_index s = 0; s < n; ++s) {
      CAPTURE(s);
      CHECK(std::abs(r.values[s] - chain_value(n, p, gamma, s)) <= 1e-10);
      if (s + 1 < n) CHECK(r.policy[s] == 0);
    }
  }
  // The guarantee is honest: the true error is within the reported bound at a loose epsilon too.
  for (real eps : {1e-2, 1e-4, 1e-6}) {
    const auto r = solve(value_iteration{.epsilon = eps}, m);
    REQUIRE(r.status == solver_status::converged);
    for (state_index s = 0; s < n; ++s) CHECK(std::abs(r.values[s] - chain_value(n, p, gamma, s)) <= r.bound + 1e-14);
  }
}

TEST_CASE("value iteration: Gauss–Seidel in a favourable order needs fewer sweeps than Jacobi") {
  // Reversed chain: the goal is state 0 and forward moves go to lower indices, so one in-place
  // sweep in state order carries the reward the whole way.
  const state_index n = 30;
  sparse_mdp_builder b(n, 1);
  b.add_transition(0, 0, 0, 1.0);
  for (state_index s = 1; s < n; ++s) b.add_transition(s, 0, s - 1, 1.0);
  b.set_reward(1, 0, 1.0).set_discount(0.95);
  const sparse_mdp m = std::move(b).build();
  const auto j = solve(value_iteration{.epsilon = 1e-8}, m);
  const auto gs = solve(value_iteration{.epsilon = 1e-8, .order = sweep_order::gauss_seidel}, m);
  REQUIRE(j.status == solver_status::converged);
  REQUIRE(gs.status == solver_status::converged);
  CHECK(gs.iterations < j.iterations);
  for (state_index s = 1; s < n; ++s) CHECK(std::abs(gs.values[s] - std::pow(0.95, s - 1.0)) <= 1e-8);
  CHECK(max_abs_diff(j.values, gs.values) <= 2e-8);
}

TEST_CASE("value iteration: Gauss–Seidel on a well-mixing model hands over to Jacobi's two-sided bounds") {
  // Eight random successors per row: Jacobi's McQueen bound contracts far faster than γ per sweep, while
  // Gauss–Seidel's one-sided bound cannot; the solver must notice and not sweep ten times longer.
  const sparse_mdp m = test::random_sparse_mdp(2000, 4, 8, 7);
  const auto jacobi = solve(value_iteration{.epsilon = 1e-6}, m);
  const auto gs = solve(value_iteration{.epsilon = 1e-6, .order = sweep_order::gauss_seidel}, m);
  REQUIRE(jacobi.status == solver_status::converged);
  REQUIRE(gs.status == solver_status::converged);
  CHECK(gs.iterations <= 2 * jacobi.iterations);
  for (state_index s = 0; s < m.num_states(); ++s) CHECK(std::abs(gs.values[s] - jacobi.values[s]) <= 2e-6);
  // A grid mixes slowly: there Gauss–Seidel keeps its advantage.
  const sparse_mdp grid = test::gridrand_mdp(30, 40, 5);
  const auto grid_jacobi = solve(value_iteration{.epsilon = 1e-6}, grid);
  const auto grid_gs = solve(value_iteration{.epsilon = 1e-6, .order = sweep_order::gauss_seidel}, grid);
  CHECK(grid_gs.iterations < grid_jacobi.iterations);
}

TEST_CASE("value iteration: tabular fast path and generic path agree on the same model") {
  const sparse_mdp m = test::random_sparse_mdp(300, 4, 5, 7);
  const implicit_view v{&m};
  for (auto order : {sweep_order::jacobi, sweep_order::gauss_seidel}) {
    const auto a = solve(value_iteration{.epsilon = 1e-10, .order = order}, m);
    const auto b = solve(value_iteration{.epsilon = 1e-10, .order = order}, v);
    REQUIRE(a.status == solver_status::converged);
    REQUIRE(b.status == solver_status::converged);
    CHECK(a.iterations == b.iterations);
    CHECK(max_abs_diff(a.values, b.values) == 0.0);  // same arithmetic in the same order
    CHECK(a.policy == b.policy);
  }
}

TEST_CASE("value iteration: Jacobi and Gauss–Seidel agree to 1e-9 on random models, bounds are sound") {
  // V* from outside the library: on small models the best of every deterministic policy, each evaluated by a
  // dense LU; on the 500-state ones policy iteration over the same dense LU.
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    CAPTURE(seed);
    const bool small = seed > 3;
    const sparse_mdp m = small ? test::random_sparse_mdp(6, 3, 3, seed, 0.99) : test::random_sparse_mdp(500, 6, 4, seed, 0.99);
    std::vector<real> exact;
    if (small) {
      // 3⁶ = 729 policies; the optimal one dominates every other in every state.
      std::vector<action_index> pi(6, 0), best;
      real best_sum = -1e300;
      std::vector<real> pointwise_max(6, -1e300);
      for (int code = 0; code < 729; ++code) {
        for (int s = 0, c = code; s < 6; ++s, c /= 3) pi[s] = static_cast<action_index>(c % 3);
        const std::vector<real> v = dense_policy_value(m, pi);
        const real sum = std::accumulate(v.begin(), v.end(), 0.0);
        for (int s = 0; s < 6; ++s) pointwise_max[s] = std::max(pointwise_max[s], v[s]);
        if (sum > best_sum) best_sum = sum, best = pi, exact = v;
      }
      REQUIRE(max_abs_diff(exact, pointwise_max) <= 1e-12);
      CHECK(max_abs_diff(exact, optimal_values_by_lu(m)) <= 1e-9);
    } else {
      exact = optimal_values_by_lu(m);
    }
    const auto j = solve(value_iteration{.epsilon = 1e-6}, m);
    const auto gs = solve(value_iteration{.epsilon = 1e-10, .order = sweep_order::gauss_seidel}, m);
    REQUIRE(j.status == solver_status::converged);
    REQUIRE(gs.status == solver_status::converged);
    CHECK(max_abs_diff(exact, gs.values) <= gs.bound + 1e-11);
    CHECK(max_abs_diff(exact, gs.values) <= 1e-9);
    CHECK(max_abs_diff(exact, j.values) <= j.bound + 1e-11);
    // The greedy policy of a 1e-6 solution is 2ε-optimal: its exact value (dense LU) is within 2e-6 of V*.
    const auto vpi = dense_policy_value(m, j.policy.actions());
    for (std::size_t s = 0; s < vpi.size(); ++s) CHECK(exact[s] - vpi[s] <= 2e-6 + 1e-11);
    // The library's sparse-LU evaluation agrees with the dense one.
    CHECK(max_abs_diff(evaluate_policy(m, j.policy, m.discount()), vpi) <= 1e-9);
  }
}

TEST_CASE("value iteration: limits, progress, discount override, bad input") {
  const sparse_mdp m = chain(50, 0.5, 0.99);
  const auto r = solve(value_iteration{.epsilon = 1e-12, .stop = iteration_limit{5}}, m);
  CHECK(r.status == solver_status::iteration_limit);
  CHECK(r.iterations == 5);
  CHECK(std::isfinite(r.bound));
  // Even at the limit the bound holds.
  for (state_index s = 0; s < 50; ++s) CHECK(std::abs(r.values[s] - chain_value(50, 0.5, 0.99, s)) <= r.bound + 1e-12);

  std::size_t reports = 0;
  const auto p = solve(value_iteration{.epsilon = 1e-3, .progress = [&](const progress_report& rep) {
                                         ++reports;
                                         CHECK(rep.stage == "value_iteration");
                                         CHECK(rep.lower <= rep.upper);
                                       }},
                       m);
  CHECK(reports == p.iterations);

  const auto o = solve(value_iteration{.epsilon = 1e-10, .discount = 0.5}, m);
  CHECK(std::abs(o.values[48] - chain_value(50, 0.5, 0.5, 48)) <= 1e-10);

  CHECK_THROWS_AS((void)solve(value_iteration{.epsilon = 0.0}, m), error);
  CHECK_THROWS_AS((void)solve(value_iteration{.discount = 1.5}, m), error);
  const std::vector<real> wrong(3, 0.0);
  CHECK_THROWS_AS((void)solve(value_iteration{.initial_values = wrong}, m), error);
}

TEST_CASE("value iteration, γ = 1: stochastic shortest path solved exactly, improper models not certified") {
  // Cost −1 per step, forward succeeds with probability p: V(s) = −(n−1−s)/p. Every policy is
  // proper only if "stay" is removed, so use one action here.
  const state_index n = 10;
  const real p = 0.25;
  sparse_mdp_builder b(n, 1);
  for (state_index s = 0; s + 1 < n; ++s) {
    b.add_transition(s, 0, s + 1, p).add_transition(s, 0, s, 1.0 - p);
    b.set_reward(s, 0, -1.0);
  }
  b.add_transition(n - 1, 0, n - 1, 1.0);
  const sparse_mdp ssp = std::move(b).build();
  REQUIRE(analyse_absorption(ssp).all_policies_proper());
  for (auto order : {sweep_order::jacobi, sweep_order::gauss_seidel}) {
    const auto r = solve(value_iteration{.epsilon = 1e-6, .order = order}, ssp);
    REQUIRE(r.status == solver_status::converged);
    CHECK(r.bound <= 1e-9);
    for (state_index s = 0; s < n; ++s) CHECK(std::abs(r.values[s] + (n - 1.0 - s) / p) <= 1e-9);
  }

  // With the "stay" action of chain() and γ = 1, staying forever is a policy that never reaches the
  // goal: zero-reward loops make L have many fixed points, and no rule can certify a value.
  const sparse_mdp improper = chain(6, 0.5, 1.0);
  const auto info = analyse_absorption(improper);
  CHECK_FALSE(info.all_policies_proper());
  CHECK(info.absorbing.contains(5));
  CHECK(info.can_avoid_forever.count() == 5);
  const auto r = solve(value_iteration{.epsilon = 1e-6, .stop = iteration_limit{1000}}, improper);
  CHECK(r.status != solver_status::converged);
  CHECK(r.bound == std::numeric_limits<real>::infinity());

  // A positive reward on a loop: values grow without bound and the solver says so.
  sparse_mdp_builder g(2, 1);
  g.add_transition(0, 0, 0, 1.0).add_transition(1, 0, 1, 1.0).set_reward(0, 0, 1.0);
  const auto grow = solve(value_iteration{.stop = iteration_limit{100}}, std::move(g).build());
  CHECK(grow.status == solver_status::iteration_limit);
  CHECK(grow.values[0] == doctest::Approx(100.0));
}

TEST_CASE("value iteration, γ = 1: no convergence claimed at an ε finer than the values can carry") {
  // Cost 1 per step, forward with p = 3·2⁻³⁶ (1 − p is exact, so rows sum to exactly 1): V(s) =
  // −(n−1−s)/p, |V(0)| = 2³⁷/3 ≈ 4.6e10. The double nearest 2³⁶/3 is 2⁻¹⁸/3 ≈ 1.3e-6 away (2³⁷/3: 2.5e-6),
  // so no vector of doubles is within ε = 1e-6 of V*: "converged" would be false whatever the values.
  const state_index n = 3;
  const real p = 3.0 * std::ldexp(1.0, -36);
  sparse_mdp_builder b(n, 1);
  for (state_index s = 0; s + 1 < n; ++s) b.add_transition(s, 0, s + 1, p).add_transition(s, 0, s, 1.0 - p).set_reward(s, 0, -1.0);
  b.add_transition(n - 1, 0, n - 1, 1.0).set_discount(1.0);
  const sparse_mdp ssp = std::move(b).build();
  REQUIRE(analyse_absorption(ssp).all_policies_proper());
  const auto r = solve(value_iteration{.epsilon = 1e-6, .order = sweep_order::gauss_seidel}, ssp);
  long double error = 0.0L;
  for (state_index s = 0; s < n; ++s) {
    const long double exact = -static_cast<long double>(n - 1 - s) * std::ldexp(1.0L, 36) / 3.0L;
    error = std::max(error, std::abs(static_cast<long double>(r.values[s]) - exact));
  }
  CAPTURE(static_cast<double>(error));
  CAPTURE(r.bound);
  REQUIRE(error > 1e-6L);  // the premise: no double is closer
  CHECK(r.status != solver_status::converged);
  CHECK(static_cast<long double>(r.bound) >= error);  // the bound reported is a real bound
}

TEST_CASE("value iteration, γ = 1: a certification stopped at its step cap says so") {
  // Goal 0; from i = 1..n "jump" (action 0) reaches it at cost C, "step" (action 1) moves to i − 1 at
  // cost 1: V*(i) = −i. Policy iteration from "jump everywhere" improves one state per step: n + 1 evaluations.
  const state_index n = 20;
  sparse_mdp_builder b(n + 1, 2);
  b.add_transition(0, 0, 0, 1.0).add_transition(0, 1, 0, 1.0);
  for (state_index s = 1; s <= n; ++s) {
    b.add_transition(s, 0, 0, 1.0).set_reward(s, 0, -1e4);
    b.add_transition(s, 1, s - 1, 1.0).set_reward(s, 1, -1.0);
  }
  b.set_discount(1.0);
  const sparse_mdp m = std::move(b).build();
  const bellman_operator<sparse_mdp> op(m, 1.0);
  deterministic_policy pi(std::vector<action_index>(n + 1, 0));
  std::vector<real> values;
  const auto cut = detail::certify_by_policy_iteration(m, op, pi, values, 5);
  CHECK(cut.steps == 5);
  CHECK_FALSE(cut.stable);
  CHECK(values[n] == doctest::Approx(-1e4));  // still a policy's value, far below V*(n) = −n
  const auto full = detail::certify_by_policy_iteration(m, op, pi, values, 100);
  CHECK(full.stable);
  for (state_index s = 0; s <= n; ++s) CHECK(values[s] == doctest::Approx(-static_cast<real>(s)));
  // The solver's own run ends stable, with a bound a hand check confirms: N̄ ≤ n steps, residual ~ rounding.
  const auto r = solve(value_iteration{.epsilon = 1e-6}, m);
  CHECK(r.status == solver_status::converged);
  for (state_index s = 0; s <= n; ++s) CHECK(std::abs(r.values[s] + s) <= r.bound + 1e-12);
  CHECK(r.bound <= 1e-9);
}

TEST_CASE("AI-Toolbox generator: regenerated instances match the fingerprints of shared/benchmarks/mdp") {
  struct instance {
    const char* meta;
    sparse_mdp (*make)();
  };
  const instance instances[] = {
      {"mdp/random_N10584_A16_K8.meta", [] { return test::random_sparse_mdp(10584, 16, 8, 20240601); }},
      {"mdp/gridrand_84x126_seed777.meta", [] { return test::gridrand_mdp(84, 126, 777); }},
  };
  for (const auto& inst : instances) {
    const auto file = test::benchmark_file(inst.meta);
    DTPLAN_SKIP_UNLESS(file, inst.meta << " not available");
    std::ifstream in(*file);
    std::string line;
    std::size_t nnz = 0;
    double fp_p = 0.0, fp_r = 0.0;
    while (std::getline(in, line)) {
      if (line.rfind("nnz=", 0) == 0) nnz = std::stoull(line.substr(4));
      if (line.rfind("fingerprint_sum_p_times_s2plus1=", 0) == 0) fp_p = std::stod(line.substr(32));
      if (line.rfind("fingerprint_sum_r=", 0) == 0) fp_r = std::stod(line.substr(18));
    }
    const sparse_mdp m = inst.make();
    CAPTURE(inst.meta);
    CHECK(m.num_transitions() == nnz);
    double sp = 0.0, sr = 0.0;
    for (state_index s = 0; s < m.num_states(); ++s)
      for (action_index a = 0; a < m.num_actions(); ++a) {
        for (auto [t, p] : m.transition(s, a)) sp += p * (t + 1.0);
        sr += m.reward(s, a);
      }
    CHECK(sp == doctest::Approx(fp_p).epsilon(1e-12));
    CHECK(sr == doctest::Approx(fp_r).epsilon(1e-12));
    CHECK(check_model(m).ok());
  }
}

TEST_CASE("AI-Toolbox values: dtplan's certified values match within AI-Toolbox's stopping error") {
  // ../shared/facts/aitoolbox.md: V[0], min, max, mean of AI-Toolbox's VI (error up to about 2e-5).
  struct expected {
    sparse_mdp (*make)();
    double v0, min, max, mean;
  };
  const expected cases[] = {
      {[] { return test::random_sparse_mdp(10584, 16, 8, 20240601); }, 18.8368076546, 18.5000874255, 18.9992109102,
       18.8885265793},
      {[] { return test::gridrand_mdp(84, 126, 777); }, 16.2278804812, 13.8219705639, 19.2626770865, 16.1071169837},
  };
  for (const auto& c : cases) {
    const sparse_mdp m = c.make();
    const auto r = solve(value_iteration{.epsilon = 1e-7}, m);
    REQUIRE(r.status == solver_status::converged);
    const auto [lo, hi] = std::minmax_element(r.values.begin(), r.values.end());
    const double mean = std::accumulate(r.values.begin(), r.values.end(), 0.0) / static_cast<double>(r.values.size());
    const double tol = 2e-5 + r.bound;
    CHECK(std::abs(r.values[0] - c.v0) <= tol);
    CHECK(std::abs(*lo - c.min) <= tol);
    CHECK(std::abs(*hi - c.max) <= tol);
    CHECK(std::abs(mean - c.mean) <= tol);
    MESSAGE(m.metadata().source << ": " << r.iterations << " sweeps, bound " << r.bound << ", V[0] "
                                << r.values[0] << " (AI-Toolbox " << c.v0 << ")");
  }
}
