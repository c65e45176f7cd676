// Expected-reward bounds under a POMDP policy (check_policy with R operators), against closed forms.
//
// Independent truth (tests/data/policy):
//   * tiger_cost.pomdp under thresholds.policy: listening costs 1 and the policy listens until the
//     hearings' difference reaches ±2, a random walk towards the truth with p = 0.85, q = 0.15; its
//     expected duration from 0 is 2 / (1 − 2pq) = 400/149 (D0 = 1 + p·D1 + q·D−1, D±1 = 1 + (q|p)·D0).
//     So R=? [ F "unsafe" | "goal" ] = 400/149. C<=3: two listens, then a third unless the first
//     two agreed (p² + q² = 0.745): 2.255. I=2: the third step's reward, 0.255.
//   * tiger_outcome.pomdp (rewards −1, −100, +10) under the same policy: C<=3 = −1 − 1 − 0.255
//     + (p²·10 − q²·100) = 2.72 (the door opened at step 2 after two agreeing hearings: the tiger is
//     behind it with joint probability q², the other one with p²).
//   * chain.pomdp under first_action.policy: s0 → s1 → s2 → done earning 1 per step: R [ F done ] = 3;
//     with only b0 expanded the frontier (s1, two steps from done, rewards 1 to 3) gives [3, 7].
#include "../support.hpp"

#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/state_labels.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/pctl_parser.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace dtplan;

namespace {

std::filesystem::path policy_data(const std::string& name) { return test::data_dir() / "policy" / name; }

const real p = 0.85, q = 0.15;
const real listens_exact = 400.0 / 149.0;

state_labels labels_of(const sparse_pomdp& m) {
  return read_state_labels(policy_data("tiger_outcome.labels"), m.num_states(), m.metadata().state_names);
}

}  // namespace

TEST_CASE("R [ F ] under the threshold policy on tiger_cost: 400/149 once explored, sound from budget 1") {
  CHECK(2.0 / (1.0 - 2.0 * p * q) == doctest::Approx(listens_exact));
  const auto m = read_pomdp(policy_data("tiger_cost.pomdp"));
  const auto labels = labels_of(m);
  const auto policy = read_appl_policy(policy_data("thresholds.policy"));
  const auto done = pctl::parse("R=? [ F \"unsafe\" | \"goal\" ]");

  const auto all = check_policy(m, policy, done, labels, {.budget = 100});
  CHECK(all.is_reward);
  CHECK(all.complete);
  CHECK(all.lower == doctest::Approx(listens_exact).epsilon(1e-7));
  CHECK(all.upper == doctest::Approx(listens_exact).epsilon(1e-7));
  CHECK(all.lower <= listens_exact + 1e-9);
  CHECK(all.upper >= listens_exact - 1e-9);

  // Budget 1: b0 listens (reward 1), then the frontier at tiger-left / tiger-right: at least 0 more
  // (a door is one step away, opening costs 0), at most unbounded (listening can go on forever).
  const auto one = check_policy(m, policy, done, labels, {.budget = 1});
  CHECK(one.explored_beliefs == 1);
  CHECK(one.lower == doctest::Approx(1.0));
  CHECK(std::isinf(one.upper));
  CHECK(one.lower <= listens_exact);

  for (std::size_t budget : {2u, 3u, 4u, 5u}) {
    CAPTURE(budget);
    const auto r = check_policy(m, policy, done, labels, {.budget = budget});
    CHECK(r.lower <= listens_exact + 1e-9);
    CHECK(r.upper >= listens_exact - 1e-9);
  }

  SUBCASE("thresholds: holds, violated, undecided") {
    CHECK(check_policy(m, policy, pctl::parse("R<=3 [ F \"unsafe\" | \"goal\" ]"), labels, {.budget = 100}).holds);
    const auto violated = check_policy(m, policy, pctl::parse("R<=2.5 [ F \"unsafe\" | \"goal\" ]"), labels, {.budget = 100});
    CHECK_FALSE(violated.holds);
    CHECK_FALSE(violated.undecided);
    const auto open = check_policy(m, policy, pctl::parse("R<=3 [ F \"unsafe\" | \"goal\" ]"), labels, {.budget = 1});
    CHECK(open.undecided);
    // A lower bound above r decides R>=r even with an infinite upper end.
    const auto above = check_policy(m, policy, pctl::parse("R>=0.5 [ F \"unsafe\" | \"goal\" ]"), labels, {.budget = 1});
    CHECK(above.holds);
    CHECK_FALSE(above.undecided);
  }
  SUBCASE("an unreachable target: the reward is infinite, and both bounds say so") {
    // From "won" the tiger's door is never reached: the end node's pairs at "won" give P(F eaten) < 1.
    const auto never = check_policy(m, policy, pctl::parse("R=? [ F \"unsafe\" ]"), labels, {.budget = 100});
    CHECK(std::isinf(never.lower));
    CHECK(std::isinf(never.upper));
  }
}

TEST_CASE("R [ C<=k ] and R [ I=k ]: closed forms, frontier steps at the smallest and largest reward") {
  const auto m = read_pomdp(policy_data("tiger_cost.pomdp"));
  const auto labels = labels_of(m);
  const auto policy = read_appl_policy(policy_data("thresholds.policy"));
  const real c3 = 2.0 + (1.0 - p * p - q * q);
  const auto all = check_policy(m, policy, pctl::parse("R=? [ C<=3 ]"), labels, {.budget = 100});
  CHECK(all.lower == doctest::Approx(c3).epsilon(1e-9));
  CHECK(all.upper == doctest::Approx(c3).epsilon(1e-9));
  // Budget 1: step 0 listens (1); steps 1 and 2 are at the frontier, each in [0, 1].
  const auto one = check_policy(m, policy, pctl::parse("R=? [ C<=3 ]"), labels, {.budget = 1});
  CHECK(one.lower == doctest::Approx(1.0));
  CHECK(one.upper == doctest::Approx(3.0));
  const auto i2 = check_policy(m, policy, pctl::parse("R=? [ I=2 ]"), labels, {.budget = 100});
  CHECK(i2.value == doctest::Approx(1.0 - p * p - q * q).epsilon(1e-9));
  const auto i2_one = check_policy(m, policy, pctl::parse("R=? [ I=2 ]"), labels, {.budget = 1});
  CHECK(i2_one.lower == doctest::Approx(0.0));
  CHECK(i2_one.upper == doctest::Approx(1.0));

  // Rewards of any sign for C and I: tiger_outcome's −1 / −100 / +10.
  const auto signed_model = read_pomdp(policy_data("tiger_outcome.pomdp"));
  const real c3_signed = -2.0 - (1.0 - p * p - q * q) + (p * p * 10.0 - q * q * 100.0);
  const auto s = check_policy(signed_model, policy, pctl::parse("R=? [ C<=3 ]"), labels, {.budget = 100});
  CHECK(s.value == doctest::Approx(c3_signed).epsilon(1e-9));
  const auto s_one = check_policy(signed_model, policy, pctl::parse("R=? [ C<=3 ]"), labels, {.budget = 1});
  CHECK(s_one.lower == doctest::Approx(-1.0 - 2.0 * 100.0));
  CHECK(s_one.upper == doctest::Approx(-1.0 + 2.0 * 10.0));
  // ... but R [ F ] needs non-negative rewards, and says so.
  CHECK_THROWS_WITH_AS((void)check_policy(signed_model, policy, pctl::parse("R=? [ F \"unsafe\" ]"), labels),
                       doctest::Contains("non-negative"), error);
}

TEST_CASE("R [ F ] on a chain with a horizon: finite frontier bounds from the model's steps and rewards") {
  const auto m = read_pomdp(policy_data("chain.pomdp"));
  const auto policy = read_appl_policy(policy_data("first_action.policy"));
  const state_labels labels{};
  const auto done = pctl::parse("R=? [ F \"done\" ]");  // "done" is a state name: check_policy takes labels only
  state_labels named{{"end", state_set(4)}};
  named[0].second.insert(3);
  const auto end = pctl::parse("R=? [ F \"end\" ]");
  const auto one = check_policy(m, policy, end, named, {.budget = 1});
  CHECK(one.lower == doctest::Approx(3.0));
  CHECK(one.upper == doctest::Approx(7.0));
  const auto two = check_policy(m, policy, end, named, {.budget = 2});
  CHECK(two.lower == doctest::Approx(3.0));
  CHECK(two.upper == doctest::Approx(5.0));
  const auto all = check_policy(m, policy, end, named, {.budget = 10});
  CHECK(all.complete);
  CHECK(all.value == doctest::Approx(3.0));
  CHECK(all.error_bound <= 1e-9);
  CHECK_THROWS_WITH_AS((void)check_policy(m, policy, done, labels), doctest::Contains("unknown label"), error);
  CHECK_THROWS_AS((void)check_policy(m, policy, pctl::parse("R=? [ F P>0.5 [ X \"end\" ] ]"), named), error);
}
