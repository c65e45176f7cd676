#pragma once
/// \file
/// The iCub arm as collision shapes placed on its forward-kinematics frames: upper arm
/// and forearm as capsules with iCub_SIM's radii, the palm as a box.
///
/// Frames (`chain_frames<10>` of `make_icub_arm`; frame[i+1] is after link i): iCub_SIM
/// spans the upper arm between iKin frames 4 and 6 and the forearm between frames 5 and
/// 7 (facts icub.md §5), i.e. `frame[5]`→`frame[7]` and `frame[6]`→`frame[8]` here
/// (shoulder → elbow, elbow → wrist). The palm box is centred on the end effector (the
/// palm centre). Its thickness 0.022 m is along the hand z axis (the palm normal) and
/// 0.069 × 0.065 m along hand x (the fingers) and y: iCub_SIM gives the sizes, the
/// assignment of the two long sides to x and y is dtplan's choice.
///
/// Geometry includes kinematics (never the reverse): shapes are placed on FK frames.
#include <dtplan/geometry/shape.hpp>
#include <dtplan/kinematics/dh_chain.hpp>
#include <dtplan/kinematics/forward_kinematics.hpp>

#include <array>

namespace dtplan {

/// Sizes of the robot arm shapes (m); the defaults are iCub_SIM's.
struct icub_arm_geometry {
  real upper_arm_radius = 0.026;
  real forearm_radius = 0.02;
  vec3 palm_size{0.069, 0.065, 0.022};  ///< along hand x, y, z
};

/// Upper arm, forearm, palm (in that order) in the root frame.
[[nodiscard]] inline std::array<shape, 3> icub_arm_shapes(const chain_frames<10>& f, const icub_arm_geometry& g = {}) {
  const vec3 shoulder = f.frame[5].translation(), elbow_upper = f.frame[7].translation();
  const vec3 elbow_fore = f.frame[6].translation(), wrist = f.frame[8].translation();
  return {capsule{shoulder, elbow_upper, g.upper_arm_radius}, capsule{elbow_fore, wrist, g.forearm_radius},
          oriented_box{f.end_effector.translation(), f.end_effector.linear(), 0.5 * g.palm_size}};
}

/// The arm shapes at joint vector q (rad) of an iCub arm chain.
[[nodiscard]] inline std::array<shape, 3> icub_arm_shapes(const dh_chain<10>& chain, const dh_chain<10>::joint_vector& q,
                                                          const icub_arm_geometry& g = {}) {
  return icub_arm_shapes(forward_kinematics(chain, q), g);
}

}  // namespace dtplan
