#pragma once
/// \file
/// Linear inequality constraints on a joint vector, lower ≤ A·q ≤ upper, and the iCub
/// arm's shoulder and elbow constraints that iKin's Cartesian solver imposes
/// (`iCubAdditionalArmConstraints`, iKinIpOpt.cpp; facts icub.md §1.7).
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace dtplan {

/// Rows lower_k ≤ a_k · q ≤ upper_k (±infinity for a one-sided row). Angles in rad.
struct linear_joint_constraints {
  Eigen::MatrixXd a;        ///< k × N
  Eigen::VectorXd lower;    ///< k
  Eigen::VectorXd upper;    ///< k
  std::vector<std::string> names;  ///< one per row, for messages

  [[nodiscard]] std::size_t size() const noexcept { return static_cast<std::size_t>(a.rows()); }

  /// Sum over the rows of how far A·q lies outside [lower, upper] (0 when feasible).
  /// Throws `error` when q has the wrong size.
  [[nodiscard]] real violation(const Eigen::VectorXd& q) const {
    if (q.size() != a.cols())
      throw error({.message = "joint vector size does not match the constraints",
                   .expected = std::to_string(a.cols()) + " joints", .found = std::to_string(q.size())});
    const Eigen::VectorXd v = a * q;
    real total = 0;
    for (Eigen::Index k = 0; k < v.size(); ++k) total += std::max({0.0, lower[k] - v[k], v[k] - upper[k]});
    return total;
  }
  [[nodiscard]] bool satisfied(const Eigen::VectorXd& q, real tolerance = 1e-12) const {
    return violation(q) <= tolerance;
  }
  /// Names of the violated rows.
  [[nodiscard]] std::vector<std::string> violated(const Eigen::VectorXd& q, real tolerance = 1e-12) const {
    std::vector<std::string> out;
    const Eigen::VectorXd v = a * q;
    for (Eigen::Index k = 0; k < v.size(); ++k)
      if (v[k] < lower[k] - tolerance || v[k] > upper[k] + tolerance) out.push_back(names[static_cast<std::size_t>(k)]);
    return out;
  }
};

/// The shoulder (tendon, torso clearance, maximum abduction) and elbow/prosup constraints
/// of iKin's arm solver for the 10-joint iCub arm chain. The three tendon rows apply to
/// hardware below 3.0 only.
[[nodiscard]] inline linear_joint_constraints icub_arm_constraints(double version = 1.0) {
  constexpr real deg = std::numbers::pi / 180, inf = std::numeric_limits<real>::infinity();
  constexpr int sp = 3, sr = 4, sy = 5, el = 6, ps = 7;  // chain indices
  struct row {
    std::vector<std::pair<int, real>> coeffs;
    real lo, hi;
    const char* name;
  };
  const real c = 1.71;
  const real ms = (23.0 - 28.0) / (80.0 - (-37.0)), ns = (28.0 - ms * -37.0) * deg;
  const real me = (40.0 - 90.0) / (105.0 - 85.0), ne = (90.0 - me * 85.0) * deg;
  std::vector<row> rows;
  if (version < 3.0) {
    rows.push_back({{{sp, c}, {sr, -c}}, -347 * deg, inf, "shoulder tendon 1"});
    rows.push_back({{{sp, c}, {sr, -c}, {sy, -c}}, -366.57 * deg, 112.42 * deg, "shoulder tendon 2"});
    rows.push_back({{{sr, 1}, {sy, 1}}, -66.6 * deg, 213.3 * deg, "shoulder tendon 3"});
  }
  rows.push_back({{{sr, 1}, {sy, -ms}}, ns, inf, "upper arm clear of the torso"});
  rows.push_back({{{sr, 1}}, -inf, 100 * deg, "shoulder maximum abduction"});
  rows.push_back({{{el, -me}, {ps, 1}}, -inf, ne, "forearm clear of the upper arm (1)"});
  rows.push_back({{{el, me}, {ps, 1}}, -ne, inf, "forearm clear of the upper arm (2)"});
  linear_joint_constraints out;
  out.a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), 10);
  out.lower.resize(static_cast<Eigen::Index>(rows.size()));
  out.upper.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    for (auto [j, v] : rows[k].coeffs) out.a(i, j) = v;
    out.lower[i] = rows[k].lo;
    out.upper[i] = rows[k].hi;
    out.names.emplace_back(rows[k].name);
  }
  return out;
}

}  // namespace dtplan
