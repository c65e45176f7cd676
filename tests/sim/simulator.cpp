// The continuous-space policy simulator: statistics against hand-computed values, the
// noiseless simulation against the model's own deterministic path, collisions decided by
// libccd against the model's unsafe flags, reproducibility, the iCub agent against FK.
#include <dtplan/kinematics/forward_kinematics.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/sim.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

// The model's own path under a deterministic policy when the model is deterministic (σ = 0):
// steps until an absorbing state, and whether it is the catch / unsafe.
struct model_path {
  std::size_t steps = 0;
  bool goal = false, unsafe = false;
};

template <class Task, class Policy>
model_path follow(const Task& m, const Policy& pi) {
  model_path r;
  state_index s = m.initial_state();
  while (!m.is_terminal(s) && r.steps < 1000) {
    const auto d = m.transition(s, action(pi, s));
    REQUIRE(d.size() == 1);  // deterministic
    s = (*d.begin()).index;
    ++r.steps;
  }
  r.goal = m.is_goal(s);
  r.unsafe = m.is_unsafe(s);
  return r;
}

// A randomised-looking but fixed policy: a hash of the state.
struct hashed_policy {
  std::size_t actions;
  std::uint64_t salt = 0;
};
action_index action(const hashed_policy& p, state_index s) {
  return static_cast<action_index>(detail::episode_seed(p.salt, s) % p.actions);
}

}  // namespace

TEST_CASE("wilson interval, quantiles and step statistics against hand computation") {
  // Wilson 95% for 5/10: centre (0.5 + 1.9208/10)/(1.38416) = 0.5, half 1.96/1.38416·sqrt(0.025 + 0.0096040) = 0.26340.
  const interval w = wilson_interval(5, 10);
  CHECK(w.lower == doctest::Approx(0.5 - 0.263402).epsilon(1e-5));
  CHECK(w.upper == doctest::Approx(0.5 + 0.263402).epsilon(1e-5));
  // 0 of 20: [0, z²/(n + z²)] = [0, 3.8416/23.8416].
  const interval z = wilson_interval(0, 20);
  CHECK(z.lower == 0.0);
  CHECK(z.upper == doctest::Approx(3.8416 / 23.8416));
  CHECK(wilson_interval(0, 0).upper == 1.0);
  // numpy.quantile([7, 1, 3, 9], q) with linear interpolation: 0.5 -> 5, 0.25 -> 2.5, 0.975 -> 8.85.
  const std::vector<real> v{7, 1, 3, 9};
  CHECK(quantile(v, 0.5) == doctest::Approx(5.0));
  CHECK(quantile(v, 0.25) == doctest::Approx(2.5));
  CHECK(quantile(v, 0.975) == doctest::Approx(8.85));
  const step_statistics s = summarise_steps(v);
  CHECK(s.mean == doctest::Approx(5.0));
  CHECK(s.stddev == doctest::Approx(std::sqrt(40.0 / 3.0)));  // deviations 2, -4, -2, 4: 40 / (n - 1)
  CHECK(s.mean_interval.upper - s.mean == doctest::Approx(1.96 * std::sqrt(40.0 / 3.0) / 2.0));
  CHECK(std::isnan(summarise_steps({}).mean));

  const model_gap agree = compare_with_model(0.3, 30, 100);
  CHECK(agree.agrees);
  CHECK(agree.note.empty());
  const model_gap more = compare_with_model(0.05, 30, 100);
  CHECK_FALSE(more.agrees);
  CHECK(more.note.find("more often") != std::string::npos);
}

TEST_CASE("without noise the simulation follows the model's path exactly (collision free and with the arm)") {
  for (bool arm : {false, true}) {
    CAPTURE(arm);
    const mdp<paper_task> m(paper_parameters(0.0, arm));
    const sparse_mdp tables = materialise(m);
    const mdp_solution sol = solve(value_iteration{.epsilon = 1e-8}, tables);
    const model_path path = follow(m, sol.policy);
    const task_simulation_result r = simulate(m, grid_agent{}, sol.policy, {.episodes = 5, .seed = 3, .traces = 1});
    CHECK(r.episodes == 5);
    // Every episode is the same: the noise is zero.
    for (const auto& e : r.outcomes) {
      CHECK(e.steps == path.steps);
      CHECK((e.outcome == episode_outcome::caught) == path.goal);
      CHECK((e.outcome == episode_outcome::collided) == path.unsafe);
    }
    CHECK(r.catch_rate == (path.goal ? 1.0 : 0.0));
    CHECK(r.steps_to_catch.count == (path.goal ? 5u : 0u));
    // The trace's discretised states are the model's states along its path.
    REQUIRE(r.traces.size() == path.steps + 1);
    state_index s = m.initial_state();
    for (std::size_t i = 1; i < r.traces.size(); ++i) {
      CHECK(r.traces[i].state == s);
      CHECK(r.traces[i].action == sol.policy[s]);
      const auto t = m.transition(s, sol.policy[s]);
      s = (*t.begin()).index;
      const task_state q = m.state(s);
      for (std::size_t j = 0; j < 3; ++j) CHECK(r.traces[i].hand[j] == doctest::Approx(q.hand[j]));
    }
  }
}

TEST_CASE("collisions decided by libccd in continuous space agree with the model's unsafe states") {
  const mdp<paper_task> m(paper_parameters(0.0, true));
  std::size_t checked = 0, unsafe = 0;
  for (std::uint64_t salt = 1; salt <= 60; ++salt) {
    const hashed_policy pi{m.num_actions(), salt};
    task_simulation_options o{.episodes = 1, .seed = 1, .traces = 1};
    const task_simulation_result r = simulate(m, grid_agent{}, pi, o);
    for (std::size_t i = 1; i < r.traces.size(); ++i) {
      const trace_row& row = r.traces[i];
      const auto& grid = m.params().workspace;
      const state_index s = *m.index_of(grid.index(row.hand), false, i);
      CHECK((row.human_distance <= 0.0) == m.is_unsafe(s));
      // The signed distance is the closed form for a flat-ended cylinder from the ball to the elbow.
      const auto& arm = m.params().human;
      const point<3> ball = m.state(s).ball, elbow = arm.elbow(ball, static_cast<real>(i) / 8.0);
      real len2 = 0.0, t = 0.0, rho2 = 0.0;
      for (std::size_t j = 0; j < 3; ++j) len2 += (elbow[j] - ball[j]) * (elbow[j] - ball[j]);
      const real len = std::sqrt(len2);
      for (std::size_t j = 0; j < 3; ++j) t += (row.hand[j] - ball[j]) * (elbow[j] - ball[j]) / len;
      for (std::size_t j = 0; j < 3; ++j) {
        const real c = row.hand[j] - ball[j] - t * (elbow[j] - ball[j]) / len;
        rho2 += c * c;
      }
      const real rho = std::sqrt(rho2), r_h = arm.arm_radius;
      const real axial = t < 0.0 ? -t : t > len ? t - len : 0.0;
      const real expected = axial == 0.0 ? rho - r_h : rho <= r_h ? axial : std::hypot(axial, rho - r_h);
      // Separated: GJK's distance is exact to 1e-6; in contact: EPA's depth on the polytope it
      // builds around the curved cylinder is good to ~2e-5 m.
      CAPTURE(row.human_distance);
      CHECK(std::abs(row.human_distance - expected) < (expected > 0.0 ? 1e-6 : 5e-5));
      ++checked;
      unsafe += m.is_unsafe(s) ? 1 : 0;
    }
    if (r.collisions) CHECK(r.traces.back().human_distance <= 0.0);
  }
  CHECK(checked > 40);
  CHECK(unsafe > 0);  // the test exercises both sides
}

TEST_CASE("Monte-Carlo runs are reproducible and each episode can be replayed alone") {
  const mdp<paper_task> m(paper_parameters(1.0, false));
  const mdp_solution sol = solve(value_iteration{.epsilon = 1e-6}, materialise(m));
  const task_simulation_options o{.episodes = 60, .seed = 11, .sigma = 0.02};
  const task_simulation_result a = simulate(m, grid_agent{}, sol.policy, o);
  const task_simulation_result b = simulate(m, grid_agent{}, sol.policy, o);
  REQUIRE(a.outcomes.size() == 60);
  for (std::size_t e = 0; e < 60; ++e) {
    CHECK(a.outcomes[e].outcome == b.outcomes[e].outcome);
    CHECK(a.outcomes[e].steps == b.outcomes[e].steps);
  }
  const episode_result alone = simulate_episode(m, grid_agent{}, sol.policy, o, 17);
  CHECK(alone.outcome == a.outcomes[17].outcome);
  CHECK(alone.steps == a.outcomes[17].steps);
  CHECK(a.catches + a.collisions + a.misses == 60);
  CHECK(a.collisions == 0);  // no human arm
  // Noise makes some episodes differ: not every episode has the same length.
  bool differ = false;
  for (const auto& e : a.outcomes) differ = differ || e.steps != a.outcomes[0].steps || e.outcome != a.outcomes[0].outcome;
  CHECK(differ);
  // Another seed, other draws.
  const task_simulation_result c = simulate(m, grid_agent{}, sol.policy, {.episodes = 60, .seed = 12, .sigma = 0.02});
  bool other = false;
  for (std::size_t e = 0; e < 60; ++e) other = other || c.outcomes[e].steps != a.outcomes[e].steps;
  CHECK(other);
  CHECK_THROWS_AS((void)simulate(m, grid_agent{}, sol.policy, {.sigma = -1.0}), error);
}

TEST_CASE("the catch gets harder as the continuous noise grows") {
  const mdp<paper_task> m(paper_parameters(1.0, false));
  const mdp_solution sol = solve(value_iteration{.epsilon = 1e-6}, materialise(m));
  real last = 2.0;
  for (real sigma : {0.0, 0.005, 0.02}) {
    const task_simulation_result r = simulate(m, grid_agent{}, sol.policy, {.episodes = 300, .seed = 5, .sigma = sigma});
    CAPTURE(sigma);
    CHECK(r.catch_rate < last + 1e-12);
    last = r.catch_rate;
  }
  CHECK(last < 1.0);
}

TEST_CASE("traces as CSV: a header and one row per step") {
  const mdp<paper_task> m(paper_parameters(0.0, true));
  const mdp_solution sol = solve(value_iteration{.epsilon = 1e-6}, materialise(m));
  const task_simulation_result r = simulate(m, grid_agent{}, sol.policy, {.episodes = 2, .traces = 2});
  std::ostringstream out;
  write_trace_csv(out, r.traces, [&](action_index a) { return m.action_name(a); });
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  CHECK(line == "episode,step,time,ball_x,ball_y,ball_z,hand_x,hand_y,hand_z,elbow_x,elbow_y,elbow_z,state,action,"
                "grasp,human_distance,reach_error");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    CHECK(std::count(line.begin(), line.end(), ',') == 16);
  }
  CHECK(rows == r.traces.size());
}

TEST_CASE("the iCub agent: the hand is where forward kinematics puts the reached joints") {
  const icub_agent agent(make_icub_arm({.side = arm_side::left}));
  // A point in front of the robot that the left arm reaches (world frame: y up, z towards the robot).
  const point<3> target{0.05, 0.60, 0.25};
  const agent_pose p = agent.reset(target);
  REQUIRE(p.joints.size() == 10);
  icub_arm::joint_vector q;
  for (int i = 0; i < 10; ++i) q[i] = p.joints[static_cast<std::size_t>(i)];
  const Eigen::Vector3d fk = root_point_to_sim_world(forward_kinematics(agent.chain(), q).end_effector.translation());
  for (int i = 0; i < 3; ++i) CHECK(p.hand[static_cast<std::size_t>(i)] == doctest::Approx(fk[i]).epsilon(1e-9));
  CHECK(p.reach_error < 1e-3);
  // A small move lands where asked (within the IK tolerance) and keeps the error reported honestly.
  const agent_pose n = agent.move(p, {0.07, 0.60, 0.25});
  const real miss = std::sqrt(detail::distance2(n.hand, {0.07, 0.60, 0.25}));
  CHECK(miss == doctest::Approx(n.reach_error).epsilon(1e-6));
  CHECK(miss < 1e-3);
  // Distance to a forearm through the hand is negative; far away it is at least the gap to the hand.
  const vec3 h(p.hand[0], p.hand[1], p.hand[2]);
  CHECK(agent.human_distance(p, cylinder{.a = h + vec3(0, -0.1, 0), .b = h + vec3(0, 0.2, 0), .radius = 0.02}) < 0.0);
  const real far = agent.human_distance(p, cylinder{.a = h + vec3(1.0, 0, 0), .b = h + vec3(1.0, 0.3, 0), .radius = 0.02});
  CHECK(far > 0.5);
  CHECK(far <= 1.0 - 0.02 + 1e-9);  // the palm centre is 0.98 m from the cylinder's surface
}

TEST_CASE("the iCub agent's skeleton: base to hand, rigid links of the published lengths") {
  const icub_agent agent = make_icub_agent();
  const agent_pose a = agent.reset({0.05, 0.60, 0.25});
  const agent_pose b = agent.move(a, {-0.08, 0.58, 0.40});
  const auto dist = [](const point<3>& x, const point<3>& y) { return std::sqrt(detail::distance2(x, y)); };
  for (const agent_pose* p : {&a, &b}) {
    const auto k = agent.skeleton(*p);
    REQUIRE(k.size() == 5);
    CHECK(dist(k.back(), p->hand) < 1e-9);
    CHECK(dist(k[2], k[3]) == doctest::Approx(0.1373).epsilon(1e-9));  // forearm |d7| of the v1 arm (facts/icub.md)
  }
  // The upper arm is |d5| = 0.15228 m long, give or take the two 0.015 m elbow offsets; the base stays.
  const auto ka = agent.skeleton(a), kb = agent.skeleton(b);
  for (const auto* k : {&ka, &kb}) {
    CHECK(dist((*k)[1], (*k)[2]) >= 0.15228 - 0.03);
    CHECK(dist((*k)[1], (*k)[2]) <= 0.15228 + 0.03);
  }
  CHECK(dist(ka[0], kb[0]) < 1e-12);
  CHECK(dist(ka[1], kb[1]) > 1e-4);  // the torso is free: the shoulder moves with it
}
