#pragma once
/// \file
/// The static-ball POMDP of the paper's Figure 6 (404 states, 404 observations).
///
/// The count factors as 10 (x) · 4 (y) · 10 (z) = 400 grasp-off hand cells with the one ball
/// sample, plus 4 grasp-on states: grasp-on states exist only where the hand can grasp the
/// ball (`grasp_states::graspable`), and with the ball top at (0, 0.56, 0.35) exactly the four
/// cells (±0.01, 0.57, 0.35 ± 0.01) lie within the 2 cm catch distance (at 1.73 cm; the next
/// cells are 3.3 cm away). The observations are the 404 states as sensed through the paper's
/// Gaussian over neighbouring states. The human arm is not considered (the paper's static
/// experiment, like its system's static configurations, has none).
#include <dtplan/model/task_pomdp.hpp>
#include <dtplan/problems/paper_task.hpp>

namespace dtplan {

/// The static-ball task: the paper's components with the ball held still.
struct static_ball_task : paper_task {};

[[nodiscard]] inline uniform_grid<3> static_ball_workspace() {
  return uniform_grid<3>(box<3>{{-0.09, 0.57, 0.26}, {0.09, 0.63, 0.44}}, {0.02, 0.02, 0.02});
}

/// The task values: one ball sample at (0, 0.53, 0.35), graspable-only grasp-on states.
[[nodiscard]] inline mdp<static_ball_task>::parameters static_ball_parameters() {
  const uniform_grid<3> ws = static_ball_workspace();
  mdp<static_ball_task>::parameters p{
      .workspace = ws,
      .trajectory = line_trajectory{.start = {0.0, 0.53, 0.35}, .direction = {1.0, 0.0, 0.0}, .velocity = 0.0,
                                    .samples = 1},
      .noise = gaussian_neighbours{.mu = 0.0, .sigma = 0.0, .neighbours = 1, .metres_per_step = 0.02},
      .human = forearm_cylinder{.considered = false},
      .controller = ideal_controller(ws, edge_rule::stay),
      .reward = {},
      .catching = catch_rule{},
      .moves = diagonal_moves(),
      .grasp = grasp_states::graspable,
      .start_hand = {0.07, 0.63, 0.28},
      .discount = 0.95,
  };
  p.reward.term<0>().scale = diagonal<l2>(ws.region());
  return p;
}

/// The static-ball POMDP with observation noise σ (grid steps) over the 7 nearest states.
[[nodiscard]] inline pomdp<static_ball_task> make_static_ball_pomdp(real sigma = 1.0) {
  return pomdp<static_ball_task>(static_ball_parameters(), observation_noise{.mu = 0.0, .sigma = sigma, .neighbours = 7});
}

}  // namespace dtplan
