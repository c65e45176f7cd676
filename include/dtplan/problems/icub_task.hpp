#pragma once
/// \file
/// `icub_paper_task`: the paper's task with the iCub Cartesian controller instead of the
/// ideal one. One slot changes; the values move to the robot root frame, where the arm's
/// kinematics live.
///
/// The paper's world-frame box maps (facts icub.md §2.3: x_r = −z_w − 0.026, y_r = −x_w,
/// z_r = y_w − 0.5976) to the root-frame box x_r ∈ [−0.506, −0.246], y_r ∈ [−0.13, 0.13],
/// z_r ∈ [−0.0276, 0.0124] (in front of the robot at table height), still 14 · 14 · 3 = 588
/// cells at 2 cm; the ball line runs from (−0.376, 0.10, −0.0676) along −y_r (world +x);
/// up is +z_r. The counts are those of `paper_task` (10,584 states, 16 actions). The hand of
/// the robot is the cell it is in (the controller reports the cell FK reaches). The human arm is
/// measured against the whole robot arm, not the hand point: `forearm_cylinder` takes the arm's
/// shapes (upper arm, forearm, palm) at each cell's cached joint vector and the task is unsafe where
/// geometry's signed distance to the forearm cylinder is ≤ 0 (computed once per cell and sample).
#include <dtplan/controller/cartesian_controller.hpp>
#include <dtplan/kinematics/icub_arm.hpp>
#include <dtplan/kinematics/icub_frames.hpp>
#include <dtplan/problems/paper_task.hpp>

#include <numbers>

namespace dtplan {

/// The paper's composition with the iCub arm under Cartesian control.
struct icub_paper_task : paper_task {
  using controller = cartesian_controller<icub_arm>;
};

/// A world-frame point of the simulator in the root frame.
[[nodiscard]] inline point<3> world_to_root(const point<3>& w) {
  const Eigen::Vector3d r = sim_world_point_to_root(Eigen::Vector3d(w[0], w[1], w[2]));
  return {r.x(), r.y(), r.z()};
}

/// The paper's workspace box (world frame) in the root frame, at 2 cm.
[[nodiscard]] inline uniform_grid<3> icub_paper_workspace() {
  const point<3> a = world_to_root({-0.13, 0.57, 0.22}), b = world_to_root({0.13, 0.61, 0.48});
  box<3> region;
  for (std::size_t i = 0; i < 3; ++i) region.lower[i] = std::min(a[i], b[i]), region.upper[i] = std::max(a[i], b[i]);
  return uniform_grid<3>(region, {0.02, 0.02, 0.02});
}

/// The simulator's start posture of the arm (torso 0; arm −25, 20, 0, 50, 0, 0, 0 degrees).
[[nodiscard]] inline icub_arm::joint_vector icub_home_posture() {
  constexpr real deg = std::numbers::pi / 180.0;
  icub_arm::joint_vector q;
  q << 0, 0, 0, -25 * deg, 20 * deg, 0, 50 * deg, 0, 0, 0;
  return q;
}

/// The values of a Figure 6 row with the Cartesian controller of the given arm (the paper's
/// system used the left arm with the torso enabled).
[[nodiscard]] inline mdp<icub_paper_task>::parameters icub_paper_parameters(
    real sigma = 0.0, bool human_arm = false, icub_arm_options arm = {.side = arm_side::left, .free_torso = true}) {
  const uniform_grid<3> ws = icub_paper_workspace();
  const auto world = paper_parameters(sigma, human_arm);
  mdp<icub_paper_task>::parameters p{
      .workspace = ws,
      .trajectory = line_trajectory{.start = world_to_root(world.trajectory.start), .direction = {0.0, -1.0, 0.0},
                                    .velocity = world.trajectory.velocity, .samples = world.trajectory.samples},
      .noise = world.noise,
      .human = world.human,
      .controller = cartesian_controller<icub_arm>(make_icub_arm(arm), ws, icub_home_posture(),
                                                   cartesian_controller_options{.edge = edge_rule::stay}),
      .reward = world.reward,
      .catching = world.catching,
      .moves = world.moves,
      .grasp = world.grasp,
      .start_hand = world_to_root(world.start_hand),
      .discount = world.discount,
  };
  // One IK solve per cell and move now, so that building the task only looks the moves up.
  p.controller.tabulate(p.moves);
  p.human.along = {0.0, -1.0, 0.0};  // world +x
  p.human.up = {0.0, 0.0, 1.0};      // world +y
  p.catching.up = {0.0, 0.0, 1.0};
  return p;
}

}  // namespace dtplan
