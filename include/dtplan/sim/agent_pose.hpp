#pragma once
/// \file
/// `agent_pose`: where the simulated robot is, in the task's (simulator world) frame.
#include <dtplan/space/box.hpp>

#include <vector>

namespace dtplan {

/// The continuous state of the simulated agent: the hand position in the task's frame and,
/// for an articulated agent, its joint vector (rad; empty for a point agent).
struct agent_pose {
  point<3> hand{};
  std::vector<real> joints{};
  real reach_error = 0.0;  ///< m: how far the last move fell short of the position asked for
};

}  // namespace dtplan
