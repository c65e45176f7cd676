// Policy iteration (modified, exact), topological value iteration, finite horizon: against closed
// forms, against each other to 1e-9 on random models, and the component order of the graph adapter.
#include <dtplan/model.hpp>
#include <dtplan/solver.hpp>

#include "generators.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using namespace dtplan;

namespace {

struct implicit_view {  // the Mdp concept only: the generic paths
  const sparse_mdp* m;
  std::size_t num_states() const { return m->num_states(); }
  std::size_t num_actions() const { return m->num_actions(); }
  real discount() const { return m->discount(); }
  real reward(state_index s, action_index a) const { return m->reward(s, a); }
  sparse_row_view transition(state_index s, action_index a) const { return m->transition(s, a); }
  state_index initial_state() const { return 0; }
};

real max_abs_diff(const std::vector<real>& a, const std::vector<real>& b) {
  real d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// A time-indexed chain (the catch task's shape): state (t, x), t = 0..T−1, x = 0..W−1; actions
// left/stay/right, next time step t+1, slip 0.2 to stay; reward at the last step for x == goal.
// The graph is acyclic except for the absorbing end state.
sparse_mdp timed_chain(state_index horizon, state_index width, real gamma) {
  const state_index end = horizon * width;
  sparse_mdp_builder b(end + 1, 3);
  for (state_index t = 0; t < horizon; ++t)
    for (state_index x = 0; x < width; ++x) {
      const state_index s = t * width + x;
      for (action_index a = 0; a < 3; ++a) {
        const int dx = static_cast<int>(a) - 1;
        const int nx = std::clamp(static_cast<int>(x) + dx, 0, static_cast<int>(width) - 1);
        if (t + 1 == horizon) {
          b.add_transition(s, a, end, 1.0);
          b.set_reward(s, a, x == width / 2 ? 1.0 : 0.0);
        } else {
          b.add_transition(s, a, (t + 1) * width + static_cast<state_index>(nx), 0.8);
          b.add_transition(s, a, (t + 1) * width + x, 0.2);
          b.set_reward(s, a, -0.01 * (a != 1));
        }
      }
    }
  for (action_index a = 0; a < 3; ++a) b.add_transition(end, a, end, 1.0);
  b.set_discount(gamma);
  return std::move(b).build();
}

}  // namespace

TEST_CASE("successor_graph + strong_components: components in reverse topological order") {
  // 0 → 1 ⇄ 2 → 3 (absorbing); 4 → 0.
  sparse_mdp_builder b(5, 1);
  b.add_transition(0, 0, 1, 1.0).add_transition(1, 0, 2, 1.0).add_transition(2, 0, 1, 0.5);
  b.add_transition(2, 0, 3, 0.5).add_transition(3, 0, 3, 1.0).add_transition(4, 0, 0, 1.0);
  const sparse_mdp m = std::move(b).build();
  std::vector<state_index> comp;
  CHECK(state_components(m, comp) == 4);
  CHECK(comp[1] == comp[2]);
  CHECK(comp[3] < comp[1]);
  CHECK(comp[1] < comp[0]);
  CHECK(comp[0] < comp[4]);
  std::vector<state_index> generic;
  CHECK(state_components(implicit_view{&m}, generic) == 4);
  CHECK(generic == comp);
}

TEST_CASE("topological value iteration: acyclic model solved exactly in one backward pass") {
  const sparse_mdp m = timed_chain(12, 9, 0.95);
  const auto fh = solve(finite_horizon{.horizon = 13}, m);  // H ≥ depth: the same values
  const auto r = solve(topological_value_iteration{.epsilon = 1e-6}, m);
  REQUIRE(r.status == solver_status::converged);
  CHECK(r.bound == 0.0);
  CHECK(r.iterations == 1);
  CHECK(max_abs_diff(r.values, fh.values) <= 1e-14);
  // value iteration needs many sweeps for the same answer
  const auto vi = solve(value_iteration{.epsilon = 1e-10}, m);
  CHECK(vi.iterations > 10);
  CHECK(max_abs_diff(r.values, vi.values) <= 1e-10);
  // The state in the middle, one step before the end: reward 1 by staying.
  CHECK(r.values[11 * 9 + 4] == doctest::Approx(1.0));
}

TEST_CASE("topological value iteration: self-loops solved in closed form, γ = 1 acyclic exact") {
  // s0 --(p stay / 1−p to s1)--> s1 absorbing with reward 0; R(s0) = 1: V(s0) = 1 / (1 − γp).
  sparse_mdp_builder b(2, 1);
  b.add_transition(0, 0, 0, 0.6).add_transition(0, 0, 1, 0.4).add_transition(1, 0, 1, 1.0);
  b.set_reward(0, 0, 1.0).set_discount(0.9);
  const sparse_mdp m = std::move(b).build();
  const auto r = solve(topological_value_iteration{}, m);
  CHECK(r.values[0] == doctest::Approx(1.0 / (1.0 - 0.9 * 0.6)).epsilon(1e-15));
  const auto u = solve(topological_value_iteration{.discount = 1.0}, m);
  REQUIRE(u.status == solver_status::converged);
  CHECK(u.values[0] == doctest::Approx(1.0 / 0.4).epsilon(1e-15));
}

TEST_CASE("VI, GS, topological and PI agree to 1e-9 on random models") {
  for (std::uint64_t seed : {11u, 12u}) {
    // Sparse enough (2 successors) to have many components, dense enough for cycles.
    const sparse_mdp m = test::random_sparse_mdp(400, 3, 2, seed, 0.97);
    std::vector<state_index> comp;
    const std::size_t nc = state_components(m, comp);
    CAPTURE(nc);
    const real eps = 1e-10;
    const auto vi = solve(value_iteration{.epsilon = eps}, m);
    const auto gs = solve(value_iteration{.epsilon = eps, .order = sweep_order::gauss_seidel}, m);
    const auto tvi = solve(topological_value_iteration{.epsilon = eps}, m);
    const auto mpi = solve(policy_iteration{.epsilon = eps}, m);
    const auto pi = solve(policy_iteration{.epsilon = eps, .exact_evaluation = true}, m);
    const auto gen = solve(topological_value_iteration{.epsilon = eps}, implicit_view{&m});
    for (const auto* r : {&vi, &gs, &tvi, &mpi, &pi, &gen}) {
      REQUIRE(r->status == solver_status::converged);
      CHECK(r->bound <= eps);
      CHECK(max_abs_diff(r->values, vi.values) <= 1e-9);
    }
    CHECK(pi.iterations < 20);  // classical PI: few improvements
    CHECK(max_abs_diff(gen.values, tvi.values) == 0.0);
  }
  // A sparse time-indexed model with cycles mixed in: topological against exact PI.
  const sparse_mdp m = test::random_sparse_mdp(2000, 4, 1, 5, 0.9);
  const auto tvi = solve(topological_value_iteration{.epsilon = 1e-11}, m);
  const auto pi = solve(policy_iteration{.epsilon = 1e-11, .exact_evaluation = true}, m);
  REQUIRE(tvi.status == solver_status::converged);
  CHECK(max_abs_diff(tvi.values, pi.values) <= 1e-9);
}

TEST_CASE("policy iteration: exact evaluation of the optimal policy reproduces V*, γ = 1 delegates") {
  const sparse_mdp m = test::random_sparse_mdp(200, 5, 3, 99, 0.9);
  const auto pi = solve(policy_iteration{.epsilon = 1e-9, .exact_evaluation = true}, m);
  REQUIRE(pi.status == solver_status::converged);
  const auto v = evaluate_policy(m, pi.policy, 0.9);
  CHECK(max_abs_diff(v, pi.values) <= 1e-9);
  CHECK(bellman_residual(m, std::span<const real>(pi.values), 0.9) <= 1e-9);

  // Modified PI needs fewer full Bellman sweeps than value iteration on a slowly mixing grid.
  const sparse_mdp grid = test::gridrand_mdp(20, 20, 3);
  const auto vi = solve(value_iteration{.epsilon = 1e-8}, grid);
  const auto mpi = solve(policy_iteration{.epsilon = 1e-8, .evaluation_sweeps = 30}, grid);
  REQUIRE(mpi.status == solver_status::converged);
  CHECK(mpi.iterations < vi.iterations / 3);
  CHECK(max_abs_diff(mpi.values, vi.values) <= 2e-8);

  // γ = 1, all policies proper: −(expected steps) to the goal.
  sparse_mdp_builder b(4, 2);
  for (state_index s = 0; s < 3; ++s) {
    b.add_transition(s, 0, s + 1, 0.5).add_transition(s, 0, s, 0.5).set_reward(s, 0, -1.0);
    b.add_transition(s, 1, 3, 0.1).add_transition(s, 1, s, 0.9).set_reward(s, 1, -1.0);
  }
  b.add_transition(3, 0, 3, 1.0).add_transition(3, 1, 3, 1.0);
  const auto ssp = solve(policy_iteration{}, std::move(b).build());
  REQUIRE(ssp.status == solver_status::converged);
  // From 2: min(2 steps forward, 10 steps jump) = 2; from 1: 4; from 0: 6 (jump: 10).
  CHECK(ssp.values[2] == doctest::Approx(-2.0));
  CHECK(ssp.values[1] == doctest::Approx(-4.0));
  CHECK(ssp.values[0] == doctest::Approx(-6.0));
}

TEST_CASE("finite horizon: two-state example solved by hand, time-indexed policy") {
  // State 0: action 0 "safe" reward 1 stay; action 1 "invest" reward 0, go to state 1.
  // State 1: reward 3 per step, stays. H = 1: take 1 now. H = 3: invest (0 + 3 + 3 = 6 > 3).
  sparse_mdp_builder b(2, 2);
  b.add_transition(0, 0, 0, 1.0).set_reward(0, 0, 1.0);
  b.add_transition(0, 1, 1, 1.0);
  b.add_transition(1, 0, 1, 1.0).add_transition(1, 1, 1, 1.0).set_reward(1, 0, 3.0).set_reward(1, 1, 3.0);
  const sparse_mdp m = std::move(b).build();
  const auto r = solve(finite_horizon{.horizon = 3}, m);
  CHECK(r.status == solver_status::converged);
  CHECK(r.values[0] == doctest::Approx(6.0));
  CHECK(r.values[1] == doctest::Approx(9.0));
  CHECK(action(r, 0, 0) == 1);  // 3 steps to go: invest
  CHECK(action(r, 1, 0) == 1);  // 2 steps to go: 0 + 3 > 1 + 1
  CHECK(action(r, 2, 0) == 0);  // last step: take the 1
  const auto one = solve(finite_horizon{.horizon = 1}, m);
  CHECK(one.values[0] == doctest::Approx(1.0));
  CHECK_THROWS_AS((void)solve(finite_horizon{.horizon = 0}, m), error);
}
