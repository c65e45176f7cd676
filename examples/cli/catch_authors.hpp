#pragma once
// `dtplan catch` on a configuration of the authors' protocol ("protocol": "authors"): their
// planner's policy, their synchronous simulator and the chain their model checker was given
// (problems/authors_protocol.hpp), reported under the same JSON keys as dtplan's own pipeline.
//
//   solve     value iteration to 1e-9, then the greedy policy with ties (Q within 1e-6) broken
//             by the lowest action index in the authors' order -> NAME.policy.csv;
//   simulate  their policy simulator from /start/state, the ball looping if /simulator/loop;
//             steps_to_catch_* count every move command, the move to the start pose included;
//   check     the chain at /check (mu, sigma in samples, init /check/initial_state): dtmc_states
//             and dtmc_transitions as PRISM counts the module, p_collision = P(F f),
//             p_collision_by_steps = P(F<=k f) for k = 1..K (K = --steps, default 1000);
//             NAME.authors.pm, the module in the authors' shape; "authors_chains": the same chain
//             at the (mu, sigma) of the paper's Figure 7b, with its build time.
#include "command.hpp"
#include "simulate_common.hpp"

#include <dtplan/io/task_config.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/problems/authors_protocol.hpp>
#include <dtplan/verify/check.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace dtplan::cli {

template <class Task>
int run_authors(const task_config& config, const Task& task, const sparse_mdp& m, const std::filesystem::path& base,
                std::size_t steps, double epsilon, nlohmann::json& report) {
  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  report["protocol"] = "authors";
  std::fprintf(stderr, "[catch] solve: value iteration on %zu states (the authors' protocol)\n",
               static_cast<std::size_t>(m.num_states()));
  const mdp_solution sol = plan_authors(m);
  report["policy_time_s"] = sol.time_s;
  report["solver"] = {{"algorithm", "value_iteration"}, {"status", std::string(to_string(sol.status))},
                      {"iterations", sol.iterations}, {"bound", number_or_null(sol.bound)},
                      {"ties", "lowest action index among Q within 1e-6 of the best"}};
  {
    auto out = open_output(base.string() + ".policy.csv");
    out << "state,action\n";
    for (state_index s = 0; s < m.num_states(); ++s) out << task.state_name(s) << ',' << task.action_name(sol.policy[s]) << '\n';
  }

  // ---- simulate: the authors' synchronous replay
  const authors_simulation_result sim = simulate_authors(
      task, sol.policy,
      {.start = static_cast<state_index>(config.start_state ? *config.start_state : task.initial_state()),
       .loop = config.simulator.loop, .max_steps = 200, .sigma_m = config.simulator.sigma_m});
  const real steps_to_catch = sim.reached ? static_cast<real>(sim.steps) : std::nan("");
  report["catch_rate"] = sim.reached ? 1.0 : 0.0;
  report["collision_rate"] = nullptr;  // the authors' simulator does not test collisions
  report["steps_to_catch_mean"] = number_or_null(steps_to_catch);
  report["steps_to_catch_median"] = number_or_null(steps_to_catch);
  report["simulation"] = {{"protocol", "authors"}, {"episodes", 1}, {"reached", sim.reached},
                          {"censored", sim.censored}, {"move_commands", sim.steps},
                          {"control_steps", sim.control_steps}, {"loop", config.simulator.loop},
                          {"note", "every move command counts, the move to the start pose included; no collision test"}};
  std::fprintf(stderr, "[catch] simulate: %s after %zu move commands\n", sim.reached ? "reached" : "not reached", sim.steps);

  // ---- check: the chain of the authors' model checker
  const authors_chain_options chain_options{.initial = static_cast<state_index>(config.check.initial_state),
                                            .mu = config.check.mu, .sigma = config.check.sigma};
  const auto check_start = std::chrono::steady_clock::now();
  const authors_chain_result chain = authors_chain(task, sol.policy, chain_options);
  const double build_s = seconds_since(check_start);
  const check_result unsafe = check(chain.chain, "P=? [ F \"unsafe\" ]");
  const std::vector<real> curve = authors_bounded_curve(chain, steps);
  report["p_collision"] = unsafe.value;
  report["p_collision_error"] = unsafe.error_bound;
  report["p_collision_by_steps"] = curve;
  report["dtmc_states"] = chain.states;
  report["dtmc_transitions"] = chain.transitions;
  report["dtmc_build_time_s"] = build_s;
  report["check_time_s"] = seconds_since(check_start);
  report["check"] = {{"initial_state", chain_options.initial}, {"mu", chain_options.mu}, {"sigma", chain_options.sigma},
                     {"unit", "samples"}};
  std::fprintf(stderr, "[catch] check: P(F f) = %.6g; %zu states, %zu transitions (PRISM's count of the module)\n",
               unsafe.value, chain.states, chain.transitions);
  {
    auto pm = open_output(base.string() + ".authors.pm");
    write_authors_module(pm, task, sol.policy, chain_options);
  }
  nlohmann::json rows = nlohmann::json::array();
  for (const authors_chain_row& r : authors_figure7b(task, sol.policy, chain_options))
    rows.push_back({{"mu", r.mu}, {"sigma", r.sigma}, {"states", r.states}, {"transitions", r.transitions},
                    {"p_collision", r.p_unsafe}, {"build_time_s", r.build_time_s}});
  report["authors_chains"] = rows;
  report["epsilon"] = epsilon;
  report["safe"] = unsafe.value + unsafe.error_bound <= epsilon;
  report["final_policy"] = "planned";
  report["p_collision_final"] = unsafe.value;
  report["safe_final"] = report["safe"];
  return report["safe"].get<bool>() ? ok : property_violated;
}

}  // namespace dtplan::cli
