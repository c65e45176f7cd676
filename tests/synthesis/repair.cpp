// Repair (the paper's Figure 4) on a small noise-parameterised model of the catch: certify, re-plan
// after a shift, refuse when σ is too large, repair by forbidding / penalising the critical subsystem's
// actions; the noise estimate against published quantiles.
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/repair.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace dtplan;

namespace {

real phi(real x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Two reaching stages (states 0, 1), then the goal (2); 3 is the collision. The human arm sits at
// 2 + μ with Gaussian noise σ; aiming at d collides when the arm's cell is d:
// p_d = Φ((d + ½ − 2 − μ)/σ) − Φ((d − ½ − 2 − μ)/σ). Actions: aim −1, 0, +1, rest at −2, with rewards
// 8, 10, 9, 1, minus w·p_d (the expected penalty of an unsafe termination).
real collision(real d, real mu, real sigma) { return phi((d + 0.5 - 2 - mu) / sigma) - phi((d - 0.5 - 2 - mu) / sigma); }
constexpr real aims[4] = {-1, 0, 1, -2};
constexpr real gains[4] = {8, 10, 9, 1};

sparse_mdp reach_model(real mu, real sigma, real w) {
  sparse_mdp_builder b(4, 4);
  for (state_index s : {0u, 1u})
    for (action_index a = 0; a < 4; ++a) {
      const real p = collision(aims[a], mu, sigma);
      b.add_transition(s, a, 3, p).add_transition(s, a, s + 1, 1 - p).set_reward(s, a, gains[a] - w * p);
    }
  for (state_index s : {2u, 3u})
    for (action_index a = 0; a < 4; ++a) b.add_transition(s, a, s, 1.0);
  b.set_discount(1.0).set_initial_state(0);
  return std::move(b).build();
}
real two_stage_risk(real p) { return 1 - (1 - p) * (1 - p); }

// Deviations with sample mean μ and sample standard deviation σ exactly.
std::vector<real> deviations(real mu, real sigma, std::size_t n) {
  std::vector<real> z(n);
  for (std::size_t i = 0; i < n; ++i) z[i] = normal_quantile((i + 0.5) / n);
  real m = 0, ss = 0;
  for (real x : z) m += x;
  m /= n;
  for (real x : z) ss += (x - m) * (x - m);
  const real sd = std::sqrt(ss / (n - 1));
  for (real& x : z) x = mu + sigma * (x - m) / sd;
  return z;
}

state_set collision_set() {
  state_set u(4);
  u.insert(3);
  return u;
}

}  // namespace

TEST_CASE("quantiles against published tables") {
  CHECK(normal_quantile(0.975) == doctest::Approx(1.959963985).epsilon(1e-9));
  CHECK(normal_quantile(0.5) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(student_t_quantile(0.975, 9) == doctest::Approx(2.262157163).epsilon(1e-8));
  CHECK(student_t_quantile(0.975, 1) == doctest::Approx(12.70620474).epsilon(1e-8));
  CHECK(student_t_quantile(0.025, 4) == doctest::Approx(-2.776445105).epsilon(1e-8));
  CHECK(chi_squared_quantile(0.025, 9) == doctest::Approx(2.700389).epsilon(1e-6));
  CHECK(chi_squared_quantile(0.975, 9) == doctest::Approx(19.022768).epsilon(1e-6));
  // Large k: the Wilson–Hilferty approximation k(1 − 2/(9k) + z·sqrt(2/(9k)))³ is good to ~1e-5.
  const real k = 399, z = 1.959963985;
  CHECK(chi_squared_quantile(0.975, k) == doctest::Approx(k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3)).epsilon(1e-4));
}

TEST_CASE("noise estimate: mean, deviation and their intervals") {
  const std::vector<real> d{1, 2, 3, 4, 5};
  const auto e = estimate_noise(d);
  CHECK(e.samples == 5);
  CHECK(e.mu == doctest::Approx(3.0));
  CHECK(e.sigma == doctest::Approx(std::sqrt(2.5)));
  CHECK(e.mu_low == doctest::Approx(3 - 2.776445105 * std::sqrt(2.5) / std::sqrt(5.0)).epsilon(1e-8));
  CHECK(e.mu_high == doctest::Approx(3 + 2.776445105 * std::sqrt(2.5) / std::sqrt(5.0)).epsilon(1e-8));
  CHECK(e.sigma_low == doctest::Approx(std::sqrt(10 / 11.143287)).epsilon(1e-6));
  CHECK(e.sigma_high == doctest::Approx(std::sqrt(10 / 0.4844186)).epsilon(1e-6));
  CHECK(e.shifted());  // the interval [1.04, 4.96] excludes 0
  CHECK_FALSE(estimate_noise(deviations(0.0, 1.0, 50)).shifted());
  CHECK_THROWS_AS((void)estimate_noise(std::vector<real>{1.0}), error);
  const std::vector<std::vector<real>> traces{{1.5, 2.5}, {1.0}};
  const std::vector<real> nominal{1.0, 2.0, 3.0};
  CHECK(trace_deviations(traces, nominal, 0.5) == std::vector<real>{1.0, 1.0, 0.0});
  CHECK_THROWS_AS((void)trace_deviations({{1, 2, 3, 4}}, nominal), error);
}

TEST_CASE("Figure 4: certify under low noise") {
  const deterministic_policy planned(4, 1);  // aim at 0 in both stages: the nominal optimum
  const auto noise = estimate_noise(deviations(0.0, 0.5, 400));
  const auto r = assure([](real mu, real s) { return reach_model(mu, s, 50); }, planned, collision_set(), noise,
                        {.epsilon = 0.05});
  CHECK(r.status == repair_status::certified);
  CHECK(r.model_sigma == doctest::Approx(noise.sigma_high));
  CHECK(r.risk == doctest::Approx(two_stage_risk(collision(0, 0, noise.sigma_high))).epsilon(1e-9));
  CHECK(r.steps.size() == 1);
}

TEST_CASE("Figure 4: a shifted trajectory is re-planned") {
  const deterministic_policy planned(std::vector<action_index>{1, 1, 0, 0});
  const auto noise = estimate_noise(deviations(-1.5, 0.4, 400));
  REQUIRE(noise.shifted());
  const auto r = assure([](real mu, real s) { return reach_model(mu, s, 50); }, planned, collision_set(), noise,
                        {.epsilon = 0.05});
  CHECK(r.status == repair_status::certified_after_replanning);
  CHECK(r.model_mu == doctest::Approx(-1.5));
  CHECK(r.policy[0] == 0);  // aim at −1, away from the arm
  CHECK(r.policy[1] == 0);
  CHECK(r.risk == doctest::Approx(two_stage_risk(collision(-1, -1.5, noise.sigma_high))).epsilon(1e-9));
  REQUIRE(r.steps.size() == 2);
  CHECK(r.steps[0].risk == doctest::Approx(two_stage_risk(collision(0, -1.5, noise.sigma_high))).epsilon(1e-9));
  CHECK(r.steps[1].action == "replan");
  CHECK(r.steps[1].changed_states == 2);
}

TEST_CASE("Figure 4: too much noise for any policy") {
  const deterministic_policy planned(4, 1);
  const auto noise = estimate_noise(deviations(0.0, 3.0, 400));
  const auto r = assure([](real mu, real s) { return reach_model(mu, s, 50); }, planned, collision_set(), noise,
                        {.epsilon = 0.05});
  CHECK(r.status == repair_status::cannot_assure);
  // The best is to rest at −2 in both stages.
  real best = 1.0;
  for (real d : aims) best = std::min(best, collision(d, 0.0, noise.sigma_high));
  CHECK(r.best_achievable == doctest::Approx(two_stage_risk(best)).epsilon(1e-8));
  CHECK(r.reason.find("cannot be assured") != std::string::npos);
}

TEST_CASE("repair: forbid the critical subsystem's actions until safe, constrained synthesis does no worse") {
  // σ = 1 and no penalty in the reward: the plan aims at 0 (reward 10) in both stages. Each round the
  // counterexample's paths end with one stage's action, which is forbidden. Stage 0 goes to −1 at once
  // (8 + 10(1 − p₋₁) beats 9 + 10(1 − p₊₁)); stage 1 goes 0 → +1 → −1. Reward then 8 + 8(1 − p₋₁).
  const sparse_mdp m = reach_model(0.0, 1.0, 0.0);
  const state_set unsafe = collision_set();
  const deterministic_policy planned(std::vector<action_index>{1, 1, 0, 0});
  const auto r = repair_policy(m, unsafe, planned, {.epsilon = 0.05});
  CHECK(r.status == repair_status::certified_after_repair);
  CHECK(r.policy[0] == 0);
  CHECK(r.policy[1] == 0);
  const real pm = collision(-1, 0, 1), p0 = collision(0, 0, 1), p1 = collision(1, 0, 1);
  CHECK(r.risk == doctest::Approx(two_stage_risk(pm)).epsilon(1e-9));
  CHECK(r.reward == doctest::Approx(8 + 8 * (1 - pm)).epsilon(1e-9));
  REQUIRE(r.steps.size() == 4);
  const real expected[4] = {two_stage_risk(p0), 1 - (1 - pm) * (1 - p0), 1 - (1 - pm) * (1 - p1), two_stage_risk(pm)};
  for (std::size_t i = 0; i < 4; ++i) {
    CAPTURE(i);
    CHECK(r.steps[i].risk == doctest::Approx(expected[i]).epsilon(1e-9));
    if (i > 0) {
      CHECK(r.steps[i].action == "repair");
      CHECK(r.steps[i].removed_actions == 1);
      CHECK(r.steps[i].changed_states == 1);
      CHECK(r.steps[i].subsystem_states >= 2);
    }
  }
  for (const auto& s : r.steps) CHECK_FALSE(s.note.empty());
  // The synthesised policy meets ε with at least the repaired reward.
  const auto c = solve_constrained(m, unsafe, {.epsilon = 0.05});
  CHECK(c.meets_epsilon);
  CHECK(c.reward >= r.reward - 1e-9);
  // Penalising instead of forbidding reaches the same policy.
  const auto p = repair_policy(m, unsafe, planned, {.epsilon = 0.05, .mode = repair_mode::penalise});
  CHECK(p.status == repair_status::certified_after_repair);
  CHECK(p.policy == r.policy);
  // Bounded: one iteration is not enough.
  const auto one = repair_policy(m, unsafe, planned, {.epsilon = 0.05, .max_iterations = 1});
  CHECK(one.status == repair_status::not_repaired);
  CHECK(one.steps.size() == 2);
}
