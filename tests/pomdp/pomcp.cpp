// POMCP on tiger: as a belief policy it earns close to V* (19.37) where always listening
// earns −20; online with particles, the root belief follows the observations.
#include "problems.hpp"

#include <dtplan/solver/pomcp.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>

#include <doctest/doctest.h>

using namespace dtplan;

TEST_CASE("POMCP on tiger as a belief policy") {
  const auto m = test::tiger(0.95);
  // Uniformly random rollouts open doors at random and drown the search in noise (Q ≈ −450
  // everywhere); rollouts that only listen are the usual fix, and exercise the rollout slot.
  const auto planner = solve(pomcp{.simulations = 500,
                                   .seed = 3,
                                   .rollout = [](state_index, std::mt19937_64&) { return action_index{0}; }},
                             m);
  const auto sim = simulate_policy(m, planner, {.episodes = 20, .horizon = 30, .seed = 11});
  MESSAGE("POMCP on tiger.95: " << sim.mean << " +- " << sim.half_width);
  // V*(b0) = 19.37 (exhaustive VI, SARSOP) bounds every policy; a 30-step horizon only lowers the mean further.
  CHECK(sim.low() <= 19.3722);
  // Far above any policy that opens blindly (−45/(1−γ) = −900) or never opens (−20).
  CHECK(sim.mean > 0.0);
}

TEST_CASE("POMCP online: particles follow the observations") {
  const auto m = test::tiger(0.95);
  auto planner = solve(pomcp{.simulations = 1000, .particles = 500, .seed = 5}, m);
  CHECK(planner.particles().size() == 500);
  const action_index a = planner.plan();
  CHECK(a == 0);  // from the uniform belief the only sensible action is to listen
  CHECK(planner.root_visits(0) > planner.root_visits(1));
  planner.update(0, 0);  // heard the tiger on the left
  planner.update(0, 0);  // twice
  std::size_t left = 0;
  for (auto s : planner.particles()) left += s == 0;
  // Exact belief after two consistent listens: 0.85²/(0.85²+0.15²) = 0.97.
  CHECK(static_cast<real>(left) / static_cast<real>(planner.particles().size()) > 0.85);
  CHECK(planner.plan() == 2);  // open the right door
}
