// dtplan arm: forward and inverse kinematics of the iCub arm (iKin's chain, no simulator).
//
//   dtplan arm fk --side right|left --version V --q "q0 ... q9" [--limits ikin|simulator] [--json]
//   dtplan arm ik --side right|left --version V --target "x y z" [--free-torso] [--from "q0 ... q9"]
//                 [--limits ikin|simulator] [--tolerance M] [--json]
//
// Joint angles are in degrees in chain order: torso pitch, roll, yaw (for v >= 3: roll,
// pitch, yaw), then shoulder pitch, roll, yaw, elbow, wrist prosup, pitch, yaw. Positions
// are in metres in the robot root frame (x backward, y right, z up). fk prints the hand
// position and its axis-angle orientation (ax, ay, az, theta in rad); ik prints the joint
// vector, the reached position, the error and whether it converged. ik starts from the
// iCub_SIM home posture (arm -25 20 0 50 0 0 0, torso 0) with 20 random restarts.
// Exit status: 0 ok (ik: converged), 1 ik did not reach the target (the closest point is
// printed), 2 bad input.
#include "command.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/kinematics.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_arm {

using namespace dtplan;
constexpr double deg = std::numbers::pi / 180;

struct arm_request {
  std::string side = "right";
  std::string version = "1";
  std::string limits = "ikin";
  std::string q;
  std::string from;
  std::string target;
  double tolerance = 1e-5;
  bool free_torso = false;
  bool json = false;
};

std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& option) {
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(x))
      throw error({.message = "invalid number in " + option, .expected = "a finite number", .found = "'" + token + "'"});
    v.push_back(x);
  }
  if (v.size() != count)
    throw error({.message = "wrong number of values in " + option, .expected = std::to_string(count) + " numbers",
                 .found = std::to_string(v.size()),
                 .hint = count == 10 ? "give the 10 chain joints in degrees: torso pitch roll yaw, then the 7 arm joints"
                                     : "give x y z in metres, robot root frame"});
  return v;
}

icub_arm make_arm(const arm_request& r) {
  icub_arm_options o;
  if (r.side == "right") o.side = arm_side::right;
  else if (r.side == "left") o.side = arm_side::left;
  else throw error({.message = "invalid --side", .expected = "right or left", .found = "'" + r.side + "'"});
  o.version = parse_icub_version(r.version);
  if (r.limits == "ikin") o.limits = icub_limits::ikin;
  else if (r.limits == "simulator" || r.limits == "sim") o.limits = icub_limits::simulator;
  else throw error({.message = "invalid --limits", .expected = "ikin or simulator", .found = "'" + r.limits + "'"});
  o.free_torso = r.free_torso;
  return make_icub_arm(o);
}

icub_arm::joint_vector to_radians(const std::vector<double>& v) {
  icub_arm::joint_vector q;
  for (int i = 0; i < 10; ++i) q[i] = v[static_cast<std::size_t>(i)] * deg;
  return q;
}

std::vector<double> to_degrees(const icub_arm::joint_vector& q) {
  std::vector<double> v(10);
  for (int i = 0; i < 10; ++i) v[static_cast<std::size_t>(i)] = q[i] / deg;
  return v;
}

int run_fk(const arm_request& r) {
  const auto chain = make_arm(r);
  const auto q = to_radians(parse_numbers(r.q, 10, "--q"));
  const auto pose = pose_vector(end_effector_pose(chain, q));
  std::vector<std::string> outside;
  const auto names = icub_arm_joint_names(parse_icub_version(r.version));
  for (std::size_t i = 0; i < 10; ++i) {
    const auto& l = chain.link(i);
    const double qi = q[static_cast<int>(i)];
    if (qi < l.min - 1e-12 || qi > l.max + 1e-12) outside.emplace_back(names[i]);
  }
  if (r.json) {
    nlohmann::json j;
    j["position"] = {pose[0], pose[1], pose[2]};
    j["axis_angle"] = {pose[3], pose[4], pose[5], pose[6]};
    j["within_limits"] = outside.empty();
    j["outside_limits"] = outside;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("position    %.6f %.6f %.6f  (m, root frame)\n", pose[0], pose[1], pose[2]);
    std::printf("axis-angle  %.6f %.6f %.6f %.6f  (unit axis, rad)\n", pose[3], pose[4], pose[5], pose[6]);
    for (const auto& n : outside) std::printf("note: %s is outside its %s limits\n", n.c_str(), r.limits.c_str());
  }
  return cli::ok;
}

int run_ik(const arm_request& r) {
  const auto chain = make_arm(r);
  const auto t = parse_numbers(r.target, 3, "--target");
  if (!(r.tolerance > 0.0))
    throw error({.message = "invalid --tolerance", .expected = "a positive distance in m", .found = std::to_string(r.tolerance)});
  icub_arm::joint_vector q0;
  if (r.from.empty()) {
    q0 << 0, 0, 0, -25, 20, 0, 50, 0, 0, 0;
    q0 *= deg;
  } else {
    q0 = to_radians(parse_numbers(r.from, 10, "--from"));
  }
  const auto res = inverse_kinematics(chain, Eigen::Vector3d(t[0], t[1], t[2]), q0,
                                      {.tolerance = r.tolerance, .restarts = 20});
  const auto qd = to_degrees(res.q);
  if (r.json) {
    nlohmann::json j;
    j["q"] = qd;
    j["position"] = {res.position.x(), res.position.y(), res.position.z()};
    j["error"] = res.error;
    j["converged"] = res.converged();
    j["status"] = std::string(to_string(res.status));
    j["iterations"] = res.iterations;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("q           ");
    for (double x : qd) std::printf(" %.4f", x);
    std::printf("  (deg)\nposition    %.6f %.6f %.6f  (m, root frame)\n", res.position.x(), res.position.y(),
                res.position.z());
    std::printf("error       %.3g m\nconverged   %s (%s after %zu iterations)\n", res.error,
                res.converged() ? "yes" : "no", std::string(to_string(res.status)).c_str(), res.iterations);
    if (!res.converged()) std::printf("the target is out of reach: the closest point found is printed\n");
  }
  return res.converged() ? cli::ok : cli::property_violated;
}

const bool registered = dtplan::cli::register_command(
    {.name = "arm", .order = 60, .description = "Forward and inverse kinematics of the iCub arm (iKin's DH chain)",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<arm_request>();
       CLI::App* arm = app.add_subcommand("arm", "Forward and inverse kinematics of the iCub arm (iKin's DH chain)");
       arm->require_subcommand(1);
       auto common = [req](CLI::App* c) {
         c->add_option("--side", req->side, "right (default) or left");
         c->add_option("--version", req->version, "hardware version: 1 (default, iKin's), 1.7, 2.5, 3");
         c->add_option("--limits", req->limits, "joint limits: ikin (default) or simulator");
         c->add_flag("--json", req->json, "print JSON");
       };
       CLI::App* fk = arm->add_subcommand("fk", "Hand pose from the 10 chain joint angles (deg)");
       common(fk);
       fk->add_option("--q", req->q, "10 joint angles in degrees, chain order (torso pitch roll yaw, 7 arm joints)")
           ->required();
       fk->callback([req] { dtplan::cli::set_exit_status(run_fk(*req)); });
       CLI::App* ik = arm->add_subcommand("ik", "Joint angles that put the hand at a point (m, root frame)");
       common(ik);
       ik->add_option("--target", req->target, "x y z in metres, robot root frame")->required();
       ik->add_flag("--free-torso", req->free_torso, "let the three torso joints move (iKin blocks them)");
       ik->add_option("--from", req->from, "start joint vector in degrees (default: the iCub_SIM home posture)");
       ik->add_option("--tolerance", req->tolerance, "position error at which IK has converged (m, default 1e-5)");
       ik->callback([req] { dtplan::cli::set_exit_status(run_ik(*req)); });
     }});

}  // namespace cmd_arm
}  // namespace
