// The composed catch task: the paper's counts, the dynamics on hand-worked cases, and the
// explicit tables agreeing with the implicit model.
#include <dtplan/model/check_model.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/problems/static_ball.hpp>

#include <doctest/doctest.h>

#include <cmath>

using namespace dtplan;

static_assert(TaskConfig<paper_task>);
static_assert(Mdp<mdp<paper_task>>);
static_assert(Pomdp<pomdp<static_ball_task>>);

TEST_CASE("paper task: 10,584 states = 14 x 3 x 14 cells x 2 grasp x 9 samples, 16 actions") {
  for (real sigma : {0.0, 1.0, 2.0, 3.0})
    for (bool arm : {false, true}) {
      const mdp<paper_task> m(paper_parameters(sigma, arm));
      CHECK(m.num_cells() == 14 * 3 * 14);
      CHECK(m.num_samples() == 9);
      CHECK(m.num_states() == 10584);
      CHECK(m.num_actions() == 16);
    }
}

TEST_CASE("static-ball POMDP: 404 states = 400 cells + 4 graspable grasp-on states, 404 observations") {
  const auto p = make_static_ball_pomdp(1.0);
  CHECK(p.underlying().num_cells() == 400);
  CHECK(p.num_states() == 404);
  CHECK(p.num_observations() == 404);
  CHECK(p.num_actions() == 16);
}

#include <dtplan/model/learn.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <algorithm>
#include <random>

namespace {

const uniform_grid<3>& grid_of(const mdp<paper_task>& m) { return m.params().workspace; }

std::size_t cell_at(const mdp<paper_task>& m, point<3> p) { return grid_of(m).index(p); }

/// The action index of a move and grasp bit.
action_index action_of(const mdp<paper_task>& m, std::array<int, 3> move, bool grasp) {
  const auto& moves = m.params().moves;
  const auto it = std::find(moves.begin(), moves.end(), move);
  REQUIRE(it != moves.end());
  return static_cast<action_index>((it - moves.begin()) + (grasp ? moves.size() : 0));
}

}  // namespace

TEST_CASE("paper task: a step moves the hand by the action and the ball by one sample") {
  const mdp<paper_task> m(paper_parameters(0.0, false));
  CHECK(check_model(m).ok());
  const state_index s0 = m.initial_state();
  const auto q0 = m.decode(s0);
  CHECK(q0.cell == cell_at(m, {0.01, 0.61, 0.36}));
  CHECK_FALSE(q0.grasp);
  CHECK(q0.sample == 0);
  const auto t = m.transition(s0, action_of(m, {-1, -1, -1}, false));
  REQUIRE(t.size() == 1);
  CHECK(t.probability(0) == 1.0);
  const auto q1 = m.decode(t.index(0));
  CHECK(q1.cell == cell_at(m, {-0.01, 0.59, 0.34}));
  CHECK(q1.sample == 1);
  CHECK_FALSE(q1.grasp);
  // The hand is on the top face (y = 0.61): a move up leaves the box and the robot stays (the
  // paper's rule), while the ball moves on; the grasp bit is the action's.
  const auto blocked = m.transition(s0, action_of(m, {1, 1, 1}, true));
  REQUIRE(blocked.size() == 1);
  CHECK(m.decode(blocked.index(0)).cell == q0.cell);
  CHECK(m.decode(blocked.index(0)).grasp);
  CHECK(m.decode(blocked.index(0)).sample == 1);
  // Reward of that step: -d/diagonal, d from the hand (0.01, 0.61, 0.36) to the ball top at sample 1
  // (-0.08, 0.56, 0.35).
  const real d = std::sqrt(0.09 * 0.09 + 0.05 * 0.05 + 0.01 * 0.01);
  const real diag = std::sqrt(0.26 * 0.26 + 0.04 * 0.04 + 0.26 * 0.26);
  CHECK(m.reward(s0, action_of(m, {1, 1, 1}, true)) == doctest::Approx(-d / diag));
}

TEST_CASE("paper task: noise spreads the ball over neighbouring samples, truncated and renormalised") {
  const mdp<paper_task> m(paper_parameters(1.0, false));
  const state_index s0 = m.initial_state();
  const auto t = m.transition(s0, action_of(m, {-1, -1, -1}, false));
  // Offsets -2..2 around the nominal next sample 1: samples -1 (dropped), 0, 1, 2, 3.
  REQUIRE(t.size() == 4);
  const real w1 = std::exp(-0.5), w2 = std::exp(-2.0), total = w2 + w1 + 1 + w1;  // offsets -1, 0, 1, 2
  const std::array<real, 4> expected{w1 / total, 1 / total, w1 / total, w2 / total};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto k = m.decode(t.index(i)).sample;
    REQUIRE(k < 4);
    CHECK(t.probability(i) == doctest::Approx(expected[k]));
  }
}

TEST_CASE("paper task: catch, contact, unsafe and end states") {
  const mdp<paper_task> m(paper_parameters(0.0, true));
  // Ball at sample 4: centre (-0.02, 0.53, 0.35), top (-0.02, 0.56, 0.35). The catchable cells are
  // (-0.03 or -0.01, 0.57, 0.34 or 0.36) at 1.73 cm; the forearm stands straight up (phi = pi/2),
  // 1.41 cm from each of them: all four are unsafe.
  for (real x : {-0.03, -0.01})
    for (real z : {0.34, 0.36}) {
      const auto s = *m.index_of(cell_at(m, {x, 0.57, z}), false, 4);
      const task_state ts = m.state(s);
      CHECK(ts.catchable);
      CHECK(ts.human_distance == doctest::Approx(std::sqrt(2.0) * 0.01).epsilon(1e-6));
      CHECK(ts.unsafe);
      CHECK(m.is_terminal(s));
    }
  // Sample 0 (phi = 2pi/3, the forearm leaning back to -x): the cell behind the ball is unsafe
  // (1.52 cm from the axis), the one in front is not (3.04 cm).
  const auto behind = m.state(*m.index_of(cell_at(m, {-0.11, 0.57, 0.34}), false, 0));
  const auto front = m.state(*m.index_of(cell_at(m, {-0.09, 0.57, 0.34}), false, 0));
  CHECK(behind.unsafe);
  CHECK(behind.human_distance == doctest::Approx(0.01522).epsilon(1e-3));
  CHECK_FALSE(front.unsafe);
  CHECK(front.human_distance == doctest::Approx(0.03041).epsilon(1e-3));
  // In front at sample 0: a catchable, safe contact. Closing the hand catches (inelastic contact).
  const state_index contact = *m.index_of(cell_at(m, {-0.09, 0.57, 0.34}), false, 0);
  const auto caught = m.transition(contact, action_of(m, {1, 1, 1}, true));
  REQUIRE(caught.size() == 1);
  CHECK(m.is_goal(caught.index(0)));
  CHECK(m.decode(caught.index(0)).cell == m.decode(contact).cell);
  CHECK(m.reward(contact, action_of(m, {1, 1, 1}, true)) > 499.0);
  // Terminal states are absorbing with reward 0; the last sample ends the trajectory.
  const state_index goal = caught.index(0);
  for (action_index a = 0; a < 16; ++a) {
    CHECK(m.transition(goal, a).index(0) == goal);
    CHECK(m.reward(goal, a) == 0.0);
  }
  const state_index last = *m.index_of(cell_at(m, {0.13, 0.61, 0.22}), false, 8);
  CHECK(m.is_end(last));
  CHECK(m.transition(last, 3).index(0) == last);
}

TEST_CASE("paper task: the explicit tables are the implicit model's, and give identical values") {
  for (real sigma : {0.0, 2.0}) {
    const mdp<paper_task> m(paper_parameters(sigma, true));
    const sparse_mdp e = materialise(m);
    CHECK(check_model(e).ok());
    REQUIRE(e.num_states() == m.num_states());
    for (state_index s = 0; s < m.num_states(); s += 7)
      for (action_index a = 0; a < 16; ++a) {
        const auto ri = m.transition(s, a);
        const auto re = e.transition(s, a);
        REQUIRE(ri.size() == re.size());
        for (std::size_t k = 0; k < ri.size(); ++k) {
          CHECK(ri.index(k) == re.index(k));
          CHECK(ri.probability(k) == re.probability(k));
        }
        CHECK(m.reward(s, a) == e.reward(s, a));
      }
    const auto vi = solve(value_iteration{.epsilon = 1e-8}, m);
    const auto ve = solve(value_iteration{.epsilon = 1e-8}, e);
    REQUIRE(vi.status == solver_status::converged);
    REQUIRE(ve.status == solver_status::converged);
    real diff = 0.0;
    for (std::size_t s = 0; s < vi.values.size(); ++s) diff = std::max(diff, std::abs(vi.values[s] - ve.values[s]));
    CHECK(diff <= 1e-12);
    CHECK(vi.iterations == ve.iterations);
  }
}

TEST_CASE("paper task, no noise, no arm: the optimal policy catches in the hand-computed 3 steps") {
  // By hand: from (0.01, 0.61, 0.36) with the ball top at (-0.10 + 0.02k, 0.56, 0.35) the hand must
  // reach y = 0.57 (two steps down), and x within 1 cm of the ball, which moves +2 cm per step while
  // the hand moves +-2 cm: after t steps x_hand - x_ball = 0.11 + 0.02 (n_x - t) with |n_x| <= t,
  // so |x_hand - x_ball| = 0.01 needs n_x - t = -6 (or -5, with a blocked move), i.e. t >= 3.
  // A 3-step catch: move up against the top face (blocked: the robot stays), then (-1, -1, +1)
  // and (-1, -1, -1) with grasp, ending at (-0.03, 0.57, 0.36) beside the ball top (-0.04, 0.56, 0.35).
  const mdp<paper_task> m(paper_parameters(0.0, false));
  state_index s = m.initial_state();
  for (const auto& [move, grasp] : std::vector<std::pair<std::array<int, 3>, bool>>{
           {{1, 1, 1}, false}, {{-1, -1, 1}, false}, {{-1, -1, -1}, true}})
    s = m.transition(s, action_of(m, move, grasp)).index(0);
  CHECK(m.is_goal(s));
  // No 2-step action sequence catches (16^2 deterministic sequences).
  for (action_index a = 0; a < 16; ++a)
    for (action_index b = 0; b < 16; ++b) {
      const state_index x = m.transition(m.transition(m.initial_state(), a).index(0), b).index(0);
      CHECK_FALSE(m.is_goal(x));
    }
  const auto r = solve(value_iteration{.epsilon = 1e-8}, m);
  REQUIRE(r.status == solver_status::converged);
  s = m.initial_state();
  int steps = 0;
  while (!m.is_terminal(s) && steps < 20) {
    s = m.transition(s, r.policy[s]).index(0);
    ++steps;
  }
  CHECK(m.is_goal(s));
  CHECK(steps == 3);
}

TEST_CASE("paper task with the human arm: the optimal policy still catches, never through the arm") {
  const mdp<paper_task> m(paper_parameters(0.0, true));
  const auto r = solve(value_iteration{.epsilon = 1e-8}, m);
  REQUIRE(r.status == solver_status::converged);
  state_index s = m.initial_state();
  int steps = 0;
  while (!m.is_terminal(s) && steps < 20) {
    s = m.transition(s, r.policy[s]).index(0);
    ++steps;
  }
  CHECK(m.is_goal(s));
  CHECK_FALSE(m.is_unsafe(s));
  CHECK(steps > 3);  // the 3-step catch at sample 3 lies within the forearm (1.1 cm from its axis)
}

TEST_CASE("symmetric configuration, symmetric policy") {
  // A static ball at the centre of the paper's workspace (x = 0, z = 0.35): mirroring x (or z)
  // maps the task onto itself, so values are mirror-symmetric and Q(s, a) = Q(s', a') for the
  // mirrored state and move.
  auto p = paper_parameters(0.0, false);
  p.trajectory = line_trajectory{.start = {0.0, 0.53, 0.35}, .velocity = 0.0, .samples = 1};
  const mdp<paper_task> m(std::move(p));
  const auto& g = m.params().workspace;
  const auto r = solve(value_iteration{.epsilon = 1e-10}, m);
  REQUIRE(r.status == solver_status::converged);
  for (std::size_t axis : {std::size_t{0}, std::size_t{2}}) {
    const auto mirror_state = [&](state_index s) {
      const auto q = m.decode(s);
      auto c = g.cell_of(q.cell);
      c[axis] = g.count(axis) - 1 - c[axis];
      return *m.index_of(g.index_of(c), q.grasp, q.sample);
    };
    const auto mirror_action = [&](action_index a) {
      auto t = m.action(a);
      t.move[axis] = -t.move[axis];
      return action_of(m, t.move, t.grasp);
    };
    const auto q_value = [&](state_index s, action_index a) {
      real q = m.reward(s, a);
      for (auto [n, pr] : m.transition(s, a)) q += m.discount() * pr * r.values[n];
      return q;
    };
    for (state_index s = 0; s < m.num_states(); ++s) {
      const state_index t = mirror_state(s);
      CHECK(r.values[s] == doctest::Approx(r.values[t]).epsilon(1e-9));
      // The mirrored greedy action is greedy in the mirrored state.
      CHECK(q_value(t, mirror_action(r.policy[s])) == doctest::Approx(q_value(t, r.policy[t])).epsilon(1e-9));
    }
  }
}

TEST_CASE("learn (Algorithm 1): total-variation distance to the exact tables falls like 1/sqrt(n)") {
  // A small noisy task: 3 x 2 x 3 cells x 2 grasp x 6 samples = 216 states.
  auto p = paper_parameters(1.0, false);
  const uniform_grid<3> ws(box<3>{{-0.02, 0.57, 0.32}, {0.02, 0.59, 0.36}}, {0.02, 0.02, 0.02});
  p.workspace = ws;
  p.controller = ideal_controller(ws, edge_rule::stay);
  p.trajectory = line_trajectory{.start = {-0.06, 0.53, 0.35}, .velocity = 0.02, .samples = 6};
  p.start_hand = {0.0, 0.59, 0.34};
  const mdp<paper_task> m(std::move(p));
  REQUIRE(m.num_states() == 216);
  const sparse_mdp exact = materialise(m);
  std::mt19937_64 rng(42);
  std::vector<real> tv;
  for (std::size_t n : {100, 400, 1600}) {
    const sparse_mdp est = learn(m, n, rng);
    CHECK(check_model(est).ok());
    real total = 0.0;
    std::size_t rows = 0;
    for (state_index s = 0; s < m.num_states(); ++s) {
      if (m.is_terminal(s)) continue;
      for (action_index a = 0; a < 16; ++a) {
        const auto e = exact.transition(s, a);
        sparse_distribution diff;
        for (auto [j, q] : e) diff.add(j, q);
        for (auto [j, q] : est.transition(s, a)) diff.add(j, -q);
        real row = 0.0;
        for (auto [j, q] : diff) row += std::abs(q);
        total += 0.5 * row;
        ++rows;
        // The reward estimate is the sample mean of r(s, a, s'): within 5 standard errors, the
        // standard deviation computed from the exact successor distribution.
        real var = 0.0;
        for (auto [j, q] : e) var += q * std::pow(m.transition_reward(s, a, j) - exact.reward(s, a), 2);
        CHECK(std::abs(est.reward(s, a) - exact.reward(s, a)) <= 5.0 * std::sqrt(var / static_cast<real>(n)) + 1e-9);
      }
    }
    tv.push_back(total / static_cast<real>(rows));
  }
  // Quadrupling the samples halves the distance: the 1/sqrt(n) law.
  CHECK(tv[0] / tv[1] == doctest::Approx(2.0).epsilon(0.15));
  CHECK(tv[1] / tv[2] == doctest::Approx(2.0).epsilon(0.15));
}

TEST_CASE("static-ball POMDP: a Gaussian over the 7 nearest states, materialised as it is") {
  const auto p = make_static_ball_pomdp(1.0);
  CHECK(check_model(p).ok());
  const auto& m = p.underlying();
  const auto& g = m.params().workspace;
  // An interior grasp-off state: itself (weight 1) and its 6 face neighbours (weight e^-1/2 each).
  const state_index s = *m.index_of(g.index_of({4, 1, 4}), false, 0);
  const auto o = p.observation(0, s);
  REQUIRE(o.size() == 7);
  const real w = std::exp(-0.5), total = 1 + 6 * w;
  CHECK(o[s] == doctest::Approx(1 / total));
  for (std::size_t axis = 0; axis < 3; ++axis)
    for (int d : {-1, 1}) {
      auto c = g.cell_of(m.decode(s).cell);
      c[axis] = static_cast<std::size_t>(static_cast<int>(c[axis]) + d);
      CHECK(o[*m.index_of(g.index_of(c), false, 0)] == doctest::Approx(w / total));
    }
  // The action does not matter; sigma = 0 is full observability.
  CHECK(p.observation(13, s)[s] == o[s]);
  CHECK(make_static_ball_pomdp(0.0).observation(0, s).size() == 1);
  // b0 is the observation model around the start state.
  const auto b0 = p.initial_belief();
  CHECK(b0.sum() == doctest::Approx(1.0));
  CHECK(b0[p.initial_state()] == doctest::Approx(p.observation(0, p.initial_state())[p.initial_state()]));
  const sparse_pomdp e = materialise(p, {.names = true});
  CHECK(check_model(e).ok());
  CHECK(e.num_states() == 404);
  CHECK(e.num_observations() == 404);
  CHECK(e.metadata().observation_names.size() == 404);
  for (state_index x = 0; x < 404; ++x) CHECK(e.observation(5, x).size() == p.observation(5, x).size());
}

#include <dtplan/problems/icub_task.hpp>

TEST_CASE("the paper task with the iCub Cartesian controller: one slot changed, same counts, reachable, catches") {
  static_assert(TaskConfig<icub_paper_task>);
  const auto p = icub_paper_parameters(0.0, false);
  // The reachability check: IK reaches the centre of every cell of the paper's box (left arm,
  // torso free, within 1 mm).
  CHECK(p.controller.unreachable_cells().empty());
  const mdp<icub_paper_task> m(p);
  CHECK(m.num_states() == 10584);
  CHECK(m.num_actions() == 16);
  CHECK(check_model(m).ok());
  // The hand starts where the world-frame task starts it, and the task is the same task: the
  // optimal policy catches in the 3 steps worked out for the ideal controller.
  const point<3> start = m.state(m.initial_state()).hand;
  const point<3> expected = world_to_root({0.01, 0.61, 0.36});
  for (std::size_t i = 0; i < 3; ++i) CHECK(start[i] == doctest::Approx(expected[i]).epsilon(1e-9));
  const auto r = solve(value_iteration{.epsilon = 1e-8}, m);
  REQUIRE(r.status == solver_status::converged);
  state_index s = m.initial_state();
  int steps = 0;
  while (!m.is_terminal(s) && steps < 20) {
    s = m.transition(s, r.policy[s]).index(0);
    ++steps;
  }
  CHECK(m.is_goal(s));
  CHECK(steps == 3);
}
