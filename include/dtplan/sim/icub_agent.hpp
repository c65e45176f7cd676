#pragma once
/// \file
/// `icub_agent`: the paper's Agent Controller in simulation. A move's target (the centre of
/// the cell the policy's move asks for, in the simulator world frame) is sent to a Cartesian
/// controller: damped-least-squares inverse kinematics of the iCub arm, warm-started from the
/// current joint vector and respecting the joint limits, so the hand goes where the arm can
/// actually reach (the closest point it finds when the target is out of reach). Collisions
/// are decided on the whole arm: the signed distance (libccd, geometry's `min_distance`)
/// between the arm's shapes (upper arm and forearm capsules, palm box on the FK frames) and
/// the human forearm cylinder. This is where the simulation parts from the model, which
/// sees only the hand point on its grid: the model–reality gap.
///
/// Frames: the task lives in the iCub simulator's world frame (y up); the chain in the robot
/// root frame; `sim_world_to_root()` maps one to the other (facts/icub.md §2.3).
///
/// The torso: iKin blocks the three torso links at 0 by default, and with them blocked the
/// paper's workspace box is mostly out of the arm's reach (left arm v1, iKin's limits, IK with
/// 20 restarts from the simulator's home posture: 468 of the 588 cell centres missed by more
/// than 1 cm, median miss 7.7 cm, worst 23 cm at the box's far corner). The paper's system ran
/// the arm with the torso enabled; `make_icub_agent` builds that chain, which reaches every
/// cell centre within the IK tolerance (0.1 mm). iKin's extra shoulder constraints
/// (`icub_arm_constraints`) are not imposed: the simulator's home posture already violates them.
/// Complexity: one IK solve (≤ `ik.stop` iterations) per move, three distance queries per
/// distance.
#include <dtplan/geometry/arm_shapes.hpp>
#include <dtplan/geometry/min_distance.hpp>
#include <dtplan/geometry/shape.hpp>
#include <dtplan/kinematics/icub_arm.hpp>
#include <dtplan/kinematics/icub_frames.hpp>
#include <dtplan/kinematics/inverse_kinematics.hpp>
#include <dtplan/sim/agent_pose.hpp>

#include <array>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

namespace dtplan {

/// Options of `icub_agent`.
struct icub_agent_options {
  ik_options ik{.tolerance = 1e-4, .restarts = 0};  ///< one move: warm start from the current posture
  ik_options reset_ik{.tolerance = 1e-4, .restarts = 10};  ///< reaching the start from home
  icub_arm_geometry geometry{};
};

class icub_agent {
 public:
  /// `home` is the posture the arm starts from (rad); the iCub_SIM default arm posture when omitted.
  explicit icub_agent(icub_arm chain, icub_agent_options options = {})
      : icub_agent(std::move(chain), default_home(), options) {}
  icub_agent(icub_arm chain, const icub_arm::joint_vector& home, icub_agent_options options = {})
      : chain_(std::move(chain)), home_(chain_.clamp(home)), options_(options) {}

  [[nodiscard]] const icub_arm& chain() const noexcept { return chain_; }

  /// The iCub_SIM arm posture (0, 0, 0, −25, 20, 0, 50, 0, 0, 0)° (torso, shoulder, elbow, wrist).
  [[nodiscard]] static icub_arm::joint_vector default_home() {
    icub_arm::joint_vector q;
    q << 0, 0, 0, -25, 20, 0, 50, 0, 0, 0;
    return q * (std::numbers::pi / 180.0);
  }

  /// The arm reaching for `start` from home.
  [[nodiscard]] agent_pose reset(const point<3>& start) const { return solve(start, home_, options_.reset_ik); }
  /// The arm reaching for `target` from its current posture.
  [[nodiscard]] agent_pose move(const agent_pose& from, const point<3>& target) const {
    return solve(target, joints_of(from), options_.ik);
  }
  /// The arm as a polyline in the task's frame, for drawing: torso base, shoulder, elbow, wrist,
  /// hand (iKin frames 0, 5, 7, 8 and the end effector; the collision shapes span the same points).
  [[nodiscard]] std::vector<point<3>> skeleton(const agent_pose& pose) const {
    const auto f = forward_kinematics(chain_, joints_of(pose));
    std::vector<point<3>> out;
    const std::array<Eigen::Vector3d, 5> joints{f.frame[0].translation(), f.frame[5].translation(),
                                                f.frame[7].translation(), f.frame[8].translation(),
                                                f.end_effector.translation()};
    for (const Eigen::Vector3d& x : joints) {
      const Eigen::Vector3d w = root_point_to_sim_world(x);
      out.push_back({w.x(), w.y(), w.z()});
    }
    return out;
  }
  /// Signed distance between the arm's shapes and the human forearm (world frame), ≤ 0 in contact.
  [[nodiscard]] real human_distance(const agent_pose& pose, const cylinder& human) const {
    const auto arm = icub_arm_shapes(chain_, joints_of(pose), options_.geometry);
    const Eigen::Isometry3d w2r = sim_world_to_root();
    const std::array<shape, 1> other{cylinder{.a = w2r * human.a, .b = w2r * human.b, .radius = human.radius}};
    return min_distance(std::span<const shape>(arm), std::span<const shape>(other)).distance;
  }

 private:
  [[nodiscard]] icub_arm::joint_vector joints_of(const agent_pose& p) const {
    if (p.joints.size() != static_cast<std::size_t>(icub_arm::joint_vector::RowsAtCompileTime)) return home_;
    icub_arm::joint_vector q;
    for (int i = 0; i < q.size(); ++i) q[i] = p.joints[static_cast<std::size_t>(i)];
    return q;
  }
  [[nodiscard]] agent_pose solve(const point<3>& target, const icub_arm::joint_vector& q0, const ik_options& o) const {
    const Eigen::Vector3d x = sim_world_point_to_root({target[0], target[1], target[2]});
    const auto r = inverse_kinematics(chain_, x, q0, o);
    const Eigen::Vector3d w = root_point_to_sim_world(r.position);
    agent_pose p{.hand = {w.x(), w.y(), w.z()}, .joints = {}, .reach_error = r.error};
    p.joints.assign(r.q.data(), r.q.data() + r.q.size());
    return p;
  }

  icub_arm chain_;
  icub_arm::joint_vector home_;
  icub_agent_options options_;
};

/// The agent of the paper's simulated experiment: the iCub arm (`side`, hardware `version`) with
/// the torso free, iKin's joint limits, starting from the iCub_SIM home posture.
[[nodiscard]] inline icub_agent make_icub_agent(arm_side side = arm_side::left, double version = 1.0,
                                                icub_agent_options options = {}) {
  return icub_agent(make_icub_arm({.side = side, .version = version, .free_torso = true}), options);
}

}  // namespace dtplan
