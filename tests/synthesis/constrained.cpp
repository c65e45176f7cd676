// Constrained synthesis on small MDPs whose constrained optima are solved by hand (the
// occupation-measure LP worked out in the comments), Pmin, infeasibility and the trade-off curve.
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/induced_dtmc.hpp>

#include "../../benchmarks/constrained_global_baseline.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace dtplan;

namespace {

// 0: decide; 1: goal; 2: unsafe (both absorbing). Action 0 "safe": reward 1, to the goal.
// Action 1 "risky": reward 3, then unsafe 0.2, goal 0.3, back to 0 with 0.5.
// Randomising q on "risky": risk x = 0.2q/(1 − 0.5q), reward V = (1 + 2q)/(1 − 0.5q).
// risk ≤ ε ⇔ q ≤ ε/(0.2 + 0.5ε); the stationary randomised policy is optimal (Altman), so
// the optimum is V(q(ε)): ε = 0.1 → q = 0.4, V = 1.8/0.8 = 2.25; ε ≥ 0.4 → q = 1, V = 6.
sparse_mdp retry_model() {
  sparse_mdp_builder b(3, 2);
  b.add_transition(0, 0, 1, 1.0).set_reward(0, 0, 1.0);
  b.add_transition(0, 1, 2, 0.2).add_transition(0, 1, 1, 0.3).add_transition(0, 1, 0, 0.5).set_reward(0, 1, 3.0);
  for (state_index s : {1u, 2u})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  b.set_discount(1.0).set_initial_state(0);
  return std::move(b).build();
}
state_set unsafe_of(std::size_t n, std::initializer_list<state_index> states) {
  state_set u(n);
  for (auto s : states) u.insert(s);
  return u;
}

real retry_optimum(real eps) {
  const real q = std::min(1.0, eps / (0.2 + 0.5 * eps));
  return (1 + 2 * q) / (1 - 0.5 * q);
}

// 0: left (action 0, to 1) or right (action 1, to 2), reward 0. In 1: a = reward 10, unsafe 0.3;
// b = reward 4, safe. In 2: a = reward 7, unsafe 0.1; b = reward 2, safe. 3 goal, 4 unsafe.
// LP over the four end options (reward, risk): La (10, .3), Lb (4, 0), Ra (7, .1), Rb (2, 0), ε = 0.05:
// the optimum mixes Lb and Ra with weight 1/2 each: 5.5 (La + Lb gives 5, Ra + Rb 4.5). So the
// policy randomises at state 0 (right with 1/2) and is deterministic elsewhere (b in 1, a in 2).
sparse_mdp two_stage() {
  sparse_mdp_builder b(5, 2);
  b.add_transition(0, 0, 1, 1.0).add_transition(0, 1, 2, 1.0);
  b.add_transition(1, 0, 4, 0.3).add_transition(1, 0, 3, 0.7).set_reward(1, 0, 10.0);
  b.add_transition(1, 1, 3, 1.0).set_reward(1, 1, 4.0);
  b.add_transition(2, 0, 4, 0.1).add_transition(2, 0, 3, 0.9).set_reward(2, 0, 7.0);
  b.add_transition(2, 1, 3, 1.0).set_reward(2, 1, 2.0);
  for (state_index s : {3u, 4u})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  b.set_discount(1.0).set_initial_state(0);
  return std::move(b).build();
}

}  // namespace

TEST_CASE("constrained synthesis: the retry model's hand-solved optimum") {
  const sparse_mdp m = retry_model();
  const state_set unsafe = unsafe_of(3, {2});
  const auto r = solve_constrained(m, unsafe, {.epsilon = 0.1});
  CHECK(r.status == constrained_status::constrained);
  CHECK(r.reward == doctest::Approx(2.25).epsilon(1e-9));
  CHECK(r.risk == doctest::Approx(0.1).epsilon(1e-9));
  CHECK(r.checked_risk == doctest::Approx(0.1).epsilon(1e-9));
  CHECK(r.meets_epsilon);
  REQUIRE(r.mixing_state);
  CHECK(*r.mixing_state == 0);
  CHECK(r.mixing_probability == doctest::Approx(0.4).epsilon(1e-9));  // on the risky action (π_lo's)
  CHECK(r.infeasible_policy[0] == 1);
  CHECK(r.feasible_policy[0] == 0);
  // Weak duality: the bound is above the optimum, and tight here.
  CHECK(r.upper_bound >= r.reward - 1e-9);
  CHECK(r.upper_bound - r.reward < 1e-6);
  CHECK(r.min_risk == doctest::Approx(0.0));
  // The verifier on the returned randomised policy, independently.
  const std::vector<state_label> labels{{"bad", [](state_index s) { return s == 2; }}};
  const auto chain = induce(m, r.policy, labels);
  CHECK(check(chain, "P=? [ F \"bad\" ]").value == doctest::Approx(0.1).epsilon(1e-6));
}

TEST_CASE("constrained synthesis: inactive constraint, zero budget and the trade-off curve") {
  const sparse_mdp m = retry_model();
  const state_set unsafe = unsafe_of(3, {2});
  const auto free = solve_constrained(m, unsafe, {.epsilon = 0.5});
  CHECK(free.status == constrained_status::unconstrained);
  CHECK(free.reward == doctest::Approx(6.0).epsilon(1e-9));
  CHECK(free.checked_risk == doctest::Approx(0.4).epsilon(1e-9));
  const auto zero = solve_constrained(m, unsafe, {.epsilon = 0.0});
  CHECK(zero.reward == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(zero.checked_risk == doctest::Approx(0.0).epsilon(1e-12));
  const std::vector<real> grid{0.0, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.6};
  const auto curve = tradeoff_curve(m, unsafe, grid);
  REQUIRE(curve.size() == grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    CAPTURE(grid[i]);
    CHECK(curve[i].reward == doctest::Approx(retry_optimum(grid[i])).epsilon(1e-8));
    CHECK(curve[i].risk <= grid[i] + 1e-9);
    if (i > 0) CHECK(curve[i].reward >= curve[i - 1].reward - 1e-12);
  }
}

TEST_CASE("constrained synthesis: the optimum randomises at the decision state, not at the risky ones") {
  const sparse_mdp m = two_stage();
  const state_set unsafe = unsafe_of(5, {4});
  const auto r = solve_constrained(m, unsafe, {.epsilon = 0.05});
  CHECK(r.status == constrained_status::constrained);
  CHECK(r.reward == doctest::Approx(5.5).epsilon(1e-9));
  CHECK(r.checked_risk == doctest::Approx(0.05).epsilon(1e-9));
  REQUIRE(r.mixing_state);
  CHECK(*r.mixing_state == 0);
  CHECK(r.mixing_probability == doctest::Approx(0.5).epsilon(1e-9));
  CHECK(r.policy.distribution(1).size() == 1);
  CHECK(action(r.policy, 1) == 1);  // b in the left branch
  CHECK(action(r.policy, 2) == 0);  // a in the right branch
  CHECK(r.lambda_low <= 30.0 + 1e-6);
  CHECK(r.lambda_high >= 30.0 - 1e-6);
  CHECK(r.upper_bound == doctest::Approx(5.5).epsilon(1e-6));
  // ε = 0.2: La + Ra mix: risk .3t + .1(1−t) = .2 at t = 1/2, reward 8.5 (vs La + Lb: 4 + 6·2/3 = 8).
  CHECK(solve_constrained(m, unsafe, {.epsilon = 0.2}).reward == doctest::Approx(8.5).epsilon(1e-9));
}

TEST_CASE("Pmin with loops, avoidable states, and infeasible budgets") {
  // 0: a0 → unsafe 0.1, 1 with 0.9; a1 → 2. 1: a0 → 0 or goal (1/2 each); a1 → unsafe 0.2, goal 0.8.
  // 2: both actions unsafe 0.4, goal 0.6. Pmin(1) = min(x0/2, 0.2); x0 = min(0.1 + 0.9 x1, 0.4).
  // With x1 = x0/2: x0 = 0.1/0.55 = 2/11, x1 = 1/11 (< 0.2), so Pmin(0) = 2/11.
  sparse_mdp_builder b(5, 2);
  b.add_transition(0, 0, 3, 0.1).add_transition(0, 0, 1, 0.9).add_transition(0, 1, 2, 1.0);
  b.add_transition(1, 0, 0, 0.5).add_transition(1, 0, 4, 0.5);
  b.add_transition(1, 1, 3, 0.2).add_transition(1, 1, 4, 0.8);
  for (action_index a : {0u, 1u}) b.add_transition(2, a, 3, 0.4).add_transition(2, a, 4, 0.6);
  for (state_index s : {3u, 4u})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  b.set_discount(1.0).set_initial_state(0);
  for (action_index a : {0u, 1u}) b.set_reward(0, a, 1.0);
  const sparse_mdp m = std::move(b).build();
  const state_set unsafe = unsafe_of(5, {3});
  const auto mr = min_risk(m, unsafe, 1e-12);
  CHECK(mr.value == doctest::Approx(2.0 / 11).epsilon(1e-10));
  CHECK(mr.lower[1] <= 1.0 / 11 + 1e-12);
  CHECK(mr.upper[1] >= 1.0 / 11 - 1e-12);
  CHECK(mr.policy[0] == 0);
  CHECK(mr.policy[1] == 0);
  const std::vector<state_label> labels{{"u", [](state_index s) { return s == 3; }}};
  CHECK(check(induce(m, mr.policy, labels), "P=? [ F \"u\" ]", {.precision = 1e-12}).value == doctest::Approx(2.0 / 11).epsilon(1e-9));
  const auto r = solve_constrained(m, unsafe, {.epsilon = 0.1});
  CHECK(r.status == constrained_status::infeasible);
  CHECK_FALSE(r.meets_epsilon);
  CHECK(r.checked_risk == doctest::Approx(2.0 / 11).epsilon(1e-9));

  // A state that can stay safe forever: Pmin = 0 exactly, found by the graph step.
  sparse_mdp_builder c(3, 2);
  c.add_transition(0, 0, 1, 1.0).add_transition(0, 1, 0, 1.0);
  for (state_index s : {1u, 2u})
    for (action_index a : {0u, 1u}) c.add_transition(s, a, s, 1.0);
  const sparse_mdp safe = std::move(c).build();
  const auto z = min_risk(safe, unsafe_of(3, {1}));
  CHECK(z.value == 0.0);
  CHECK(z.error_bound == 0.0);
  CHECK(z.policy[0] == 1);
}

TEST_CASE("constrained synthesis: \"meets ε\" is claimed on the unfavourable end, at any ε") {
  // 0: action 0 "fast" (reward 1) reaches unsafe 2 with 1/2, the goal 1 otherwise; action 1 "slow"
  // (reward 0) reaches unsafe with q = 2⁻³¹ ≈ 4.7e-10. Pmin = q: no policy meets ε = 1e-10, and one
  // that meets ε = 1e-9 takes "slow" (risk q) with probability at least (1/2 − 1e-9)/(1/2 − q).
  const real q = std::ldexp(1.0, -31);
  sparse_mdp_builder b(3, 2);
  b.add_transition(0, 0, 2, 0.5).add_transition(0, 0, 1, 0.5).set_reward(0, 0, 1.0);
  b.add_transition(0, 1, 2, q).add_transition(0, 1, 1, 1.0 - q);
  for (state_index s : {1u, 2u})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  b.set_discount(1.0).set_initial_state(0);
  const sparse_mdp m = std::move(b).build();
  const state_set unsafe = unsafe_of(3, {2});
  const auto none = solve_constrained(m, unsafe, {.epsilon = 1e-10});
  CAPTURE(to_string(none.status));
  CAPTURE(none.checked_risk);
  CHECK_FALSE(none.meets_epsilon);  // the true risk of any policy is ≥ q > ε
  CHECK(none.status == constrained_status::infeasible);
  // Whenever "meets ε" is claimed, the checked risk's upper end is within ε (up to relative rounding).
  for (real eps : {1e-9, 1e-6, 0.25}) {
    CAPTURE(eps);
    const auto r = solve_constrained(m, unsafe, {.epsilon = eps});
    CHECK(r.meets_epsilon);
    CHECK(r.checked_risk + r.checked_risk_error <= eps * (1 + 1e-9) + 2e-12);
  }
}

TEST_CASE("constrained synthesis: bad input") {
  const sparse_mdp m = retry_model();
  CHECK_THROWS_AS((void)solve_constrained(m, unsafe_of(3, {2}), {.epsilon = 1.5}), error);
  CHECK_THROWS_AS((void)solve_constrained(m, state_set(4), {.epsilon = 0.1}), error);
  CHECK_THROWS_AS((void)solve_constrained(m, unsafe_of(3, {2}), {.epsilon = 0.1, .discount = 0.0}), error);
  // A cycle with reward that never stops: with γ = 1 the evaluation is singular and says so.
  sparse_mdp_builder b(2, 1);
  b.add_transition(0, 0, 1, 1.0).add_transition(1, 0, 0, 1.0).set_reward(0, 0, 1.0);
  const sparse_mdp loop = std::move(b).build();
  CHECK_THROWS_AS((void)solve_constrained(loop, state_set(2), {.epsilon = 0.1, .max_sweeps = 100}), error);
  // With a discount the same model is fine (no unsafe state: unconstrained, reward 1/(1 − 0.9²)).
  const auto d = solve_constrained(loop, state_set(2), {.epsilon = 0.1, .discount = 0.9});
  CHECK(d.status == constrained_status::unconstrained);
  CHECK(d.reward == doctest::Approx(1.0 / (1 - 0.81)).epsilon(1e-6));
}

TEST_CASE("constrained synthesis: the topological and the global methods give the hand-solved optima") {
  for (bool global : {false, true}) {
    CAPTURE(global);
    // The global method is the benchmarks' baseline: the same search on one block of all states.
    auto solve = [global](const sparse_mdp& m, const state_set& unsafe, const constrained_options& o) {
      return global ? baseline::solve_constrained_global(m, unsafe, o) : solve_constrained(m, unsafe, o);
    };
    const auto r = solve(retry_model(), unsafe_of(3, {2}), {.epsilon = 0.1});
    CHECK(r.reward == doctest::Approx(2.25).epsilon(1e-9));
    CHECK(r.checked_risk == doctest::Approx(0.1).epsilon(1e-9));
    const auto t = solve(two_stage(), unsafe_of(5, {4}), {.epsilon = 0.05});
    CHECK(t.reward == doctest::Approx(5.5).epsilon(1e-9));
    CHECK(t.checked_risk == doctest::Approx(0.05).epsilon(1e-9));
    // A two-state cycle (one cyclic component) with a discount: reward 1/(1 − 0.9²).
    sparse_mdp_builder b(2, 1);
    b.add_transition(0, 0, 1, 1.0).add_transition(1, 0, 0, 1.0).set_reward(0, 0, 1.0);
    const auto d = solve(std::move(b).build(), state_set(2), {.epsilon = 0.1, .discount = 0.9});
    CHECK(d.reward == doctest::Approx(1.0 / (1 - 0.81)).epsilon(1e-6));
  }
}

TEST_CASE("constrained synthesis: components of the MDP's graph, sinks first") {
  // 0 → {1, 2}; 1 ↔ 2 (one cycle through both actions); 2 → 3; 3 absorbing; 4 unsafe, left out.
  sparse_mdp_builder b(5, 2);
  b.add_transition(0, 0, 1, 1.0).add_transition(0, 1, 2, 0.5).add_transition(0, 1, 4, 0.5);
  b.add_transition(1, 0, 2, 1.0).add_transition(1, 1, 1, 1.0);
  b.add_transition(2, 0, 1, 1.0).add_transition(2, 1, 3, 1.0);
  for (state_index s : {3u, 4u})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  const sparse_mdp m = std::move(b).build();
  const detail::mdp_components c = detail::components_of(m, unsafe_of(5, {4}));
  REQUIRE(c.bounds.size() == 4);  // {3}, {1, 2}, {0}
  CHECK(c.order.size() == 4);
  CHECK(c.order[0] == 3);
  CHECK(c.bounds[1] == 1);
  CHECK(c.bounds[2] == 3);
  CHECK(c.order[3] == 0);
  CHECK(c.cyclic == 1);
  CHECK(c.largest == 2);
}
