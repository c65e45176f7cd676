// The POMDP path of `dtplan solve` (the subcommand and its flags are in cmd_solve.cpp):
//
//   dtplan solve MODEL.pomdp [--algorithm sarsop|pbvi|qmdp|fib] [--precision P] [--timeout S]
//                [--discount G] [--horizon H] [--policy OUT.policy] [--json] [--progress]
//
// sarsop (default): the SARSOP-like solver, to the gap P at the start belief (default 1e-3);
// pbvi: point-based value iteration; qmdp / fib: the Q-table bounds, written as one alpha vector
// per action (their `lower` is the blind-policy bound, a value some simple policy achieves).
// --progress prints SARSOP-style lines on stderr about once a second. An undiscounted model
// (discount 1) is solved by sarsop when an absorbing goal makes its total reward finite, and is
// otherwise refused with the reason (and by the other algorithms), unless --discount gives one below 1
// or --horizon H a finite horizon: sarsop then solves the model unrolled over H steps
// (model/unroll_horizon.hpp; the policy written is that model's), pbvi does H backups.
#include "command.hpp"
#include "solve_request.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/model/unroll_horizon.hpp>
#include <dtplan/solver/pbvi.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <variant>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace pomdp_solvers {

using namespace dtplan;
using dtplan::cli::solve_request;

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// The same POMDP with another discount (sparse_pomdp never changes once built, so copy the tables).
sparse_pomdp with_discount(const sparse_pomdp& m, real discount) {
  if (!(discount > 0.0 && discount <= 1.0))
    throw error({.message = "invalid --discount", .expected = "a number in (0, 1]", .found = std::to_string(discount)});
  auto vec = [](auto span) { return std::vector(span.begin(), span.end()); };
  sparse_mdp mdp(m.num_states(), m.num_actions(), vec(m.row_offsets()), vec(m.columns()), vec(m.probabilities()),
                 vec(m.rewards()), discount, m.initial_belief(), m.metadata());
  return sparse_pomdp(std::move(mdp), m.num_observations(), vec(m.observation_row_offsets()),
                      vec(m.observation_columns()), vec(m.observation_probabilities()));
}

int solve_pomdp(const solve_request& req) {
  // A POMDPX file's fully observed variables give the slices the solver keeps its vectors on, numbered
  // as APPL's obsValues, so that the policy is written in APPL's MOMDP form.
  auto [model, slices] = read_model_with_slices(req.model_path);
  auto* loaded = std::get_if<sparse_pomdp>(&model);
  if (!loaded) throw error({.message = req.model_path + " is an MDP", .hint = "POMDP algorithms need a .pomdp file"});
  const sparse_pomdp m = req.discount ? with_discount(*loaded, *req.discount) : std::move(*loaded);
  const std::string algorithm = req.algorithm.empty() ? "sarsop" : req.algorithm;
  const real precision = req.precision.value_or(1e-3);
  if (!(precision >= 0.0))
    throw error({.message = "invalid --precision", .expected = "a non-negative number", .found = std::to_string(precision)});
  const double timeout = req.timeout_s.value_or(std::numeric_limits<double>::infinity());
  if (!(timeout > 0.0))
    throw error({.message = "invalid --timeout", .expected = "a positive number of seconds", .found = std::to_string(timeout)});
  if (req.horizon && *req.horizon == 0)
    throw error({.message = "invalid --horizon", .expected = "a positive number of steps", .found = "0"});
  if (req.horizon && algorithm != "sarsop" && algorithm != "pbvi")
    throw error({.message = "--horizon is for sarsop and pbvi", .found = algorithm,
                 .hint = "qmdp and fib give infinite-horizon bounds"});
  // SARSOP solves undiscounted models with an absorbing goal and refuses the others itself.
  if (algorithm != "sarsop" && !req.horizon) require_discounted(m, algorithm);
  // SARSOP solves the H-step problem as the model unrolled over H steps (an absorbing end).
  const sparse_pomdp unrolled = req.horizon && algorithm == "sarsop" ? unroll_horizon(m, *req.horizon) : sparse_pomdp{};
  const sparse_pomdp& solved = req.horizon && algorithm == "sarsop" ? unrolled : m;

  progress_callback progress;
  if (req.progress) {
    std::fprintf(stderr, "%s\n", sarsop_progress_header().c_str());
    progress = [](const progress_report& r) { std::fprintf(stderr, "%s\n", sarsop_progress_line(r).c_str()); };
  }

  point_based_result r;
  if (algorithm == "sarsop") {
    r = solve(sarsop{.precision = precision, .timeout_s = timeout, .cpu_time = req.cpu_time, .stop = cli::interrupt_stop(), .progress_interval_s = 1.0,
                     .progress = progress,
                     .mixed_observability = req.mixed_observability == "off" ? sarsop::observability::off
                                                                             : sarsop::observability::automatic,
                     .slices = req.horizon ? nullptr : slices},
              solved);
  } else if (algorithm == "pbvi") {
    r = solve(pbvi{.horizon = req.horizon.value_or(0), .precision = precision, .timeout_s = timeout, .progress = progress},
              m);
  } else if (algorithm == "qmdp" || algorithm == "fib") {
    stopwatch clock;
    const q_bound q = algorithm == "qmdp" ? qmdp_upper_bound(m) : fib_upper_bound(m);
    const belief b0 = initial_belief(m);
    real lower = -std::numeric_limits<real>::infinity();
    for (const auto& alpha : blind_lower_bound(m)) lower = std::max(lower, alpha.dot(b0));
    r.policy = q.as_policy();
    r.upper = q.value(b0);
    r.lower = lower;
    r.iterations = q.iterations;
    r.status = solver_status::converged;
    r.time_s = clock.seconds();
  } else {
    throw error({.message = "unknown POMDP algorithm '" + algorithm + "'", .expected = "one of sarsop, pbvi, qmdp, fib"});
  }

  const bool stopped = r.status == solver_status::interrupted;  // Ctrl-C: report the bounds, write no result file
  if (!req.policy_path.empty() && !stopped)
    write_appl_policy(r.policy, std::filesystem::path(req.policy_path),
                      {.model = std::filesystem::path(req.model_path).filename().string(),
                       .momdp = slices != nullptr && r.policy.slices() == slices});

  if (req.json) {
    nlohmann::json j{{"model", req.model_path},
                     {"kind", "pomdp"},
                     {"algorithm", algorithm},
                     {"states", m.num_states()},
                     {"actions", m.num_actions()},
                     {"observations", m.num_observations()},
                     {"discount", m.discount()},
                     {"precision", precision},
                     {"status", std::string(to_string(r.status))},
                     {"lower", number_or_null(r.lower)},
                     {"upper", number_or_null(r.upper)},
                     {"gap", number_or_null(r.upper - r.lower)},
                     {"time_s", r.time_s},
                     {"alpha_vectors", r.policy.size()},
                     {"backups", r.backups},
                     {"iterations", r.iterations},
                     {"beliefs", r.beliefs},
                     {"upper_points", r.upper_points},
                     {"slices", r.slices}};
    if (req.horizon) {
      j["horizon"] = *req.horizon;
      if (algorithm == "sarsop") j["unrolled_states"] = solved.num_states();
    }
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%s: %u states, %u actions, %u observations, discount %g\n", req.model_path.c_str(), m.num_states(),
                m.num_actions(), m.num_observations(), m.discount());
    std::printf("%s: %s in %.3f s (%zu iterations, %zu backups, %zu alpha vectors)\n", algorithm.c_str(),
                std::string(to_string(r.status)).c_str(), r.time_s, r.iterations, r.backups, r.policy.size());
    if (req.horizon)
      std::printf("the %zu-step problem%s\n", *req.horizon,
                  algorithm == "sarsop" ? (", solved on the model unrolled over the steps (" +
                                           std::to_string(solved.num_states()) + " states; the policy's states are "
                                           "(s, t) = t*|S| + s, then the end)").c_str()
                                        : "");
    std::printf("bounds at the start belief: [%.10g, %.10g], gap %.6g\n", r.lower, r.upper, r.upper - r.lower);
  }
  if (stopped) std::fprintf(stderr, "dtplan: interrupted: no result file written\n");
  return stopped ? cli::interrupted_by_signal : cli::ok;
}

[[maybe_unused]] const bool hooked = (dtplan::cli::pomdp_solve_hook() = solve_pomdp, true);

}  // namespace pomdp_solvers
}  // namespace
