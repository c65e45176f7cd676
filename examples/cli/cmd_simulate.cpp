// dtplan simulate MODEL POLICY: Monte-Carlo evaluation of an APPL .policy on a POMDP.
//
//   dtplan simulate MODEL.pomdp POLICY.policy [--episodes N] [--horizon H] [--seed S]
//                   [--action-rule best-vector|lookahead] [--json]
//
// Each episode starts from a state drawn from b0, acts at the tracked belief (best-vector: the
// action of the best vector; lookahead: one step of lookahead on the vectors' value, as pomdpsim
// and pomdpeval act) and sums γ^t R(s_t, a_t) (the expected immediate reward of the true state) for H steps
// (default: until γ^t < 1e-3, at most 1000; 100 when γ = 1, as pomdpsim). Prints the mean and
// its 95% interval. Exit status 0, or 2 on bad input (a policy whose vectors do not match the model).
#include "command.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/solver/lookahead_policy.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <variant>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_simulate {

using namespace dtplan;

struct simulate_request {
  std::string model_path;
  std::string policy_path;
  std::size_t episodes = 1000;
  std::size_t horizon = 0;
  std::uint64_t seed = 1;
  std::string action_rule = "best-vector";
  bool json = false;
};

int run(const simulate_request& req) {
  // A POMDPX file's policy may be in APPL's MOMDP form (vectors per value of the fully observed
  // variables, over the hidden ones): it then acts on the flat model through the file's slices.
  auto [model, slices] = read_model_with_slices(req.model_path);
  const auto* m = std::get_if<sparse_pomdp>(&model);
  if (!m) throw error({.message = req.model_path + " is an MDP", .hint = "dtplan simulate evaluates POMDP policies"});
  const alpha_vector_policy policy = read_appl_policy_for(req.policy_path, *m, slices);
  if (policy.num_states() != m->num_states())
    throw error({.message = "the policy does not fit the model",
                 .expected = std::to_string(m->num_states()) + " values per vector (the model's states)",
                 .found = std::to_string(policy.num_states()),
                 .hint = "give the model the policy was computed for"});
  for (const auto& v : policy.vectors())
    if (v.action >= m->num_actions())
      throw error({.message = "the policy uses action " + std::to_string(v.action),
                   .expected = "actions below " + std::to_string(m->num_actions())});
  if (req.episodes == 0) throw error({.message = "invalid --episodes", .expected = "at least 1", .found = "0"});
  const simulation_options options{.episodes = req.episodes, .horizon = req.horizon, .seed = req.seed};
  const auto r = req.action_rule == "lookahead" ? simulate_policy(*m, lookahead_policy(*m, policy), options)
                                                : simulate_policy(*m, policy, options);
  if (req.json) {
    nlohmann::json j{{"model", req.model_path}, {"policy", req.policy_path}, {"episodes", r.episodes},
                     {"horizon", r.horizon},    {"seed", req.seed},          {"mean", r.mean},
                     {"half_width", r.half_width}, {"low", r.low()},         {"high", r.high()},
                     {"stddev", r.stddev},      {"alpha_vectors", policy.size()},
                     {"action_rule", req.action_rule}};
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%s with %s (%s): %zu episodes of %zu steps, seed %llu\n", req.model_path.c_str(),
                req.policy_path.c_str(), req.action_rule.c_str(), r.episodes, r.horizon,
                static_cast<unsigned long long>(req.seed));
    std::printf("mean discounted reward %.6g +- %.3g (95%%: [%.6g, %.6g])\n", r.mean, r.half_width, r.low(), r.high());
  }
  return cli::ok;
}

const bool registered = dtplan::cli::register_command(
    {.name = "simulate", .order = 40, .description = "Monte-Carlo evaluation of a POMDP policy (.policy)",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<simulate_request>();
       CLI::App* cmd = app.add_subcommand("simulate", "Monte-Carlo evaluation of a POMDP policy (.policy)");
       cmd->add_option("MODEL", req->model_path, "model file (.pomdp, .pomdpx)")->required();
       cmd->add_option("POLICY", req->policy_path, "APPL .policy file (dtplan solve --policy, or SARSOP's)")->required();
       cmd->add_option("--episodes", req->episodes, "number of episodes (default 1000)");
       cmd->add_option("--horizon", req->horizon, "steps per episode (default: until discount^t < 1e-3)");
       cmd->add_option("--seed", req->seed, "random seed (default 1)");
       cmd->add_option("--action-rule", req->action_rule,
                       "best-vector (default: the action of the best vector at the belief) or lookahead (one step "
                       "of lookahead on the vectors' value, the rule of SARSOP's pomdpsim and pomdpeval)")
           ->check(CLI::IsMember({"best-vector", "lookahead"}));
       cmd->add_flag("--json", req->json, "print a JSON summary");
       cmd->callback([req] { dtplan::cli::set_exit_status(run(*req)); });
     }});

}  // namespace cmd_simulate
}  // namespace
