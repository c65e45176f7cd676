#pragma once
/// \file
/// What a composed task's states and actions mean: `task_state`, `task_action`, and the
/// catch rule and grasp-state choice they are built with.
#include <dtplan/space/box.hpp>

#include <array>
#include <cstddef>

namespace dtplan {

/// Which grasp-on states a task has.
enum class grasp_states {
  /// Every hand cell × object sample has a grasp-on twin: |S| = cells · 2 · samples. The
  /// paper's Figure 6 configurations (the original code's `farGrasp`).
  all,
  /// Grasp-on states exist only where the hand can grasp the object (within the catch
  /// distance); elsewhere closing the hand grasps nothing and the flag stays off.
  /// |S| = cells · samples + #(catchable cell, sample) pairs.
  graspable,
};

/// When the robot holds the object: the hand within `distance` (L2) of the grasp point, the
/// object centre displaced by its radius along `up` (the top of the ball: the robot reaches
/// from above), and grasp on.
struct catch_rule {
  real distance = 0.02;           ///< m; the paper's system used 2 cm (`distThreshold`)
  real ball_radius = 0.03;        ///< m (paper, section 7)
  point<3> up{0.0, 1.0, 0.0};     ///< the simulator world's vertical (y up)
};

/// A state of a composed task, spelled out: what reward terms and labels read.
struct task_state {
  point<3> hand{};               ///< centre of the hand's workspace cell
  bool grasp = false;            ///< grasp flag
  std::size_t sample = 0;        ///< object sample (control step along the trajectory)
  point<3> ball{};               ///< object centre at that sample
  point<3> target{};             ///< grasp point: centre + radius · up
  real human_distance = 0.0;     ///< smallest robot–human arm distance (+inf without a human)
  bool catchable = false;        ///< hand within the catch distance of the grasp point
  bool unsafe = false;           ///< human_distance <= the arm radius: unsafe termination
  bool goal = false;             ///< catchable, grasp on and not unsafe: the catch
  bool end = false;              ///< last sample of a moving object: the trajectory is over
  bool terminal = false;         ///< goal, unsafe or end: absorbing
};

/// An action of a composed task: a move of the hand in workspace grid steps and the grasp bit.
struct task_action {
  std::array<int, 3> move{};
  bool grasp = false;
};

}  // namespace dtplan
