// Beliefs (τ and P(o|b,a), hand-computed on tiger), and the initial bounds
// (blind ≤ V* ≤ FIB ≤ QMDP, QMDP's closed form on tiger, the sawtooth interpolation).
#include "problems.hpp"

#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/sawtooth_bound.hpp>

#include <doctest/doctest.h>

using namespace dtplan;

TEST_CASE("belief update on tiger matches the hand computation") {
  const auto m = test::tiger(0.95);
  belief_updater u(m);
  const belief b0 = initial_belief(m);
  CHECK(u.observation_probability(b0, 0, 0) == doctest::Approx(0.5));
  const belief b1 = update(u, b0, 0, 0);  // listen, hear left
  CHECK(b1[0] == doctest::Approx(0.85));
  CHECK(b1[1] == doctest::Approx(0.15));
  // Twice: 0.85² / (0.85² + 0.15²).
  const belief b2 = update(u, b1, 0, 0);
  CHECK(b2[0] == doctest::Approx(0.85 * 0.85 / (0.85 * 0.85 + 0.15 * 0.15)));
  CHECK(u.observation_probability(b1, 0, 1) == doctest::Approx(0.85 * 0.15 + 0.15 * 0.85));
  // Hear left then right: back to uniform.
  const belief b3 = update(u, b1, 0, 1);
  CHECK(b3[0] == doctest::Approx(0.5));
  // Opening resets to uniform whatever the observation.
  const belief b4 = update(u, b2, 1, 1);
  CHECK(b4[0] == doctest::Approx(0.5));
  std::vector<belief_successor> succ;
  u.successors(b1, 0, succ);
  REQUIRE(succ.size() == 2);
  CHECK(succ[0].probability + succ[1].probability == doctest::Approx(1.0));
  CHECK(succ[0].next == b2);
}

TEST_CASE("an observation with probability zero has no successor belief") {
  // One state, one action, two observations, observation 1 impossible.
  sparse_pomdp_builder b(2, 1, 2);
  b.add_transition(0, 0, 0, 1.0).add_transition(1, 0, 1, 1.0);
  b.add_observation(0, 0, 0, 1.0).add_observation(0, 1, 1, 1.0);
  b.set_discount(0.9).set_initial_belief(sparse_distribution::point(0));
  const auto m = std::move(b).build();
  belief_updater u(m);
  const belief b0 = initial_belief(m);
  CHECK(u.observation_probability(b0, 0, 1) == 0.0);
  CHECK_FALSE(u.try_update(b0, 0, 1).has_value());
  CHECK_THROWS_AS((void)update(u, b0, 0, 1), error);
  CHECK_THROWS_AS((void)update(u, b0, 0, 7), error);
  std::vector<belief_successor> succ;
  u.successors(b0, 0, succ);
  REQUIRE(succ.size() == 1);
  CHECK(succ[0].observation == 0);
}

TEST_CASE("QMDP on tiger has its closed form, and blind <= FIB <= QMDP") {
  const real g = 0.95;
  const auto m = test::tiger(g);
  // The MDP opens the safe door every step: V = 10 / (1 − γ); listening then is worth −1 + γV.
  const real v = 10.0 / (1.0 - g);
  const auto qmdp = qmdp_upper_bound(m);
  CHECK(qmdp(0, 0) == doctest::Approx(-1.0 + g * v).epsilon(1e-6));
  CHECK(qmdp(0, 2) == doctest::Approx(10.0 + g * v).epsilon(1e-6));
  CHECK(qmdp(0, 1) == doctest::Approx(-100.0 + g * v).epsilon(1e-6));
  const belief b0 = initial_belief(m);
  CHECK(qmdp.value(b0) == doctest::Approx(-1.0 + g * v).epsilon(1e-6));
  // Sound even when stopped early: McQueen's shift keeps each iterate above the fixed point.
  const auto early = qmdp_upper_bound(m, {.tolerance = 1e-7, .max_iterations = 3});
  for (std::size_t k = 0; k < early.q.size(); ++k) CHECK(early.q[k] >= qmdp.q[k] - 1e-6);
  const auto fib = fib_upper_bound(m);
  for (std::size_t k = 0; k < fib.q.size(); ++k) CHECK(fib.q[k] <= qmdp.q[k] + 1e-9);
  const auto blind = blind_lower_bound(m);
  // Always listening: −1 / (1 − γ); always opening the left door: (−100 + 10) / 2 / (1 − γ).
  CHECK(blind[0].values[0] == doctest::Approx(-1.0 / (1.0 - g)).epsilon(1e-6));
  CHECK(blind[1].values[0] == doctest::Approx((-100.0 + g * -45.0 / (1.0 - g))).epsilon(1e-6));
  // Tiger's V*(b0) = 19.37 (SARSOP's bounds 19.3711 .. 19.3721): between the blind and FIB bounds.
  real l = -1e9;
  for (const auto& a : blind) l = std::max(l, a.dot(b0));
  CHECK(l <= 19.3721);
  CHECK(fib.value(b0) >= 19.3711);
  CHECK(fib.value(b0) < qmdp.value(b0));
}

TEST_CASE("the bounds refuse an undiscounted model with a reason") {
  const auto m = test::tiger(1.0);
  CHECK_THROWS_WITH_AS((void)fib_upper_bound(m), doctest::Contains("discount < 1"), error);
  CHECK_THROWS_AS((void)blind_lower_bound(m), error);
}

TEST_CASE("sawtooth interpolation on two states") {
  // Corners 10 and 4; a point (0.5, 0.5) with value 5 (corner interpolation gives 7).
  sawtooth_bound u({10.0, 4.0});
  belief mid;
  mid.add(0, 0.5);
  mid.add(1, 0.5);
  CHECK(u.value(mid) == doctest::Approx(7.0));
  CHECK(u.add(mid, 5.0));
  CHECK(u.value(mid) == doctest::Approx(5.0));
  // At b = (0.75, 0.25): v_c·b = 8.5, ratio min(0.75/0.5, 0.25/0.5) = 0.5, so 8.5 + (5 − 7)·0.5 = 7.5.
  belief b;
  b.add(0, 0.75);
  b.add(1, 0.25);
  CHECK(u.value(b) == doctest::Approx(7.5));
  // A corner belief is untouched by the point (ratio 0).
  CHECK(u.value(belief::point(0)) == doctest::Approx(10.0));
  CHECK_FALSE(u.add(b, 7.6));  // no improvement: not added
  CHECK(u.add(b, 6.0));
  CHECK(u.num_points() == 2);
  // The point at mid still binds there; a higher point at mid would be pruned.
  u.prune();
  CHECK(u.num_points() == 2);
  CHECK(u.value(mid) == doctest::Approx(5.0));
}

TEST_CASE("the initial bounds are sound at every iteration limit, a limit of zero is refused") {
  // Tiger's V*(b0) lies in SARSOP's bracket 19.3711 .. 19.3721 (γ = 0.95).
  const auto m = test::tiger(0.95);
  const belief b0 = initial_belief(m);
  const auto blind_value = [&](const std::vector<alpha_vector>& blind) {
    real l = -1e300;
    for (const auto& a : blind) l = std::max(l, a.dot(b0));
    return l;
  };
  for (std::size_t k : {1, 2, 3, 10}) {
    CAPTURE(k);
    const bound_options o{.tolerance = 1e-7, .max_iterations = k};
    CHECK(blind_value(blind_lower_bound(m, o)) <= 19.3721);
    CHECK(qmdp_upper_bound(m, o).value(b0) >= 19.3711);
    CHECK(fib_upper_bound(m, o).value(b0) >= 19.3711);
  }
  // Zero iterations compute nothing: refused (naming the setting), or else still a bound.
  const bound_options zero{.max_iterations = 0};
  const auto sound_or_refused = [](auto compute, auto is_sound) {
    try {
      return static_cast<bool>(is_sound(compute()));
    } catch (const error& e) {
      return std::string(e.what()).find("max_iterations") != std::string::npos;
    }
  };
  CHECK(sound_or_refused([&] { return blind_value(blind_lower_bound(m, zero)); }, [](real l) { return l <= 19.3721; }));
  CHECK(sound_or_refused([&] { return qmdp_upper_bound(m, zero).value(b0); }, [](real u) { return u >= 19.3711; }));
  CHECK(sound_or_refused([&] { return fib_upper_bound(m, zero).value(b0); }, [](real u) { return u >= 19.3711; }));
  CHECK(sound_or_refused([&] { return solve(sarsop{.bounds = zero}, m); },
                         [](const point_based_result& r) { return r.lower <= 19.3721 && r.upper >= 19.3711; }));
}
