// The law harness of the task's remaining component concepts (trajectories have theirs in
// components.cpp): Noise, HumanModel, Reward, Controller, and Mdp / Pomdp for the composed models.
// Each law is a property every model of the concept must keep, checked on every component that
// dtplan ships for the slot.
#include <dtplan/concepts/controller.hpp>
#include <dtplan/concepts/reward.hpp>
#include <dtplan/concepts/trajectory.hpp>
#include <dtplan/controller.hpp>
#include <dtplan/kinematics/icub_arm.hpp>
#include <dtplan/model/check_model.hpp>
#include <dtplan/model/human_model.hpp>
#include <dtplan/problems/forearm_cylinder.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/problems/static_ball.hpp>
#include <dtplan/reward.hpp>
#include <dtplan/trajectory.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

using namespace dtplan;

namespace {

/// Noise: offsets distinct, probabilities in (0, 1] summing to one; the sampler is finite and
/// reproducible from the same seed.
template <class N>
void noise_laws(const N& n) {
  real total = 0.0;
  std::set<int> seen;
  for (const offset_weight w : n.offsets()) {
    CHECK(w.probability > 0.0);
    CHECK(w.probability <= 1.0);
    CHECK(seen.insert(w.offset).second);
    total += w.probability;
  }
  CHECK(total == doctest::Approx(1.0).epsilon(1e-12));
  std::mt19937_64 a(5), b(5);
  for (int i = 0; i < 100; ++i) {
    const real x = n.sample(a);
    CHECK(std::isfinite(x));
    CHECK(x == n.sample(b));
  }
}

/// HumanModel: distances are finite and non-negative when enabled, the radius is non-negative, and
/// a point on the arm is within the radius (so "unsafe" is reachable at all).
template <class H>
void human_laws(const H& h, const point<3>& ball, const point<3>& on_arm) {
  CHECK(h.radius() >= 0.0);
  if (!h.enabled()) return;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<real> u(-0.5, 0.5);
  for (int i = 0; i < 200; ++i) {
    const point<3> p{ball[0] + u(rng), ball[1] + u(rng), ball[2] + u(rng)};
    for (real progress : {0.0, 0.5, 1.0}) {
      const real d = h.distance(p, ball, progress);
      CHECK(std::isfinite(d));
      CHECK(d >= 0.0);
      CHECK(d == h.distance(p, ball, progress));
    }
  }
  CHECK(h.distance(on_arm, ball, 0.5) <= h.radius());
}

/// Reward: finite and a function of its arguments (the same call gives the same value).
template <class R>
void reward_laws(const R& r) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<real> u(-0.2, 0.2);
  for (int i = 0; i < 200; ++i) {
    task_state s, s2;
    for (std::size_t k = 0; k < 3; ++k) s.hand[k] = u(rng), s.target[k] = u(rng), s2.hand[k] = u(rng), s2.target[k] = u(rng);
    s2.unsafe = i % 3 == 0;
    s2.goal = i % 5 == 0;
    s2.catchable = s2.goal;
    s2.grasp = s2.goal;
    const task_action a{{1, -1, 1}, i % 2 == 0};
    const real x = r(s, a, s2);
    CHECK(std::isfinite(x));
    CHECK(x == r(s, a, s2));
  }
}

/// Controller: every (state, action) gives a distribution over the workspace's cells with
/// non-negative probabilities summing to one, the same on every call.
template <class C>
void controller_laws(const C& c, std::size_t cells, const std::vector<std::array<int, 3>>& moves) {
  for (std::size_t s = 0; s < cells; ++s)
    for (const auto& m : moves) {
      const auto d = c.apply(s, m);
      real total = 0.0;
      for (std::size_t k = 0; k < d.size(); ++k) {
        CHECK(d.index(k) < cells);
        CHECK(d.probability(k) >= 0.0);
        total += d.probability(k);
      }
      CHECK(total == doctest::Approx(1.0).epsilon(1e-12));
      CHECK(c.apply(s, m) == d);
    }
}

}  // namespace

TEST_CASE("Noise laws: gaussian_neighbours (centred, shifted, truncated) and no_noise") {
  static_assert(Noise<gaussian_neighbours> && Noise<no_noise>);
  noise_laws(no_noise{});
  noise_laws(gaussian_neighbours{});
  for (real sigma : {0.0, 0.5, 1.0, 2.0, 3.0})
    for (real mu : {0.0, 1.0, -0.5})
      for (std::size_t n : {1u, 3u, 5u, 7u}) noise_laws(gaussian_neighbours{.mu = mu, .sigma = sigma, .neighbours = n});
}

TEST_CASE("HumanModel laws: forearm_cylinder (both phi ends, both planes) and no_human") {
  static_assert(HumanModel<forearm_cylinder> && HumanModel<no_human>);
  human_laws(no_human{}, {0, 0, 0}, {0, 0, 0});
  const point<3> ball{0.0, 0.53, 0.35};
  // Half-way along the arm at progress 0.5 (phi = pi/2 for the paper's range: straight up).
  human_laws(forearm_cylinder{}, ball, {0.0, 0.53 + 0.15, 0.35});
  human_laws(forearm_cylinder{.considered = false}, ball, ball);
  human_laws(forearm_cylinder{.phi_start = std::numbers::pi / 4, .phi_end = std::numbers::pi / 4,
                              .along = {0.0, -1.0, 0.0}, .up = {0.0, 0.0, 1.0}},
             ball, {0.0, 0.53 - 0.1, 0.35 + 0.1});
  CHECK(no_human{}.distance({0, 0, 0}, {0, 0, 0}, 0.0) == std::numeric_limits<real>::infinity());
}

TEST_CASE("Reward laws: every term and the paper's weighted sum") {
  reward_laws(distance_cost<l2>{.scale = 0.4});
  reward_laws(distance_cost<l1>{.scale = 0.6});
  reward_laws(unsafe_penalty{});
  reward_laws(goal_bonus{});
  reward_laws(paper_parameters(0.0, true).reward);
}

TEST_CASE("Controller laws: ideal (both edge rules) and Cartesian (deterministic and noisy)") {
  const auto ws = uniform_grid<3>(box<3>{{-0.30, 0.10, -0.02}, {-0.26, 0.14, 0.02}}, {0.02, 0.02, 0.02});
  const auto moves = diagonal_moves();
  controller_laws(ideal_controller(ws), ws.size(), moves);
  controller_laws(ideal_controller(ws, edge_rule::stay), ws.size(), moves);
  icub_arm::joint_vector home;
  home << 0, 0, 0, -25, 20, 0, 50, 0, 0, 0;
  home *= std::numbers::pi / 180;
  controller_laws(cartesian_controller<icub_arm>(make_icub_arm(), ws, home), ws.size(), moves);
  controller_laws(cartesian_controller<icub_arm>(make_icub_arm(), ws, home, {.noise_sigma = 0.005}), ws.size(), moves);
}

TEST_CASE("Mdp / Pomdp laws of the composed models: check_model on every Figure 6 row and the static POMDP") {
  for (real sigma : {0.0, 1.0, 2.0, 3.0})
    for (bool arm : {false, true}) {
      const mdp<paper_task> m(paper_parameters(sigma, arm));
      const auto report = check_model(m);
      CAPTURE(sigma);
      CAPTURE(arm);
      CHECK(report.ok());
    }
  CHECK(check_model(make_static_ball_pomdp(1.0)).ok());
}
