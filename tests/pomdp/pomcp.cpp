// POMCP on tiger: as a belief policy it earns well above every policy blind to the observations,
// below the exact 30-step optimum; online with particles, the root belief follows the observations.
#include "problems.hpp"

#include <dtplan/solver/pomcp.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>

#include <doctest/doctest.h>

#include <cmath>

using namespace dtplan;

TEST_CASE("POMCP on tiger as a belief policy") {
  const auto m = test::tiger(0.95);
  // Uniformly random rollouts open doors at random and drown the search in noise (Q ≈ −450
  // everywhere); rollouts that only listen are the usual fix, and exercise the rollout slot.
  const auto planner = solve(pomcp{.simulations = 500,
                                   .seed = 3,
                                   .rollout = [](state_index, std::mt19937_64&) { return action_index{0}; }},
                             m);
  const auto sim = simulate_policy(m, planner, {.episodes = 50, .horizon = 30, .seed = 11});
  // Over 30 steps: the optimum V_30(b0) = 14.87 (exhaustive VI) bounds every policy; the best policy that
  // ignores the observations listens throughout, −(1 − γ³⁰)/(1 − γ) = −15.71 (opening blind costs 45 a time).
  test::exhaustive_solver exact(m);
  const real optimum = exact.value({0.5, 0.5}, 30);
  const real listen_only = -(1.0 - std::pow(0.95, 30)) / (1.0 - 0.95);
  MESSAGE("POMCP on tiger.95, 30 steps: " << sim.mean << " +- " << sim.half_width << " (optimum " << optimum
                                          << ", listening only " << listen_only << ")");
  CHECK(sim.low() <= optimum);
  // POMCP uses what it hears: its whole 95% interval lies more than 10 above every blind policy. A planner
  // whose belief ignored the observations could not; nor do weakened ones (measured with this seed: random
  // rollouts −60 ± 24, 20 simulations a step −23 ± 15).
  CHECK(sim.low() > listen_only + 10.0);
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
