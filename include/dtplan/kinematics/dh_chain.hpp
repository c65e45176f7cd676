#pragma once
/// \file
/// `dh_chain<N>`: a serial chain of N revolute links in standard (distal)
/// Denavit–Hartenberg form, as iKin writes it.
///
/// Link i maps frame i to frame i+1 with θ = q_i + offset_i:
///
///     L_i = Rz(θ) · Tz(d) · Tx(a) · Rx(α)
///
/// and the chain is H = H0 · L_0 · … · L_{N−1} · HN. Joint i turns about the z axis
/// of frame i (frame 0 is H0). The chain is a description: it does not change while
/// an algorithm runs (forward kinematics, Jacobian and IK are free functions over it).
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <numbers>
#include <string>
#include <type_traits>

namespace dtplan {

/// One revolute DH link. Lengths in m, angles in rad.
struct dh_link {
  real a = 0.0;       ///< link length (along x of frame i+1)
  real d = 0.0;       ///< link offset (along z of frame i)
  real alpha = 0.0;   ///< twist about x of frame i+1
  real offset = 0.0;  ///< added to the joint angle: θ = q + offset
  real min = -std::numbers::pi;   ///< lower joint limit (of q, not θ)
  real max = std::numbers::pi;    ///< upper joint limit
};

/// A chain of N revolute DH links with base and end-effector transforms, joint limits
/// and a set of blocked joints.
///
/// Blocking follows iKin: a blocked joint keeps its blocked value and is not a degree
/// of freedom of the Jacobian-based solvers. Forward kinematics uses every entry of the
/// joint vector it is given; `clamp_to_blocked` writes the blocked values into one.
///
/// \tparam N number of links, fixed at compile time so that frames and Jacobians are
///           fixed-size (no allocation in forward kinematics).
template <std::size_t N>
class dh_chain {
  static_assert(N >= 1, "a dh_chain needs at least one link");

 public:
  static constexpr std::size_t num_links = N;
  using joint_vector = Eigen::Matrix<real, static_cast<int>(N), 1>;

  /// N links with all parameters zero (identity transforms).
  dh_chain() : dh_chain(std::array<dh_link, N>{}) {}

  /// Throws `error` when a limit is inverted or a parameter is not finite.
  explicit dh_chain(const std::array<dh_link, N>& links, const Eigen::Isometry3d& h0 = Eigen::Isometry3d::Identity(),
                    const Eigen::Isometry3d& hn = Eigen::Isometry3d::Identity())
      : links_(links), h0_(h0), hn_(hn) {
    for (std::size_t i = 0; i < N; ++i) {
      const auto& l = links_[i];
      if (!(std::isfinite(l.a) && std::isfinite(l.d) && std::isfinite(l.alpha) && std::isfinite(l.offset)))
        throw error({.message = "DH link " + std::to_string(i) + " has a non-finite parameter",
                     .expected = "finite a, d, alpha, offset"});
      if (!(l.min <= l.max))
        throw error({.message = "DH link " + std::to_string(i) + " has inverted joint limits",
                     .expected = "min <= max", .found = "[" + std::to_string(l.min) + ", " + std::to_string(l.max) + "]"});
      cos_alpha_[i] = std::cos(l.alpha);
      sin_alpha_[i] = std::sin(l.alpha);
    }
  }

  [[nodiscard]] const std::array<dh_link, N>& links() const noexcept { return links_; }
  [[nodiscard]] const dh_link& link(std::size_t i) const { return links_.at(i); }
  [[nodiscard]] const Eigen::Isometry3d& h0() const noexcept { return h0_; }
  [[nodiscard]] const Eigen::Isometry3d& hn() const noexcept { return hn_; }
  [[nodiscard]] real cos_alpha(std::size_t i) const noexcept { return cos_alpha_[i]; }
  [[nodiscard]] real sin_alpha(std::size_t i) const noexcept { return sin_alpha_[i]; }

  /// Replaces the joint limits of link i (rad). Throws when min > max.
  void set_limits(std::size_t i, real min, real max) {
    check_index(i);
    if (!(min <= max))
      throw error({.message = "inverted joint limits for link " + std::to_string(i), .expected = "min <= max",
                   .found = "[" + std::to_string(min) + ", " + std::to_string(max) + "]"});
    links_[i].min = min;
    links_[i].max = max;
    if (blocked_[i]) blocked_value_[i] = std::clamp(blocked_value_[i], min, max);
  }

  /// Fixes link i at `value` (clamped to its limits, as iKin's setAng does).
  void block(std::size_t i, real value = 0.0) {
    check_index(i);
    blocked_[i] = true;
    blocked_value_[i] = std::clamp(value, links_[i].min, links_[i].max);
  }
  /// Makes link i a degree of freedom again.
  void release(std::size_t i) {
    check_index(i);
    blocked_[i] = false;
  }
  [[nodiscard]] bool is_blocked(std::size_t i) const { return blocked_.at(i); }
  [[nodiscard]] real blocked_value(std::size_t i) const { return blocked_value_.at(i); }

  /// Number of free (unblocked) links.
  [[nodiscard]] std::size_t num_free() const noexcept {
    std::size_t n = 0;
    for (bool b : blocked_) n += !b;
    return n;
  }

  [[nodiscard]] joint_vector lower() const {
    joint_vector v;
    for (std::size_t i = 0; i < N; ++i) v[static_cast<int>(i)] = links_[i].min;
    return v;
  }
  [[nodiscard]] joint_vector upper() const {
    joint_vector v;
    for (std::size_t i = 0; i < N; ++i) v[static_cast<int>(i)] = links_[i].max;
    return v;
  }

  /// True when every joint of q is within its limits (with a tolerance in rad).
  [[nodiscard]] bool within_limits(const joint_vector& q, real tolerance = 0.0) const {
    for (std::size_t i = 0; i < N; ++i) {
      const real v = q[static_cast<int>(i)];
      if (!(v >= links_[i].min - tolerance && v <= links_[i].max + tolerance)) return false;
    }
    return true;
  }

  /// q clamped to the joint limits, with blocked joints at their blocked values.
  [[nodiscard]] joint_vector clamp(joint_vector q) const {
    for (std::size_t i = 0; i < N; ++i) {
      const int k = static_cast<int>(i);
      q[k] = blocked_[i] ? blocked_value_[i] : std::clamp(q[k], links_[i].min, links_[i].max);
    }
    return q;
  }

  /// The transform of link i at joint angle q_i (frame i to frame i+1).
  [[nodiscard]] Eigen::Isometry3d link_transform(std::size_t i, real qi) const {
    check_index(i);
    const real th = qi + links_[i].offset, ct = std::cos(th), st = std::sin(th);
    const real ca = cos_alpha_[i], sa = sin_alpha_[i];
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
    t.translation() << links_[i].a * ct, links_[i].a * st, links_[i].d;
    return t;
  }

 private:
  void check_index(std::size_t i) const {
    if (i >= N)
      throw error({.message = "link index out of range", .expected = "an index below " + std::to_string(N),
                   .found = std::to_string(i)});
  }

  std::array<dh_link, N> links_{};
  Eigen::Isometry3d h0_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d hn_ = Eigen::Isometry3d::Identity();
  std::array<real, N> cos_alpha_{};
  std::array<real, N> sin_alpha_{};
  std::array<bool, N> blocked_{};
  std::array<real, N> blocked_value_{};
};

/// A `dh_chain<N>` for some N: what `cartesian_controller` and the arm shapes accept.
template <class C>
concept SerialChain = requires { C::num_links; } && std::same_as<std::remove_cv_t<C>, dh_chain<C::num_links>>;

}  // namespace dtplan
