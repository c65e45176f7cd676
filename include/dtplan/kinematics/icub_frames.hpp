#pragma once
/// \file
/// The iCub simulator's world frame and the robot root frame.
///
/// The paper's coordinates (ball start (−0.1, 0.53, 0.35), its object space) are in the
/// iCub_SIM (ODE) world frame: y up, z in front of the robot, x to the robot's left.
/// The kinematics work in the robot root frame: x backward, y right, z up, origin at
/// the waist. iCub_SIM's fixed "rototranslation from robot root to simulation world"
/// (iCub.cpp, facts icub.md §2.3), with elevation off (the default):
///
///     x_r = −z_w − 0.026,   y_r = −x_w,   z_r = y_w − 0.5976
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dtplan {

/// The transform that maps simulator-world coordinates to root coordinates:
/// p_root = sim_world_to_root() · p_world (iCub_SIM's H_r2w).
[[nodiscard]] inline Eigen::Isometry3d sim_world_to_root() {
  Eigen::Isometry3d h = Eigen::Isometry3d::Identity();
  h.linear() << 0, 0, -1, -1, 0, 0, 0, 1, 0;
  h.translation() << -0.026, 0.0, -0.5976;
  return h;
}

/// The inverse: p_world = root_to_sim_world() · p_root (iCub_SIM's H_w2r).
[[nodiscard]] inline Eigen::Isometry3d root_to_sim_world() { return sim_world_to_root().inverse(Eigen::Isometry); }

/// A simulator-world point in root coordinates.
[[nodiscard]] inline Eigen::Vector3d sim_world_point_to_root(const Eigen::Vector3d& p) { return sim_world_to_root() * p; }

/// A root point in simulator-world coordinates.
[[nodiscard]] inline Eigen::Vector3d root_point_to_sim_world(const Eigen::Vector3d& p) { return root_to_sim_world() * p; }

}  // namespace dtplan
