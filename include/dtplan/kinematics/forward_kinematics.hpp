#pragma once
/// \file
/// Forward kinematics of a `dh_chain<N>`: the pose of every frame.
#include <dtplan/kinematics/dh_chain.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstddef>

namespace dtplan {

/// The frames of a chain at one joint vector, in the chain's root frame.
///
/// `frame[0]` is H0; `frame[i + 1]` = H0 · L_0 · … · L_i is the frame after link i
/// (iKin's `getH(i, true)` without HN); `end_effector` = `frame[N]` · HN.
/// Joint i turns about the z axis of `frame[i]`.
template <std::size_t N>
struct chain_frames {
  std::array<Eigen::Isometry3d, N + 1> frame;
  Eigen::Isometry3d end_effector;
};

/// Every frame of `chain` at joint vector q (rad; every entry is used, blocked or not).
/// Complexity: N link products, two sin/cos pairs each; no allocation.
template <std::size_t N>
[[nodiscard]] chain_frames<N> forward_kinematics(const dh_chain<N>& chain, const typename dh_chain<N>::joint_vector& q) {
  chain_frames<N> out;
  Eigen::Matrix3d r = chain.h0().linear();
  Eigen::Vector3d p = chain.h0().translation();
  out.frame[0] = chain.h0();
  for (std::size_t i = 0; i < N; ++i) {
    const auto& l = chain.links()[i];
    const real th = q[static_cast<int>(i)] + l.offset, ct = std::cos(th), st = std::sin(th);
    const real ca = chain.cos_alpha(i), sa = chain.sin_alpha(i);
    Eigen::Matrix3d rl;
    rl << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
    p += r * Eigen::Vector3d(l.a * ct, l.a * st, l.d);
    r = r * rl;
    auto& f = out.frame[i + 1];
    f.linear() = r;
    f.translation() = p;
    f.makeAffine();
  }
  out.end_effector = out.frame[N] * chain.hn();
  return out;
}

/// The end-effector pose only.
template <std::size_t N>
[[nodiscard]] Eigen::Isometry3d end_effector_pose(const dh_chain<N>& chain, const typename dh_chain<N>::joint_vector& q) {
  return forward_kinematics(chain, q).end_effector;
}

/// Position and axis-angle orientation (ax, ay, az, θ) of a pose, as iKin's `EndEffPose()`.
[[nodiscard]] inline Eigen::Matrix<real, 7, 1> pose_vector(const Eigen::Isometry3d& h) {
  const Eigen::AngleAxisd aa(h.linear());
  Eigen::Matrix<real, 7, 1> v;
  v << h.translation(), aa.axis(), aa.angle();
  return v;
}

}  // namespace dtplan
