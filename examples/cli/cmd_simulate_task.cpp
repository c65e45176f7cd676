// dtplan simulate-task CONFIG.json --policy P [--episodes N] [--seed S] [--json]
//                      [--agent grid|icub] [--sigma-m M] [--mu-m M] [--max-steps K]
//                      [--traces OUT.csv] [--trace-episodes N] [--p-collision P]
//
// The paper's Policy Simulator: runs a policy on the configured catch task in continuous
// space (see include/dtplan/sim/policy_simulator.hpp): the ball on its true trajectory with
// continuous Gaussian noise, the human elbow following, the state discretised at each control
// step, the policy's action executed by the agent (grid: the model's ideal controller; icub:
// the iCub arm by inverse kinematics), catch and collision decided in continuous space.
// P is a "state,action" CSV as `dtplan solve --policy` writes for the model `dtplan generate`
// wrote from the same configuration. --p-collision gives the model-checked P(collision) to
// set beside the simulated frequency. Exit status 0, or 2 on bad input.
#include "command.hpp"
#include "simulate_common.hpp"

#include <dtplan/problems/catch_task.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_simulate_task {

struct simulate_request {
  std::string config, policy, agent = "grid", traces;
  std::size_t episodes = 1000, trace_episodes = 10, max_steps = 0;
  std::uint64_t seed = 1;
  std::optional<double> sigma_m, mu_m, p_collision;
  bool json = false;
};

void run(const simulate_request& req) {
  using namespace dtplan;
  const task_config config = read_task_config(req.config);
  with_task_mdp(config, [&](const auto& task) {
    const deterministic_policy policy = cli::read_task_policy(req.policy, task);
    task_simulation_options o = cli::simulation_options_for(config, req.sigma_m, req.mu_m);
    o.episodes = req.episodes;
    o.seed = req.seed;
    o.max_steps = req.max_steps;
    o.traces = req.traces.empty() ? 0 : req.trace_episodes;
    if (!req.json)
      o.progress = [](const progress_report& r) {
        std::fprintf(stderr, "simulate: %zu/%zu episodes, %.2f s\n", r.iteration, r.size, r.elapsed_s);
      };
    const task_simulation_result r = cli::run_simulation(task, config, req.agent, policy, o);
    if (!req.traces.empty()) cli::write_traces(req.traces, r, task);
    std::optional<model_gap> gap;
    if (req.p_collision) gap = compare_with_model(*req.p_collision, r.collisions, r.episodes);
    if (req.json) {
      nlohmann::json j = cli::simulation_json(r, o, req.agent);
      j["config"] = req.config;
      j["policy"] = req.policy;
      if (!req.traces.empty()) j["traces"] = req.traces;
      if (gap) {
        j["p_collision"] = gap->model;
        j["model_agrees"] = gap->agrees;
        if (!gap->agrees) j["note"] = gap->note;
      }
      std::cout << j.dump(2) << '\n';
    } else {
      std::printf("%zu episodes (%s agent, sigma %.4g m, seed %llu) in %.3f s\n", r.episodes, req.agent.c_str(),
                  o.sigma, static_cast<unsigned long long>(o.seed), r.time_s);
      std::printf("catch rate     %.4f  [%.4f, %.4f]\n", r.catch_rate, r.catch_95.lower, r.catch_95.upper);
      std::printf("collision rate %.4f  [%.4f, %.4f]\n", r.collision_rate, r.collision_95.lower, r.collision_95.upper);
      const auto& s = r.steps_to_catch;
      if (s.count)
        std::printf("steps to catch mean %.3f [%.3f, %.3f], median %.1f, 95%% of catches in [%.1f, %.1f]\n", s.mean,
                    s.mean_interval.lower, s.mean_interval.upper, s.median, s.range_95.lower, s.range_95.upper);
      else
        std::printf("steps to catch: no catch\n");
      if (gap)
        std::printf("model-checked P(collision) %.4f: %s\n", gap->model,
                    gap->agrees ? "within the simulated 95% interval" : gap->note.c_str());
    }
  });
  cli::set_exit_status(cli::ok);
}

const bool registered = dtplan::cli::register_command(
    {.name = "simulate-task", .order = 60, .description = "Run a policy on a catch task in continuous space (Policy Simulator)",
     .setup = [](CLI::App& app) {
       auto r = std::make_shared<simulate_request>();
       auto* cmd = app.add_subcommand("simulate-task", "Run a policy on a catch task in continuous space (Policy Simulator)");
       cmd->add_option("config", r->config, "task configuration (JSON)")->required()->check(CLI::ExistingFile);
       cmd->add_option("--policy", r->policy, "state,action CSV (dtplan solve --policy)")->required()->check(CLI::ExistingFile);
       cmd->add_option("--episodes", r->episodes, "Monte-Carlo episodes (default 1000)")->check(CLI::Range(1, 100000000));
       cmd->add_option("--seed", r->seed, "seed of episode 0 (episodes are reproducible one by one)");
       cmd->add_option("--agent", r->agent, "grid (the model's ideal controller, default) or icub (the iCub arm, IK)")
           ->check(CLI::IsMember({"grid", "icub"}));
       cmd->add_option("--sigma-m", r->sigma_m, "ball noise sigma in metres per coordinate (default: /noise/sigma samples)")
           ->check(CLI::NonNegativeNumber);
       cmd->add_option("--mu-m", r->mu_m, "ball noise mean in metres along the line (default: /noise/mu samples)");
       cmd->add_option("--max-steps", r->max_steps, "step limit (default: the trajectory's end; a static ball 50)");
       cmd->add_option("--traces", r->traces, "write the first episodes' steps as CSV");
       cmd->add_option("--trace-episodes", r->trace_episodes, "how many episodes --traces records (default 10)");
       cmd->add_option("--p-collision", r->p_collision, "the model-checked P(collision), compared with the simulation")
           ->check(CLI::Range(0.0, 1.0));
       cmd->add_flag("--json", r->json, "print the statistics as JSON");
       cmd->callback([r] { run(*r); });
     }});

}  // namespace cmd_simulate_task
}  // namespace
