#pragma once
/// \file
/// The geometric Jacobian of a `dh_chain<N>`: rows (v; ω) in the root frame, one column per link.
#include <dtplan/kinematics/dh_chain.hpp>
#include <dtplan/kinematics/forward_kinematics.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace dtplan {

/// 6 × N geometric Jacobian: linear velocity rows 0–2, angular velocity rows 3–5.
template <std::size_t N>
using jacobian_matrix = Eigen::Matrix<real, 6, static_cast<int>(N)>;

/// The Jacobian of the point and orientation of frame k (0 ≤ k ≤ N; k = N means the
/// end effector, including HN) from precomputed frames. Column i is (z_i × (p − p_i); z_i)
/// for links i < k that move frame k, and zero for the others. Blocked links keep their
/// column: the solvers drop it.
/// Complexity: O(k). Throws `error` when k > N.
template <std::size_t N>
[[nodiscard]] jacobian_matrix<N> geometric_jacobian(const chain_frames<N>& frames, std::size_t k = N) {
  if (k > N)
    throw error({.message = "frame index out of range", .expected = "a frame index in [0, " + std::to_string(N) + "]",
                 .found = std::to_string(k)});
  jacobian_matrix<N> j = jacobian_matrix<N>::Zero();
  const Eigen::Vector3d p = k == N ? Eigen::Vector3d(frames.end_effector.translation())
                                   : Eigen::Vector3d(frames.frame[k].translation());
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector3d z = frames.frame[i].linear().col(2);
    const Eigen::Vector3d o = frames.frame[i].translation();
    j.template block<3, 1>(0, static_cast<int>(i)) = z.cross(p - o);
    j.template block<3, 1>(3, static_cast<int>(i)) = z;
  }
  return j;
}

/// The end-effector Jacobian at q.
template <std::size_t N>
[[nodiscard]] jacobian_matrix<N> geometric_jacobian(const dh_chain<N>& chain, const typename dh_chain<N>::joint_vector& q) {
  return geometric_jacobian(forward_kinematics(chain, q), N);
}

}  // namespace dtplan
