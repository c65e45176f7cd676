#pragma once
/// \file
/// The iCub arm as iKin publishes it (`iCub::iKin::iCubArm`): 3 torso links and 7 arm
/// links, right or left, hardware versions 1, 1.7, 2.x and 3.
///
/// Facts and their sources: shared/facts/icub.md §1 (DH tables from icub-main
/// src/libraries/iKin/src/iKinFwd.cpp, class iCubArm). Chain order: links 0–2 are the
/// torso (for versions below 3 in reversed motor order: pitch, roll, yaw), links 3–9
/// the arm joints shoulder pitch, roll, yaw, elbow, wrist prosup, pitch, yaw. The
/// end effector is the palm frame (HN = I). Everything is in the robot root frame
/// (x backward, y right, z up).
///
/// **Default: version 1.0, right arm, iKin's limits, torso blocked at 0** — exactly
/// `iCubArm()` (and the arm iCub_SIM builds); v2.5 is the current robot's version.
#include <dtplan/core/error.hpp>
#include <dtplan/kinematics/dh_chain.hpp>

#include <array>
#include <numbers>
#include <string>
#include <string_view>

namespace dtplan {

/// The iCub arm chain: 10 DH links.
using icub_arm = dh_chain<10>;

enum class arm_side { right, left };

/// Which joint limits the chain carries.
enum class icub_limits {
  ikin,       ///< iKin's defaults (iKinFwd.cpp), the limits of `iCubArm` before it connects to a robot
  simulator,  ///< the iCub_SIM configuration (Sim_right_arm.ini, Sim_torso.ini), which the controller reads at run time
};

/// Options of `make_icub_arm`.
struct icub_arm_options {
  arm_side side = arm_side::right;
  double version = 1.0;  ///< hardware version as iKin parses it: < 1.7, < 2.0, < 3.0 and >= 3.0 select the tables
  icub_limits limits = icub_limits::ikin;
  bool free_torso = false;  ///< iKin blocks the three torso links at 0; true makes them degrees of freedom
};

/// Names of the 10 joints in chain order, for the given version.
[[nodiscard]] inline std::array<std::string_view, 10> icub_arm_joint_names(double version = 1.0) {
  // v3 swaps roll and pitch in the chain: inferred from demoRedBall (facts §1.4), not verified.
  if (version >= 3.0)
    return {"torso_roll", "torso_pitch", "torso_yaw", "shoulder_pitch", "shoulder_roll",
            "shoulder_yaw", "elbow", "wrist_prosup", "wrist_pitch", "wrist_yaw"};
  return {"torso_pitch", "torso_roll", "torso_yaw", "shoulder_pitch", "shoulder_roll",
          "shoulder_yaw", "elbow", "wrist_prosup", "wrist_pitch", "wrist_yaw"};
}

/// The iCub arm chain (see the file comment for the defaults). Throws `error` for a
/// version below 1 or not finite.
[[nodiscard]] inline icub_arm make_icub_arm(const icub_arm_options& o = {}) {
  if (!(o.version >= 1.0) || !(o.version < 100.0))
    throw error({.message = "unknown iCub arm version", .expected = "a version >= 1.0 (1, 1.7, 2.5, 3, ...)",
                 .found = std::to_string(o.version)});
  constexpr real pi = std::numbers::pi, h = pi / 2, deg = pi / 180;
  const bool right = o.side == arm_side::right;
  const double v = o.version;
  // {a, d, alpha, offset, min, max}, limits in degrees until converted below.
  std::array<dh_link, 10> l{};
  if (v < 3.0) {
    const real d7 = v < 1.7 ? 0.1373 : 0.1413;
    const real d9 = v < 2.0 ? 0.016 : 0.02598;
    if (right) {
      l = {{{0.032, 0.0, h, 0.0, -22, 84},
            {0.0, -0.0055, h, -h, -39, 39},
            {-0.0233647, -0.1433, h, -105 * deg, -59, 59},
            {0.0, -0.10774, h, -h, -95.5, 5},
            {0.0, 0.0, -h, -h, 0, 160.8},
            {-0.015, -0.15228, -h, -105 * deg, -37, 100},
            {0.015, 0.0, h, 0.0, 5.5, 106},
            {0.0, -d7, h, -h, -50, 50},
            {0.0, 0.0, h, h, -65, 10},
            {0.0625, d9, 0.0, pi, -25, 25}}};
    } else {
      l = {{{0.032, 0.0, h, 0.0, -22, 84},
            {0.0, -0.0055, h, -h, -39, 39},
            {0.0233647, -0.1433, -h, 105 * deg, -59, 59},
            {0.0, 0.10774, -h, h, -95.5, 5},
            {0.0, 0.0, h, -h, 0, 160.8},
            {0.015, 0.15228, -h, 75 * deg, -37, 100},
            {-0.015, 0.0, h, 0.0, 5.5, 106},
            {0.0, d7, h, -h, -50, 50},
            {0.0, 0.0, h, h, -65, 10},
            {0.0625, -d9, 0.0, 0.0, -25, 25}}};
    }
  } else if (right) {
    l = {{{0.0725, 0.0, -h, 0.0, -20, 20},
          {0.0, 0.0, h, -h, -15, 40},
          {-0.0304112, -0.161133, 75.489181 * deg, 165 * deg, -40, 40},
          {0.0, -0.163978, h, -h, -90, 2},
          {0.0, 0.0, -h, -104.5 * deg, -5, 140},
          {-0.01065, -0.2005, -h, -105 * deg, -45, 80},
          {0.0146593, 0.00308819, h, 0.0, -5, 110},
          {-0.0020075, -0.1628, h, -h, -60, 60},
          {0.0, 0.0, h, h, -70, 25},
          {0.0625, 0.016, 0.0, pi, -15, 35}}};
  } else {
    l = {{{0.0725, 0.0, -h, 0.0, -20, 20},
          {0.0, 0.0, h, -h, -15, 40},
          {0.0304112, -0.161133, -104.510819 * deg, 15 * deg, -40, 40},
          {0.0, 0.163978, h, -h, -90, 2},
          {0.0, 0.0, h, 75.5 * deg, -5, 140},
          {0.01065, 0.2005, -h, 75 * deg, -45, 80},
          {-0.0146593, -0.00308819, h, 0.0, -5, 110},
          {0.0020075, 0.1628, h, -h, -60, 60},
          {0.0, 0.0, h, h, -70, 25},
          {0.0625, -0.016, 0.0, 0.0, -15, 35}}};
  }
  if (o.limits == icub_limits::simulator) {
    // iCub_SIM arm axes 0–6 (Sim_right_arm.ini; the left file has the same values) and
    // torso motor axes yaw, roll, pitch (Sim_torso.ini), put in chain order. iCub_SIM
    // only simulates v1; for other versions these are applied to the same joints.
    constexpr real arm[7][2] = {{-95, 10}, {0, 160.8}, {-37, 80}, {15.5, 106}, {-90, 90}, {-90, 0}, {-20, 40}};
    constexpr real yaw[2] = {-50, 50}, roll[2] = {-30, 30}, pitch[2] = {-10, 70};
    const real* torso[3] = {pitch, roll, yaw};
    if (v >= 3.0) torso[0] = roll, torso[1] = pitch;
    for (int i = 0; i < 3; ++i) l[i].min = torso[i][0], l[i].max = torso[i][1];
    for (int i = 0; i < 7; ++i) l[3 + i].min = arm[i][0], l[3 + i].max = arm[i][1];
  }
  for (auto& link : l) {
    link.min *= deg;
    link.max *= deg;
  }
  Eigen::Isometry3d h0 = Eigen::Isometry3d::Identity();
  if (v < 3.0)
    h0.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  else
    h0.linear() << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  icub_arm chain(l, h0);
  if (!o.free_torso)
    for (std::size_t i = 0; i < 3; ++i) chain.block(i, 0.0);
  return chain;
}

/// Parses "1", "1.7", "v2.5", "3" into a version number; throws `error` naming the text.
[[nodiscard]] inline double parse_icub_version(std::string_view text) {
  std::string s(text);
  if (!s.empty() && (s[0] == 'v' || s[0] == 'V')) s.erase(0, 1);
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !(v >= 1.0))
    throw error({.message = "invalid iCub arm version", .expected = "1, 1.7, 2, 2.5, 3 (optionally with a leading v)",
                 .found = "'" + std::string(text) + "'"});
  return v;
}

}  // namespace dtplan
