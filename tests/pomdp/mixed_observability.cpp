// Mixed observability: the slices that observations pin down, the SARSOP-like solver keeping its
// vectors and points per slice, and the policies it writes, against exhaustive belief-space VI, the
// solver without slices, the executed value of the policy, and SARSOP's recorded bounds.
#include "../support.hpp"
#include "exact_values.hpp"
#include "problems.hpp"

#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/policy/state_slices.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

// A robot on a line p0 p1 p2 (observed, fullyObs) with one rock at p2, good or bad (hidden, uniform).
// check: a noisy sensor (right with 0.85); sample at p2: +10 good, -10 bad, and the rock turns bad;
// exit from p0: +1 and the robot is done (absorbing, reward 0). Moves cost 0.1.
const char* rock_line = R"(<?xml version="1.0"?>
<pomdpx version="1.0">
<Discount>0.75</Discount>
<Variable>
  <StateVar vnamePrev="robot_0" vnameCurr="robot_1" fullyObs="true"><ValueEnum>p0 p1 p2 done</ValueEnum></StateVar>
  <StateVar vnamePrev="rock_0" vnameCurr="rock_1" fullyObs="false"><ValueEnum>bad good</ValueEnum></StateVar>
  <ObsVar vname="sensor"><ValueEnum>ogood obad</ValueEnum></ObsVar>
  <ActionVar vname="act"><ValueEnum>east west check sample exit</ValueEnum></ActionVar>
  <RewardVar vname="r"/>
</Variable>
<InitialStateBelief>
  <CondProb><Var>robot_0</Var><Parent>null</Parent><Parameter><Entry><Instance>-</Instance><ProbTable>1 0 0 0</ProbTable></Entry></Parameter></CondProb>
  <CondProb><Var>rock_0</Var><Parent>null</Parent><Parameter><Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction>
  <CondProb><Var>robot_1</Var><Parent>act robot_0</Parent><Parameter>
    <Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>
    <Entry><Instance>east p0 -</Instance><ProbTable>0 1 0 0</ProbTable></Entry>
    <Entry><Instance>east p1 -</Instance><ProbTable>0 0 1 0</ProbTable></Entry>
    <Entry><Instance>west p1 -</Instance><ProbTable>1 0 0 0</ProbTable></Entry>
    <Entry><Instance>west p2 -</Instance><ProbTable>0 1 0 0</ProbTable></Entry>
    <Entry><Instance>exit p0 -</Instance><ProbTable>0 0 0 1</ProbTable></Entry>
  </Parameter></CondProb>
  <CondProb><Var>rock_1</Var><Parent>act robot_0 rock_0</Parent><Parameter>
    <Entry><Instance>* * - -</Instance><ProbTable>identity</ProbTable></Entry>
    <Entry><Instance>sample p2 * -</Instance><ProbTable>1 0</ProbTable></Entry>
  </Parameter></CondProb>
</StateTransitionFunction>
<ObsFunction>
  <CondProb><Var>sensor</Var><Parent>act rock_1</Parent><Parameter>
    <Entry><Instance>* * -</Instance><ProbTable>0 1</ProbTable></Entry>
    <Entry><Instance>check good -</Instance><ProbTable>0.85 0.15</ProbTable></Entry>
    <Entry><Instance>check bad -</Instance><ProbTable>0.15 0.85</ProbTable></Entry>
  </Parameter></CondProb>
</ObsFunction>
<RewardFunction>
  <Func><Var>r</Var><Parent>act robot_0 rock_0</Parent><Parameter>
    <Entry><Instance>east * *</Instance><ValueTable>-0.1</ValueTable></Entry>
    <Entry><Instance>west * *</Instance><ValueTable>-0.1</ValueTable></Entry>
    <Entry><Instance>sample p2 -</Instance><ValueTable>-10 10</ValueTable></Entry>
    <Entry><Instance>exit p0 *</Instance><ValueTable>1</ValueTable></Entry>
    <Entry><Instance>* done *</Instance><ValueTable>0</ValueTable></Entry>
  </Parameter></Func>
</RewardFunction>
</pomdpx>
)";

sparse_pomdp rock_line_model() { return parse_pomdpx(rock_line, "rock_line.pomdpx"); }

}  // namespace

TEST_CASE("observation slices: the states each observation pins down, found from O alone") {
  const auto m = rock_line_model();
  REQUIRE(m.num_states() == 8);  // robot (slowest) x rock
  const auto slices = observation_slices(m);
  REQUIRE(slices.num_slices() == 4);
  for (state_index s = 0; s < 8; ++s) {
    CHECK(slices.slice_of[s] == s / 2);  // the robot's value
    CHECK(slices.local_of[s] == s % 2);  // the rock's value: APPL's hidden index
  }
  CHECK_NOTHROW(check_slices(m, slices));
  // A partition that an observation straddles is refused with the observation named.
  auto wrong = slices_from_labels({0, 1, 1, 1, 2, 2, 3, 3});
  CHECK_THROWS_WITH_AS(check_slices(m, wrong), doctest::Contains("comes from states of two slices"), error);
  // Tiger: both states can emit either observation after listening: one slice, nothing to gain.
  CHECK(observation_slices(test::tiger(0.95)).num_slices() == 1);
}

TEST_CASE("SARSOP over slices brackets exhaustive belief-space VI and agrees with SARSOP over every state") {
  const auto m = rock_line_model();
  test::exhaustive_solver exact(m);
  const auto [lo, hi] = exact.bracket(test::dense(initial_belief(m), m.num_states()), 70);
  REQUIRE(hi - lo < 1e-4);
  const auto sliced = solve(sarsop{.precision = 1e-4, .timeout_s = 20.0}, m);
  const auto flat = solve(sarsop{.precision = 1e-4, .timeout_s = 20.0, .mixed_observability = sarsop::observability::off}, m);
  CHECK(sliced.slices == 4);
  CHECK(flat.slices == 1);
  CHECK(sliced.status == solver_status::gap_reached);
  CHECK(sliced.lower <= hi + 1e-9);
  CHECK(sliced.upper >= lo - 1e-9);
  CHECK(sliced.upper - sliced.lower <= 1e-4);
  CHECK(std::abs(sliced.lower - flat.lower) <= 2e-4);
  // The vectors are kept on their slices: some hold two values, not eight.
  REQUIRE(sliced.policy.slices());
  std::size_t on_slice = 0;
  for (const auto& v : sliced.policy.vectors())
    if (v.observed_state != no_observed_state) {
      ++on_slice;
      CHECK(v.values.size() == 2);
    }
  CHECK(on_slice > 0);
  // Executed with exact belief updates, the policy earns at least its lower bound.
  const auto executed = test::policy_graph_value(m, sliced.policy);
  REQUIRE(executed);
  CHECK(executed->value >= sliced.lower - 1e-7);
  CHECK(executed->value <= hi + 1e-7);
}

TEST_CASE("a policy over slices: off its slice a vector is worth the given floor, and APPL gets both forms") {
  const auto m = rock_line_model();
  const auto r = solve(sarsop{.precision = 1e-4, .timeout_s = 20.0}, m);
  const auto& p = r.policy;
  REQUIRE(p.slices());
  CHECK(p.num_states() == 8);
  CHECK(p.off_slice_value() == doctest::Approx(-10.0 / 0.25));  // min R / (1 − γ)
  // A belief that spans two slices: value_of mixes the vector's own values with the floor.
  belief spread;
  spread.add(1, 0.5);  // p0, good
  spread.add(3, 0.5);  // p1, good
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& v = p.vectors()[k];
    if (v.observed_state != 0) continue;
    CHECK(p.value_of(k, spread) == doctest::Approx(0.5 * v.values[1] + 0.5 * p.off_slice_value()));
  }
  // Flat form: every vector over the 8 states; read back, it gives the same values at every belief
  // within one slice, and the same lower bound at b0.
  std::ostringstream flat_text;
  write_appl_policy(p, flat_text, {.model = "rock_line.pomdpx"});
  const auto flat = parse_appl_policy(flat_text.str(), "flat.policy");
  CHECK(flat.num_states() == 8);
  CHECK(flat.size() == p.size());
  for (state_index x = 0; x < 4; ++x)
    for (real q : {0.0, 0.3, 1.0}) {
      belief b;
      if (q < 1.0) b.add(2 * x, 1.0 - q);
      if (q > 0.0) b.add(2 * x + 1, q);
      CHECK(value(flat, b) == doctest::Approx(value(p, b)).epsilon(1e-12));
    }
  CHECK(value(flat, initial_belief(m)) == doctest::Approx(r.lower).epsilon(1e-9));
  // MOMDP form: obsValue = the robot's value, vectors over the rock (APPL's layout for this file).
  std::ostringstream momdp_text;
  write_appl_policy(p, momdp_text, {.model = "rock_line.pomdpx", .momdp = true});
  CHECK(momdp_text.str().find("vectorLength=\"2\" numObsValue=\"4\"") != std::string::npos);
  const auto momdp = parse_appl_policy(momdp_text.str(), "momdp.policy");
  for (const auto& v : momdp.vectors()) {
    CHECK(v.values.size() == 2);
    CHECK(v.observed_state < 4);
  }
  // b0 (robot at p0, rock uniform) as APPL evaluates it: over the hidden part, at obsValue 0.
  belief hidden;
  hidden.add(0, 0.5);
  hidden.add(1, 0.5);
  const auto k = momdp.best(hidden, 0);
  CHECK(momdp.vectors()[k].dot(hidden) == doctest::Approx(r.lower).epsilon(1e-9));
}

TEST_CASE("SARSOP over slices on RockSample_7_8.pomdpx: 50 slices, bounds consistent with SARSOP's own") {
  const auto path = test::benchmark_file("pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx");
  DTPLAN_SKIP_UNLESS(path, "pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx not found");
  const auto m = read_pomdpx(*path);
  const auto r = solve(sarsop{.timeout_s = 4.0}, m);
  CHECK(r.slices == 50);  // 49 cells and the exit, each with the 2^8 rock states
  // pomdpsol 60 s (facts/sarsop.md): [21.1251, 24.5356]; both are bounds on the same V*(b0).
  CHECK(r.lower <= 24.5356);
  CHECK(r.upper >= 21.1251);
  CHECK(r.lower > 15.0);  // well past the blind policies
  for (const auto& v : r.policy.vectors())
    if (v.observed_state != no_observed_state) CHECK(v.values.size() == 256);
}
