// The pipeline pieces of `dtplan catch` beyond the simulator: the "repair or synthesise if
// unsafe" stage (examples/cli/catch_safety.hpp, what the command runs) on a small configured
// task, its final policies checked against an independent fixed-point computation of
// P(F unsafe); and the iCub agent reaching the paper's workspace cells.
#include "../../examples/cli/catch_safety.hpp"

#include <dtplan/io/task_config.hpp>
#include <dtplan/kinematics/forward_kinematics.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/sim.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

// A Figure 6 arm row on a smaller box (8 x 3 x 4 cells instead of 14 x 3 x 14): 1,728 states.
std::string small_arm_config(double sigma) {
  return R"({
  "name": "small_arm", "model": "mdp",
  "workspace": {"min": [-0.09, 0.57, 0.32], "max": [0.05, 0.61, 0.38], "step": [0.02, 0.02, 0.02], "grasp_states": "all"},
  "action": {"min": [-0.02, -0.02, -0.02], "max": [0.02, 0.02, 0.02], "step": [0.04, 0.04, 0.04]},
  "trajectory": {"type": "line", "start": [-0.1, 0.53, 0.35], "direction": [1, 0, 0], "velocity": 0.02, "samples": 9},
  "noise": {"mu": 0, "sigma": )" + std::to_string(sigma) + R"(, "neighbours": 5},
  "human": {"enabled": true, "length": 0.3, "radius": 0.02, "phi": [2.0943951023931953, 1.0471975511965976]},
  "ball": {"radius": 0.03}, "catch": {"distance": 0.02},
  "reward": {"norm": "l2", "weights": [1, 1, 1], "unsafe": 50, "goal": 500, "distance_scale": 0},
  "discount": 0.95,
  "controller": {"type": "ideal", "edge": "stay"},
  "start": {"hand": [0.01, 0.61, 0.36]}
})";
}

// P(F unsafe) of a deterministic policy by plain fixed-point iteration from 1{unsafe} on the tables
// (Jacobi sweeps, unsafe states 1, every absorbing state's value its own), independent of the
// verifier's graph precomputation and interval iteration. The catch task's time index grows,
// so every run stops within the trajectory's samples and the iteration is exact after that many
// sweeps; 200 sweeps and a 1e-15 change are far beyond it.
real reach_unsafe(const sparse_mdp& m, const deterministic_policy& pi, const state_set& unsafe) {
  const std::size_t n = m.num_states();
  std::vector<real> x(n, 0.0), y(n, 0.0);
  for (state_index s = 0; s < n; ++s)
    if (unsafe.contains(s)) x[s] = 1.0;
  for (int sweep = 0; sweep < 200; ++sweep) {
    real change = 0.0;
    for (state_index s = 0; s < n; ++s) {
      if (unsafe.contains(s)) {
        y[s] = 1.0;
        continue;
      }
      real v = 0.0;
      for (auto [t, p] : m.transition(s, pi[s])) v += p * x[t];
      y[s] = v;
      change = std::max(change, std::abs(y[s] - x[s]));
    }
    std::swap(x, y);
    if (change < 1e-15) break;
  }
  return x[m.initial_state()];  // the catch task starts in one state
}

}  // namespace

TEST_CASE("dtplan catch's safety stage: an unsafe policy repaired or re-synthesised below epsilon") {
  const task_config config = parse_task_config(small_arm_config(3.0), "small_arm.json");
  with_task_mdp(config, [&](const auto& task) {
    const sparse_mdp m = materialise(task);
    const mdp_solution sol = solve(value_iteration{.epsilon = 1e-6}, m);
    state_set unsafe(m.num_states());
    for (state_index s = 0; s < m.num_states(); ++s)
      if (task.is_unsafe(s)) unsafe.insert(s);
    const real planned = reach_unsafe(m, sol.policy, unsafe);
    CAPTURE(planned);
    REQUIRE(planned > 0.05);  // the reward-optimal policy takes the risk: the stage has work to do

    const real pmin = min_risk(m, unsafe).value;
    CAPTURE(pmin);
    REQUIRE(pmin < 0.05);
    const real epsilon = std::max(0.05, pmin + 0.01);

    // Below the planned risk: repaired or synthesised, and the final policy really meets epsilon.
    // (Two repair rounds keep the test fast; on this task the loop stalls near 0.45 and synthesis
    // finishes the job, as on the paper's sigma_3 row.)
    const cli::safety_outcome r = cli::make_safe(m, unsafe, sol.policy, planned, {.epsilon = epsilon, .max_iterations = 2});
    CAPTURE(r.reason);
    CHECK((r.step == cli::safety_step::repaired || r.step == cli::safety_step::synthesised));
    CHECK(r.safe);
    CHECK(r.p_before == planned);
    const real after = reach_unsafe(m, r.policy, unsafe);
    CHECK(after == doctest::Approx(r.p_after).epsilon(1e-9));
    CHECK(after <= epsilon + 1e-9);
    REQUIRE(r.repair);
    CHECK(r.repair->steps.front().risk == doctest::Approx(planned).epsilon(1e-9));

    // Without repair rounds the loop stops at once, and synthesis gives the safe policy.
    const cli::safety_outcome s = cli::make_safe(m, unsafe, sol.policy, planned, {.epsilon = epsilon, .max_iterations = 0});
    CHECK(s.step == cli::safety_step::synthesised);
    REQUIRE(s.synthesis);
    CHECK(s.safe);
    CHECK(reach_unsafe(m, s.policy, unsafe) <= epsilon + 1e-9);
    // ... and with synthesis off too, nothing is changed and the outcome says it failed.
    const cli::safety_outcome f =
        cli::make_safe(m, unsafe, sol.policy, planned, {.epsilon = epsilon, .max_iterations = 0, .synthesise = false});
    CHECK(f.step == cli::safety_step::failed);
    CHECK_FALSE(f.safe);
    CHECK(f.policy == sol.policy);

    // Below the least achievable risk no policy can be safe: reported, the planned policy kept.
    if (pmin > 1e-6) {
      const cli::safety_outcome c = cli::make_safe(m, unsafe, sol.policy, planned, {.epsilon = pmin / 2});
      CHECK(c.step == cli::safety_step::cannot_assure);
      CHECK_FALSE(c.safe);
      CHECK(c.policy == sol.policy);
    }
    // At or above the planned risk there is nothing to do.
    const cli::safety_outcome n = cli::make_safe(m, unsafe, sol.policy, planned, {.epsilon = planned});
    CHECK(n.step == cli::safety_step::none);
    CHECK(n.safe);
    return 0;
  });
}

TEST_CASE("the iCub agent (torso free) reaches the paper's workspace cells, with the torso blocked it cannot") {
  const icub_agent agent = make_icub_agent(arm_side::left, 1.0);
  const icub_agent blocked(make_icub_arm({.side = arm_side::left, .version = 1.0}));
  // The paper's box (world frame): x in [-0.13, 0.13], y in [0.57, 0.61], z in [0.22, 0.48]: its
  // corners, its centre and the start cell.
  std::vector<point<3>> targets{{0.01, 0.61, 0.36}, {0.01, 0.59, 0.34}};
  for (real x : {-0.13, 0.13})
    for (real y : {0.57, 0.61})
      for (real z : {0.22, 0.48}) targets.push_back({x, y, z});
  real worst_blocked = 0.0;
  for (const point<3>& t : targets) {
    CAPTURE(t[0]);
    CAPTURE(t[1]);
    CAPTURE(t[2]);
    const agent_pose p = agent.reset(t);
    const real miss = std::sqrt(detail::distance2(p.hand, t));
    CHECK(miss < 1e-3);
    CHECK(miss == doctest::Approx(p.reach_error).epsilon(1e-6));
    // The reported hand is forward kinematics of the reported joints, within the limits.
    icub_arm::joint_vector q;
    for (int i = 0; i < 10; ++i) q[i] = p.joints[static_cast<std::size_t>(i)];
    CHECK((agent.chain().clamp(q) - q).norm() == 0.0);
    const Eigen::Vector3d fk = root_point_to_sim_world(forward_kinematics(agent.chain(), q).end_effector.translation());
    CHECK((fk - vec3(p.hand[0], p.hand[1], p.hand[2])).norm() < 1e-12);
    worst_blocked = std::max(worst_blocked, blocked.reset(t).reach_error);
  }
  CHECK(worst_blocked > 0.05);  // iKin's default chain (torso blocked) misses the box's far corners

  // Policy-sized moves (one cell, 2 cm, on every axis at once) from a reached posture, warm
  // started without restarts, land on the cell centres.
  agent_pose p = agent.reset({0.01, 0.61, 0.36});
  const real dx[] = {-0.02, -0.02, 0.02, 0.02, -0.02, 0.02, -0.02, -0.02};
  const real dz[] = {-0.02, -0.02, -0.02, 0.02, 0.02, 0.02, -0.02, -0.02};
  point<3> t = {0.01, 0.61, 0.36};
  for (int i = 0; i < 8; ++i) {
    t = {t[0] + dx[i], i % 2 ? 0.59 : 0.61, t[2] + dz[i]};
    p = agent.move(p, t);
    CHECK(std::sqrt(detail::distance2(p.hand, t)) < 1e-3);
  }
}

TEST_CASE("dtplan catch's safety stage: a planned risk is judged by its unfavourable end, not by a midpoint") {
  // 0: action 0 (reward 1) reaches unsafe 2 with 1/10, the goal 1 otherwise; action 1 (reward 0) the
  // goal surely. The planned policy takes action 0: P(F unsafe) = 0.1 > ε = 0.1 − 1e-8. A caller's
  // check at precision 1e-6 may well report the midpoint 0.1 − 2e-8, within its error bound.
  sparse_mdp_builder b(3, 2);
  b.add_transition(0, 0, 2, 0.1).add_transition(0, 0, 1, 0.9).set_reward(0, 0, 1.0);
  b.add_transition(0, 1, 1, 1.0);
  for (state_index s : {1u, 2u})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  b.set_discount(1.0).set_initial_state(0);
  const sparse_mdp m = std::move(b).build();
  state_set unsafe(3);
  unsafe.insert(2);
  const deterministic_policy planned(std::vector<action_index>{0, 0, 0});
  const real epsilon = 0.1 - 1e-8;
  const cli::safety_outcome r = cli::make_safe(m, unsafe, planned, 0.1 - 2e-8, {.epsilon = epsilon});
  CAPTURE(r.reason);
  CHECK(r.step != cli::safety_step::none);  // the planned policy does not meet ε
  if (r.safe) CHECK(reach_unsafe(m, r.policy, unsafe) <= epsilon);
  CHECK(r.safe);  // action 1 everywhere has risk 0
}
