// dtplan solve MODEL: MDP solvers here; POMDP solvers through pomdp_solve_hook() (solve_request.hpp).
//
//   dtplan solve MODEL --mdp [--algorithm vi|gs|topological|pi|mpi] [--epsilon E] [--discount G]
//                [--timeout S] [--values OUT.csv] [--policy OUT] [--json] [--progress]
//   dtplan solve MODEL [--algorithm sarsop|pbvi|qmdp|fib] [--precision P] [--timeout S]
//                [--horizon H] [--mixed-observability auto|off] [--policy OUT.policy] [--json]
//                                                                        (a POMDP, without --mdp)
//
// An .mdp file is always solved as an MDP; a .pomdp file with --mdp is solved as its underlying MDP
// (observations ignored). vi: Jacobi value iteration with McQueen bounds; gs: Gauss–Seidel; topological:
// component by component; pi: policy iteration with exact (sparse LU) evaluation; mpi: modified policy
// iteration. --values writes "state,value,action" rows, --policy writes "state,action" rows (names where
// the file gave them). Exit status 0 whatever the solver's status (it is printed); 2 on bad input.
#include "command.hpp"
#include "solve_request.hpp"
#include "mpi_cli.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/solver.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <memory>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <variant>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_solve {

using namespace dtplan;
using dtplan::cli::solve_request;

bool is_pomdp_algorithm(const std::string& a) { return a == "sarsop" || a == "pbvi" || a == "qmdp" || a == "fib"; }

std::string state_name(const sparse_mdp& m, state_index s) {
  const auto& names = m.metadata().state_names;
  return s < names.size() ? names[s] : std::to_string(s);
}
std::string action_name(const sparse_mdp& m, action_index a) {
  const auto& names = m.metadata().action_names;
  return a < names.size() ? names[a] : std::to_string(a);
}

using dtplan::cli::open_output;

// JSON numbers cannot be infinite: an absent bound is written as null.
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

int solve_mdp(const solve_request& req, const sparse_mdp& m) {
  if (req.horizon)
    throw error({.message = "--horizon is a POMDP option (sarsop, pbvi)",
                 .hint = "the MDP solvers solve the discounted infinite-horizon problem"});
  const std::string algorithm = req.algorithm.empty() ? "vi" : req.algorithm;
  const real epsilon = req.epsilon.value_or(1e-6);
  const std::string storage = req.storage.empty() ? "double" : req.storage;
  if (storage != "double" && storage != "float")
    throw error({.message = "invalid --storage", .expected = "double or float", .found = storage});
  if (storage == "float" && algorithm != "vi")
    throw error({.message = "--storage float is value iteration's (--algorithm vi)", .found = "--algorithm " + algorithm,
                 .hint = "the float copy is swept Jacobi; the other algorithms read the double model"});
  stop_criteria stop;
  if (req.timeout_s) {
    if (!(*req.timeout_s > 0.0))
      throw error({.message = "invalid --timeout", .expected = "a positive number of seconds",
                   .found = std::to_string(*req.timeout_s)});
    stop = time_limit{*req.timeout_s};
  }
  stop = stop | cli::interrupt_stop();
  progress_callback progress;
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  if (req.progress)
    progress = [&last](const progress_report& r) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(500)) return;
      last = now;
      std::fprintf(stderr, "%s: iteration %zu, %.2f s, residual %.3g, bounds [%.10g, %.10g]\n",
                   std::string(r.stage).c_str(), r.iteration, r.elapsed_s, r.residual, r.lower, r.upper);
    };

  mdp_solution r;
  const value_iteration vi{.epsilon = epsilon,
                           .order = algorithm == "vi" ? sweep_order::jacobi : sweep_order::gauss_seidel,
                           .discount = req.discount, .stop = stop, .progress = progress};
  cli::mpi_run launcher;  // under mpirun: the distributed value iteration (mpi_cli.hpp); otherwise inactive
  if (launcher.solve(m, algorithm, vi, r)) {
    if (!launcher.root()) return r.status == solver_status::interrupted ? cli::interrupted_by_signal : cli::ok;
  } else if (storage == "float")
    r = solve(vi, compact_mdp<float>(m));
  else if (algorithm == "vi" || algorithm == "gs")
    r = solve(vi, m);
  else if (algorithm == "topological")
    r = solve(topological_value_iteration{.epsilon = epsilon, .discount = req.discount, .stop = stop,
                                          .progress = progress},
              m);
  else if (algorithm == "pi" || algorithm == "mpi")
    r = solve(policy_iteration{.epsilon = epsilon, .exact_evaluation = algorithm == "pi", .discount = req.discount,
                               .stop = stop, .progress = progress},
              m);
  else
    throw error({.message = "unknown MDP algorithm '" + algorithm + "'",
                 .expected = "one of vi, gs, topological, pi, mpi",
                 .found = algorithm,
                 .hint = is_pomdp_algorithm(algorithm) ? "'" + algorithm + "' solves POMDPs: drop --mdp and give a .pomdp file"
                                                       : std::string()});

  const real value_initial = start_value(m, std::span<const real>(r.values));
  const real discount = req.discount.value_or(m.discount());
  const bool stopped = r.status == solver_status::interrupted;  // Ctrl-C: report the bounds, write no result file
  if (!req.values_path.empty() && !stopped) {
    auto out = open_output(req.values_path);
    out << "state,value,action\n";
    for (state_index s = 0; s < m.num_states(); ++s)
      out << state_name(m, s) << ',' << r.values[s] << ',' << action_name(m, r.policy[s]) << '\n';
  }
  if (!req.policy_path.empty() && !stopped) {
    auto out = open_output(req.policy_path);
    out << "state,action\n";
    for (state_index s = 0; s < m.num_states(); ++s) out << state_name(m, s) << ',' << action_name(m, r.policy[s]) << '\n';
  }
  if (req.json) {
    nlohmann::json j{{"model", req.model_path},
                     {"kind", "mdp"},
                     {"algorithm", algorithm},
                     {"states", m.num_states()},
                     {"actions", m.num_actions()},
                     {"transitions", m.num_transitions()},
                     {"discount", discount},
                     {"epsilon", epsilon},
                     {"storage", storage},
                     {"status", std::string(to_string(r.status))},
                     {"iterations", r.iterations},
                     {"residual", number_or_null(r.residual)},
                     {"bound", number_or_null(r.bound)},
                     {"time_s", r.time_s},
                     {"value_initial", number_or_null(value_initial)}};
    launcher.add_keys(j);
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%s: %u states, %u actions, %zu transitions, discount %g\n", req.model_path.c_str(), m.num_states(),
                m.num_actions(), m.num_transitions(), discount);
    std::printf("%s: %s after %zu iterations in %.3f s\n", algorithm.c_str(), std::string(to_string(r.status)).c_str(),
                r.iterations, r.time_s);
    std::printf("residual %.3g, bound |V - V*| <= %.3g\n", r.residual, r.bound);
    std::printf("value of the start: %.10g\n", value_initial);
  }
  if (stopped) std::fprintf(stderr, "dtplan: interrupted: no result file written\n");
  return stopped ? cli::interrupted_by_signal : cli::ok;
}

int run(const solve_request& req) {
  if (!req.mdp && is_pomdp_algorithm(req.algorithm) == false && !req.algorithm.empty() && req.precision)
    throw error({.message = "--precision is a POMDP option", .hint = "use --epsilon for MDP algorithms"});
  if (req.horizon && (req.mdp || (!req.algorithm.empty() && !is_pomdp_algorithm(req.algorithm))))
    throw error({.message = "--horizon is a POMDP option (sarsop, pbvi)",
                 .hint = "the MDP solvers solve the discounted infinite-horizon problem"});
  auto model = read_model(req.model_path);
  if (auto* pomdp = std::get_if<sparse_pomdp>(&model)) {
    const bool mdp_algorithm = !req.algorithm.empty() && !is_pomdp_algorithm(req.algorithm);
    if (req.mdp) return solve_mdp(req, pomdp->as_mdp());
    if (mdp_algorithm)
      throw error({.message = "'" + req.algorithm + "' is an MDP algorithm and " + req.model_path + " is a POMDP",
                   .hint = "add --mdp to solve the underlying MDP (observations ignored)"});
    if (auto& hook = cli::pomdp_solve_hook()) return hook(req);
    throw error({.message = "POMDP algorithms are not available in this build",
                 .hint = "add --mdp to solve the underlying MDP (observations ignored)"});
  }
  if (is_pomdp_algorithm(req.algorithm))
    throw error({.message = "'" + req.algorithm + "' is a POMDP algorithm and " + req.model_path + " is an MDP",
                 .expected = "one of vi, gs, topological, pi, mpi"});
  return solve_mdp(req, std::get<sparse_mdp>(model));
}

const bool registered = dtplan::cli::register_command(
    {.name = "solve", .order = 30, .description = "Solve an MDP (--mdp, or an .mdp file) or a POMDP",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<solve_request>();
       CLI::App* cmd = app.add_subcommand("solve", "Solve an MDP (--mdp, or an .mdp file) or a POMDP");
       cmd->add_option("MODEL", req->model_path, "model file (.mdp, .pomdp, .pomdpx)")->required();
       cmd->add_flag("--mdp", req->mdp, "solve as an MDP (observations of a POMDP ignored)");
       cmd->add_option("--algorithm", req->algorithm,
                       "MDP: vi (default), gs, topological, pi, mpi; POMDP: sarsop, pbvi, qmdp, fib");
       cmd->add_option("--epsilon", req->epsilon, "MDP: guaranteed |V - V*| <= E (default 1e-6)");
       cmd->add_option("--precision", req->precision, "POMDP: target bound gap at the start belief");
       cmd->add_option("--discount", req->discount, "override the model's discount");
       cmd->add_option("--storage", req->storage,
                       "vi: double (default), or float: sweep a copy with float probabilities and 32-bit offsets "
                       "(8 bytes per non-zero); the bound still holds for the model as read, rounding included");
       cmd->add_option("--horizon", req->horizon,
                       "POMDP: solve the H-step problem (sarsop: on the model unrolled over H steps, whose policy "
                       "--policy writes; pbvi: H backups); also how an undiscounted model without an absorbing goal "
                       "is solved");
       cmd->add_option("--mixed-observability", req->mixed_observability,
                       "POMDP, sarsop: auto (default: vectors per slice of the states that observations pin down, "
                       "e.g. a POMDPX file's fully observed variables) or off (vectors over every state)")
           ->check(CLI::IsMember({"auto", "off"}));
       cmd->add_option("--timeout", req->timeout_s, "wall-clock limit in seconds");
       cmd->add_flag("--cpu-time", req->cpu_time,
                     "POMDP, sarsop: --timeout and time_s count process CPU time, as pomdpsol's do (for side-by-side "
                     "runs on a loaded machine)");
       cmd->add_option("--values", req->values_path, "write state,value,action rows (MDP)");
       cmd->add_option("--policy", req->policy_path, "write the policy (MDP: state,action rows; POMDP: .policy)");
       cmd->add_flag("--json", req->json, "print a JSON summary");
       cmd->add_flag("--progress", req->progress, "print progress lines on stderr");
       cmd->callback([req] { dtplan::cli::set_exit_status(run(*req)); });
     }});

}  // namespace cmd_solve
}  // namespace
