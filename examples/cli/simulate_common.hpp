#pragma once
// Shared by `dtplan simulate-task` and `dtplan catch`: the simulator's options from a task
// configuration, the agent chosen at run time, policy CSV files against a composed task, and
// the JSON of a simulation result.
//
// Noise: the configuration's /noise is in trajectory samples (the model's units); the
// simulator's continuous noise is in metres: /simulator/noise when given (its unit named, m or
// cm), else σ_m = σ · (metres per sample) on each coordinate (|velocity| for a line, else
// 0.02 m) and μ_m = μ · (metres per sample) along the line's direction (a shifted trajectory).
// --sigma-m / --mu-m override both; /simulator/loop lets the trajectory loop.
#include <dtplan/core/error.hpp>
#include <dtplan/io/atomic_file.hpp>
#include <dtplan/io/task_config.hpp>
#include <dtplan/kinematics/icub_arm.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/sim.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace dtplan::cli {

inline real metres_per_sample(const task_config& c) {
  return c.trajectory.type == "line" ? std::abs(c.trajectory.velocity) : 0.02;
}

/// The simulator's noise for a configuration (see the file comment).
inline task_simulation_options simulation_options_for(const task_config& c, std::optional<double> sigma_m = {},
                                                 std::optional<double> mu_m = {}) {
  task_simulation_options o;
  const real sigma_config = c.simulator.noise_given ? c.simulator.sigma_m : c.noise.sigma * metres_per_sample(c);
  const real mu_config = c.simulator.noise_given ? c.simulator.mu_m : c.noise.mu * metres_per_sample(c);
  o.sigma = sigma_m ? *sigma_m : sigma_config;
  const real mu = mu_m ? *mu_m : mu_config;
  o.loop = c.simulator.loop;
  const point<3> dir = c.trajectory.type == "line" ? c.trajectory.direction : point<3>{1.0, 0.0, 0.0};
  for (std::size_t i = 0; i < 3; ++i) o.mu[i] = mu * dir[i];
  return o;
}

/// Runs the simulation with the agent named "grid" (the model's ideal controller) or "icub"
/// (the iCub arm through its Cartesian controller, torso free as in the paper's system; the
/// configuration's /controller/arm and version).
template <class Task, class Policy>
task_simulation_result run_simulation(const Task& task, const task_config& c, const std::string& agent, const Policy& policy,
                                 const task_simulation_options& o) {
  if (agent == "grid") return simulate(task, grid_agent{}, policy, o);
  if (agent == "icub") {
    const icub_agent a = make_icub_agent(c.controller.arm == "right" ? arm_side::right : arm_side::left,
                                         parse_icub_version(c.controller.version));
    return simulate(task, a, policy, o);
  }
  throw error({.message = "unknown agent", .expected = "grid or icub", .found = agent});
}

/// A "state,action" policy CSV (what `dtplan solve --policy` writes) read against a composed
/// task: fields are the task's state and action names or indices.
template <class Task>
deterministic_policy read_task_policy(const std::string& path, const Task& task) {
  std::ifstream in(path);
  if (!in) throw error({.message = "cannot open the policy file", .where = source_location{path}});
  std::unordered_map<std::string, std::size_t> states, actions;
  for (state_index s = 0; s < task.num_states(); ++s) states.emplace(task.state_name(s), s);
  for (action_index a = 0; a < task.num_actions(); ++a) actions.emplace(task.action_name(a), a);
  const auto lookup = [&](const std::string& f, const auto& names, std::size_t bound, const char* what,
                          const source_location& where) -> std::size_t {
    if (auto it = names.find(f); it != names.end()) return it->second;
    std::size_t v = 0;
    const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || v >= bound)
      throw error({.message = std::string("unknown ") + what, .where = where,
                   .expected = std::string("a ") + what + " name of the task (e.g. " +
                               (what[0] == 's' ? task.state_name(0) : task.action_name(0)) + ") or an index below " +
                               std::to_string(bound),
                   .found = "\"" + f + "\"", .hint = "was the policy planned for this configuration?"});
    return v;
  };
  std::vector<action_index> policy(task.num_states(), 0);
  std::vector<bool> seen(task.num_states(), false);
  std::string line;
  std::size_t number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const source_location where{path, number, 1};
    const auto comma = line.find(',');
    if (!header) {
      header = true;
      if (line.rfind("state,action", 0) == 0) continue;
      throw error({.message = "missing policy header", .where = where, .expected = "a first line \"state,action\"",
                   .found = "\"" + line + "\"", .hint = "the format is what dtplan solve --policy writes"});
    }
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw error({.message = "wrong number of fields", .where = where, .expected = "state,action", .found = line});
    const std::size_t s = lookup(line.substr(0, comma), states, task.num_states(), "state", where);
    if (seen[s]) throw error({.message = "the policy gives state " + line.substr(0, comma) + " twice", .where = where});
    policy[s] = static_cast<action_index>(lookup(line.substr(comma + 1), actions, task.num_actions(), "action", where));
    seen[s] = true;
  }
  for (std::size_t s = 0; s < seen.size(); ++s)
    if (!seen[s])
      throw error({.message = "the policy has no action for state " + task.state_name(static_cast<state_index>(s)),
                   .where = source_location{path}, .expected = "a row for each of the " + std::to_string(seen.size()) + " states"});
  return deterministic_policy(std::move(policy));
}

inline nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

inline nlohmann::json simulation_json(const task_simulation_result& r, const task_simulation_options& o, const std::string& agent) {
  const auto& s = r.steps_to_catch;
  return {{"agent", agent},
          {"episodes", r.episodes},
          {"seed", o.seed},
          {"sigma_m", o.sigma},
          {"mu_m", {o.mu[0], o.mu[1], o.mu[2]}},
          {"catches", r.catches},
          {"collisions", r.collisions},
          {"misses", r.misses},
          {"censored", r.censored},
          {"step_limited", r.misses - r.censored},
          {"loop", o.loop},
          {"catch_rate", r.catch_rate},
          {"catch_rate_95", {r.catch_95.lower, r.catch_95.upper}},
          {"collision_rate", r.collision_rate},
          {"collision_rate_95", {r.collision_95.lower, r.collision_95.upper}},
          {"steps_to_catch_mean", number_or_null(s.mean)},
          {"steps_to_catch_median", number_or_null(s.median)},
          {"steps_to_catch_mean_95", {number_or_null(s.mean_interval.lower), number_or_null(s.mean_interval.upper)}},
          {"steps_to_catch_range_95", {number_or_null(s.range_95.lower), number_or_null(s.range_95.upper)}},
          {"simulation_time_s", r.time_s}};
}

/// Writes the recorded traces; throws `error` when the file cannot be written.
template <class Task>
void write_traces(const std::string& path, const task_simulation_result& r, const Task& task) {
  atomic_ofstream out(path);  // whole or not at all, at the stream's default precision
  write_trace_csv(out, r.traces, [&](action_index a) { return task.action_name(a); });
}

}  // namespace dtplan::cli
