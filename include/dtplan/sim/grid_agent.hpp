#pragma once
/// \file
/// `grid_agent`: the ideal agent of the paper's Figure 6 experiments in continuous space. The
/// hand is a point and goes exactly where a move asks (the centre of the target cell): the
/// deterministic controller C_ctr of section 7. Its distance to the human is the signed
/// distance from that point to the forearm shape (geometry's `min_distance`), so the robot is
/// unsafe where the model says it is (hand within r_h of the forearm axis).
///
/// Models the simulator's agent interface: `reset(start)`, `move(pose, target)`,
/// `human_distance(pose, forearm)` (forearm a `cylinder` in the task's frame). Complexity: O(1) per call (one distance query).
#include <dtplan/geometry/min_distance.hpp>
#include <dtplan/geometry/shape.hpp>
#include <dtplan/sim/agent_pose.hpp>

#include <array>
#include <span>

namespace dtplan {

class grid_agent {
 public:
  /// The hand at `start` (the simulator passes the centre of the start cell).
  [[nodiscard]] agent_pose reset(const point<3>& start) const { return {.hand = start}; }
  /// The hand at the target: the ideal controller always arrives.
  [[nodiscard]] agent_pose move(const agent_pose&, const point<3>& target) const { return {.hand = target}; }
  /// Signed distance from the hand point to the human forearm (≤ 0: touching or inside).
  [[nodiscard]] real human_distance(const agent_pose& pose, const cylinder& human) const {
    const std::array<shape, 1> robot{sphere{.centre = vec3(pose.hand[0], pose.hand[1], pose.hand[2]), .radius = 0.0}};
    const std::array<shape, 1> other{human};
    return min_distance(std::span<const shape>(robot), std::span<const shape>(other)).distance;
  }
};

}  // namespace dtplan
