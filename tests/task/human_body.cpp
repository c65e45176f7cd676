// The Cartesian-controller task measures the human forearm against the robot's whole arm
// (upper arm, forearm, palm at each cell's cached posture), not the hand point: checked against
// direct geometry calls and a hand-built crossing.
#include <dtplan/geometry/arm_shapes.hpp>
#include <dtplan/geometry/min_distance.hpp>
#include <dtplan/problems/icub_task.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <span>
#include <string>

using namespace dtplan;

namespace {
// The forearm axis's elbow end written out: elbow = ball + L (cos φ along + sin φ up), φ linear
// in the trajectory's progress from φ_start to φ_end.
vec3 elbow_of(const forearm_cylinder& h, const point<3>& ball, real progress) {
  const real phi = h.phi_start + (h.phi_end - h.phi_start) * progress;
  const vec3 along(h.along[0], h.along[1], h.along[2]), up(h.up[0], h.up[1], h.up[2]);
  return vec3(ball[0], ball[1], ball[2]) + h.length * (std::cos(phi) * along + std::sin(phi) * up);
}
}  // namespace

TEST_CASE("icub task with the human arm: unsafe is min_distance(arm shapes, forearm cylinder) <= 0 on every pair") {
  const auto p = icub_paper_parameters(0.0, true);
  const mdp<icub_paper_task> m(p);
  const auto& ctl = p.controller;
  const auto& h = p.human;
  std::size_t unsafe = 0, point_unsafe = 0, arm_only = 0;
  for (std::size_t k = 0; k < m.num_samples(); ++k) {
    const real progress = static_cast<real>(k) / static_cast<real>(m.num_samples() - 1);
    for (std::size_t c = 0; c < m.num_cells(); ++c) {
      const task_state ts = m.state(*m.index_of(c, false, k));
      const std::array<shape, 1> human{
          cylinder{.a = vec3(ts.ball[0], ts.ball[1], ts.ball[2]), .b = elbow_of(h, ts.ball, progress), .radius = 0.02}};
      const auto arm = icub_arm_shapes(ctl.chain(), ctl.joints(c));
      const auto d = min_distance(std::span<const shape>(arm), std::span<const shape>(human));
      CAPTURE(c);
      CAPTURE(k);
      CHECK(ts.unsafe == (d.distance <= 0.0));
      CHECK(ts.human_distance == doctest::Approx(d.distance + 0.02).epsilon(1e-5));
      unsafe += ts.unsafe;
      // The point model's verdict for the same hand: within r_h of the forearm axis.
      const bool by_point = h.distance(ts.hand, ts.ball, progress) <= 0.02;
      point_unsafe += by_point;
      arm_only += ts.unsafe && !by_point;
    }
  }
  MESSAGE(unsafe << " unsafe (cell, sample) pairs with the arm's shapes, " << point_unsafe
                 << " with the hand point; " << arm_only << " unsafe only through the arm");
  CHECK(unsafe > 0);
  CHECK(arm_only > 0);  // the arm's links and palm reach the human where the hand point does not
  // The optimal policy keeps the whole arm clear: its path from the start never enters an unsafe state.
  const auto r = solve(value_iteration{.epsilon = 1e-8}, m);
  REQUIRE(r.status == solver_status::converged);
  state_index s = m.initial_state();
  int steps = 0;
  while (!m.is_terminal(s) && steps < 20) {
    s = m.transition(s, r.policy[s]).index(0);
    ++steps;
  }
  MESSAGE("optimal path: " << steps << " steps, " << std::string(m.is_goal(s) ? "catch" : m.is_unsafe(s) ? "unsafe" : "no catch"));
  CHECK_FALSE(m.is_unsafe(s));
}

TEST_CASE("forearm_cylinder::body_distance: a human forearm across the robot's forearm link, far from the hand") {
  const auto arm_chain = make_icub_arm({.side = arm_side::left, .free_torso = true});
  const auto q = icub_home_posture();
  const auto body = icub_arm_shapes(arm_chain, q);
  const auto& link = std::get<capsule>(body[1]);  // the robot's forearm: elbow → wrist
  const vec3 mid = 0.5 * (link.a + link.b), dir = (link.b - link.a).normalized();
  const vec3 across = dir.unitOrthogonal();
  // A 0.30 m human forearm through the middle of the robot's forearm, perpendicular to it.
  const cylinder human{.a = mid - 0.15 * across, .b = mid + 0.15 * across, .radius = 0.02};
  const vec3 hand = forward_kinematics(arm_chain, q).end_effector.translation();
  // The hand point is far from the human axis: the point model would call this safe.
  const vec3 v = human.b - human.a;
  const real t = std::clamp((hand - human.a).dot(v) / v.squaredNorm(), 0.0, 1.0);
  const real hand_to_axis = (human.a + t * v - hand).norm();
  CHECK(hand_to_axis > 0.05);
  const forearm_cylinder h;
  const real d_rh = h.body_distance(body, human);
  CHECK(d_rh <= h.radius());  // unsafe
  // Independent truth: the axes cross, so the capsule (radius 0.02) and the cylinder (0.02)
  // overlap by at least the smaller radius plus the other: the signed distance is <= -0.02.
  CHECK(d_rh - h.radius() <= -0.02 + 1e-9);
  const std::array<shape, 1> other{human};
  const auto direct = min_distance(std::span<const shape>(body), std::span<const shape>(other));
  CHECK(direct.index_a == 1);
  CHECK(d_rh == doctest::Approx(direct.distance + h.radius()).epsilon(1e-9));
  // Moved 0.5 m away along the link's normal, nothing touches, and the pruned minimum still equals
  // min_distance over all three shapes.
  const cylinder away{.a = human.a + 0.5 * across.cross(dir), .b = human.b + 0.5 * across.cross(dir), .radius = 0.02};
  const std::array<shape, 1> other_away{away};
  const real far = h.body_distance(body, away);
  CHECK(far > h.radius());
  CHECK(far == doctest::Approx(min_distance(std::span<const shape>(body), std::span<const shape>(other_away)).distance +
                               h.radius()).epsilon(1e-9));
}
