#pragma once
/// \file
/// `paper_task`: the catch task of the paper's section 7, and its default values.
///
/// Coordinates are the iCub simulator's world frame, as in the paper (y up, z in front of the
/// robot; facts/icub.md §2.3 maps them to the robot root frame: x_r = −z_w − 0.026,
/// y_r = −x_w, z_r = y_w − 0.5976).
///
/// The counts of the paper's Figure 6 (10,584 states, 16 actions) factor as
///   14 (x) · 3 (y) · 14 (z) hand cells · 2 (grasp) · 9 ball samples = 588 · 2 · 9 = 10,584,
/// with no extra absorbing states: the catch, unsafe and end-of-trajectory states are states
/// of the product made absorbing. The workspace box is x ∈ [−0.13, 0.13], y ∈ [0.57, 0.61],
/// z ∈ [0.22, 0.48] m at a 2 cm step (the paper's system: x ∈ [−13, 13], y ∈ [57, 60] at a
/// 2 cm step, which its round((max − min)/step) + 1 counted as the 3 values 57, 59, 61 cm,
/// z ∈ [22, 48]); the ball moves from (−0.10, 0.53, 0.35) at V_x = 0.02 m per step, 9 samples
/// to x = 0.06 (the paper's system: from −10 to 6 cm, 9 samples); 16 actions are the 8 moves of
/// ±2 cm on every axis × the grasp bit.
#include <dtplan/controller/ideal_controller.hpp>
#include <dtplan/discretise/uniform_grid.hpp>
#include <dtplan/model/task_mdp.hpp>
#include <dtplan/problems/forearm_cylinder.hpp>
#include <dtplan/reward.hpp>
#include <dtplan/trajectory.hpp>

#include <cmath>

namespace dtplan {

/// The paper's composition: a 2 cm hand grid, a noisy line, the human forearm, the ideal
/// (deterministic) controller and the reward ⟨−d, −c_u, +c_g⟩·w with the L2 norm.
struct paper_task {
  using workspace = uniform_grid<3>;
  using trajectory = line_trajectory;
  using noise = gaussian_neighbours;
  using human = forearm_cylinder;
  using controller = ideal_controller;
  using reward = weighted_sum<distance_cost<l2>, unsafe_penalty, goal_bonus>;
};

/// The paper's workspace box and grid (588 cells).
[[nodiscard]] inline uniform_grid<3> paper_workspace() {
  return uniform_grid<3>(box<3>{{-0.13, 0.57, 0.22}, {0.13, 0.61, 0.48}}, {0.02, 0.02, 0.02});
}

/// The length of a box's diagonal in a norm: what `distance_cost` divides by, so that −d ∈ [−1, 0]
/// for a hand and target in the box.
template <class Norm>
[[nodiscard]] real diagonal(const box<3>& b) {
  return Norm::distance(b.lower, b.upper);
}

/// The values of a Figure 6 row: noise σ (in samples; 0 is "no noise") and whether the human
/// arm is considered. Everything else is the paper's section 7.
[[nodiscard]] inline mdp<paper_task>::parameters paper_parameters(real sigma = 0.0, bool human_arm = false) {
  const uniform_grid<3> ws = paper_workspace();
  mdp<paper_task>::parameters p{
      .workspace = ws,
      .trajectory = line_trajectory{.start = {-0.10, 0.53, 0.35}, .direction = {1.0, 0.0, 0.0}, .velocity = 0.02,
                                    .samples = 9},
      .noise = gaussian_neighbours{.mu = 0.0, .sigma = sigma, .neighbours = 5, .metres_per_step = 0.02},
      .human = forearm_cylinder{.considered = human_arm},
      .controller = ideal_controller(ws, edge_rule::stay),
      .reward = {},
      .catching = catch_rule{.distance = 0.02, .ball_radius = 0.03, .up = {0.0, 1.0, 0.0}},
      .moves = diagonal_moves(),
      .grasp = grasp_states::all,
      .start_hand = {0.01, 0.61, 0.36},
      .discount = 0.95,
  };
  p.reward.term<0>().scale = diagonal<l2>(ws.region());
  p.reward.term<1>().cost = 50.0;
  p.reward.term<2>().bonus = 500.0;
  return p;
}

}  // namespace dtplan
