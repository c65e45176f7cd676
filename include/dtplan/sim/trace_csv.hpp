#pragma once
/// \file
/// `write_trace_csv`: simulated steps as CSV, one row per step, for plotting.
///
/// Columns: episode, step, time (s), ball_x/y/z, hand_x/y/z, elbow_x/y/z (m, the task's
/// frame), q0..q{n−1} (rad, the agent's joints; none for a point agent), arm0_x/y/z ..
/// arm{k−1}_x/y/z (m, an articulated agent's skeleton from base to hand; none for a point agent), state, action
/// (name when `action_name` is given), grasp (0/1), human_distance (m, signed; "inf" without
/// a human), reach_error (m).
#include <dtplan/sim/policy_simulator.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <ostream>
#include <span>
#include <string>

namespace dtplan {

inline void write_trace_csv(std::ostream& out, std::span<const trace_row> rows,
                            const std::function<std::string(action_index)>& action_name = {}) {
  const std::size_t joints = rows.empty() ? 0 : rows.front().joints.size();
  out << "episode,step,time,ball_x,ball_y,ball_z,hand_x,hand_y,hand_z,elbow_x,elbow_y,elbow_z";
  for (std::size_t j = 0; j < joints; ++j) out << ",q" << j;
  const std::size_t arm_points = rows.empty() ? 0 : rows.front().skeleton.size();
  for (std::size_t k = 0; k < arm_points; ++k) out << ",arm" << k << "_x,arm" << k << "_y,arm" << k << "_z";
  out << ",state,action,grasp,human_distance,reach_error\n";
  const auto number = [&](real x) -> std::ostream& {
    if (std::isnan(x)) return out << "nan";
    if (std::isinf(x)) return out << (x > 0 ? "inf" : "-inf");
    return out << x;
  };
  const auto prec = out.precision(9);
  for (const trace_row& r : rows) {
    out << r.episode << ',' << r.step << ',';
    number(r.time);
    for (const auto* p : {&r.ball, &r.hand, &r.elbow})
      for (std::size_t i = 0; i < 3; ++i) {
        out << ',';
        number((*p)[i]);
      }
    for (std::size_t j = 0; j < joints; ++j) {
      out << ',';
      number(j < r.joints.size() ? r.joints[j] : std::numeric_limits<real>::quiet_NaN());
    }
    for (std::size_t k = 0; k < arm_points; ++k)
      for (std::size_t i = 0; i < 3; ++i) {
        out << ',';
        number(k < r.skeleton.size() ? r.skeleton[k][i] : std::numeric_limits<real>::quiet_NaN());
      }
    out << ',' << r.state << ',' << (action_name ? action_name(r.action) : std::to_string(r.action)) << ','
        << (r.grasp ? 1 : 0) << ',';
    number(r.human_distance) << ',';
    number(r.reach_error) << '\n';
  }
  out.precision(prec);
}

}  // namespace dtplan
