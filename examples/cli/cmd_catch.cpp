// dtplan catch CONFIG.json [--out DIR] [--json] [--episodes N] [--seed S] [--agent grid|icub]
//              [--epsilon E] [--timeout S] [--precision P] [--steps K]
//              [--repair-iterations N] [--no-repair] [--model-files all|factored|none]
//
// The whole pipeline of the paper's Figure 3 for one catch-task configuration, in one process:
//   generate  the composed task's tables (the Domain Generator), written as NAME.pomdp and
//             NAME.pomdpx (an MDP with full observability, as the paper's DDL generator did;
//             --model-files none skips these two, which are ~100 MB for a noisy Figure 6 MDP),
//             and NAME.factored.pomdpx, the task factored (problems/catch_factored.hpp: a few MB,
//             what SARSOP loads in seconds; --model-files factored writes only this one);
//   solve     MDP: value iteration (ε = 1e-6) -> NAME.policy.csv; POMDP: the SARSOP-like solver
//             -> NAME.policy (APPL XML), its bounds against time -> NAME.bounds.csv;
//   check     the DTMC the policy induces: P=? [ F "unsafe" ] (p_collision), P=? [ F "goal" ],
//             P=? [ F<=k "unsafe" ] for k = 1..K (the paper's Figure 7a), exported as
//             NAME.tra/.lab/.pm (PRISM) and NAME.drn (Storm); the DTMC's size counts the states
//             reachable from the start (the paper's 140-state chain);
//   unsafe?   when p_collision > ε (default 0.05): the most probable paths into "unsafe"
//             (counterexample) -> NAME.counterexample.txt; then repair or synthesise
//             (catch_safety.hpp): the repair loop of verify/repair.hpp (at most
//             --repair-iterations rounds, default 10), and if it stops above ε while a safe policy
//             exists, constrained synthesis (verify/constrained.hpp); the final policy is checked
//             again -> NAME.final.policy.csv; report keys "safety" (what was done),
//             "p_collision_final", "safe_final", "final_policy"; --no-repair skips this;
//   simulate  the continuous-space Policy Simulator runs the final policy -> NAME.traces.csv;
//   report    NAME.json (and stdout with --json) with states, actions, observations,
//             domain_time_s, policy_time_s, catch_rate, collision_rate, steps_to_catch_mean,
//             steps_to_catch_median, p_collision, dtmc_states, dtmc_transitions, check_time_s.
// A configuration of the authors' protocol ("protocol": "authors") runs their pipeline instead
// (catch_authors.hpp): their planner's ties, their simulator, the chain their model checker was
// given (NAME.authors.pm), under the same keys plus "protocol" and "authors_chains".
// POMDP configurations: after solve, NAME.labels (the task's unsafe, goal and end states,
// problems/catch_labels.hpp) and the policy itself checked for P=? [ F "unsafe" ] by belief
// exploration (verify/check_policy.hpp, --check-budget beliefs, default 100000): p_collision and
// p_collision_error are the midpoint and half-width of the sound bounds p_collision_lower and
// p_collision_upper, and "policy_check" holds the exploration's figures; the state simulator and
// the DTMC keys (dtmc_states, ...) stay null (a POMDP policy acts on beliefs). Progress lines go to stderr. Exit status 0 (1 when the final policy is unsafe
// beyond ε: nothing repaired it, or no policy can meet ε), 2 on bad input.
#include "catch_authors.hpp"
#include "catch_safety.hpp"
#include "command.hpp"
#include "simulate_common.hpp"

#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_factored.hpp>
#include <dtplan/problems/catch_labels.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/counterexample.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/pctl_parser.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_catch {

using namespace dtplan;
namespace fs = std::filesystem;

struct catch_request {
  std::string config, out = "out", agent = "grid", model_files = "all";
  std::size_t episodes = 1000, steps = 0, repair_iterations = 10;  // steps 0: 30, or 1000 for the authors' protocol
  std::size_t check_budget = 100'000;  // POMDP: beliefs expanded by the policy check
  std::uint64_t seed = 1;
  double epsilon = 0.05, timeout_s = 60.0, precision = 1e-3;
  bool json = false, no_repair = false;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

using dtplan::cli::open_output;

void stage(const char* name, const std::string& what) { std::fprintf(stderr, "[catch] %s: %s\n", name, what.c_str()); }

// States reachable from the start in the induced chain, and their transitions.
template <class D>
std::pair<std::size_t, std::size_t> reachable_size(const D& chain) {
  std::vector<bool> seen(chain.num_states(), false);
  std::vector<state_index> stack;
  for (auto [s, p] : chain.initial_distribution())
    if (!seen[s]) seen[s] = true, stack.push_back(s);
  std::size_t states = 0, transitions = 0;
  while (!stack.empty()) {
    const state_index s = stack.back();
    stack.pop_back();
    ++states;
    for_each_successor(chain, s, [&](state_index t, real) {
      ++transitions;
      if (!seen[t]) seen[t] = true, stack.push_back(t);
    });
  }
  return {states, transitions};
}

// What the MDP stages ask of the composed task, behind its type: they are compiled once, not
// once for each of the task types a configuration can make.
struct task_access {
  std::function<std::string(state_index)> state_names;
  std::function<std::string(action_index)> action_names;
  std::function<bool(state_index)> unsafe, goal, end;
  std::function<task_simulation_result(const deterministic_policy&, const task_simulation_options&)> simulate;

  [[nodiscard]] std::string state_name(state_index s) const { return state_names(s); }
  [[nodiscard]] std::string action_name(action_index a) const { return action_names(a); }
  [[nodiscard]] bool is_unsafe(state_index s) const { return unsafe(s); }
  [[nodiscard]] bool is_goal(state_index s) const { return goal(s); }
  [[nodiscard]] bool is_end(state_index s) const { return end(s); }
};

template <class Task>
task_access access(const Task& task, const task_config& config, const std::string& agent) {
  return {.state_names = [&task](state_index s) { return task.state_name(s); },
          .action_names = [&task](action_index a) { return task.action_name(a); },
          .unsafe = [&task](state_index s) { return task.is_unsafe(s); },
          .goal = [&task](state_index s) { return task.is_goal(s); },
          .end = [&task](state_index s) { return task.is_end(s); },
          .simulate = [&task, &config, &agent](const deterministic_policy& policy, const task_simulation_options& o) {
            return cli::run_simulation(task, config, agent, policy, o);
          }};
}

int run_mdp(const catch_request& req, const task_access& task, const sparse_mdp& m, const fs::path& base,
            nlohmann::json& report, const task_config& config) {
  // ---- solve
  stage("solve", "value iteration on " + std::to_string(m.num_states()) + " states");
  auto last = std::chrono::steady_clock::now();
  const mdp_solution sol = solve(
      value_iteration{.epsilon = 1e-6,
                      .stop = cli::interrupt_stop(),
                      .progress =
                          [&last](const progress_report& r) {
                            if (std::chrono::steady_clock::now() - last < std::chrono::milliseconds(500)) return;
                            last = std::chrono::steady_clock::now();
                            std::fprintf(stderr, "[catch] solve: sweep %zu, %.2f s, residual %.3g\n", r.iteration,
                                         r.elapsed_s, r.residual);
                          }},
      m);
  if (sol.status == solver_status::interrupted)
    throw cli::interrupted("the plan stopped after " + std::to_string(sol.iterations) + " sweeps, |V - V*| <= " +
                           std::to_string(sol.bound) + "; nothing written for this stage");
  report["policy_time_s"] = sol.time_s;
  report["solver"] = {{"algorithm", "value_iteration"}, {"status", std::string(to_string(sol.status))},
                      {"iterations", sol.iterations}, {"bound", cli::number_or_null(sol.bound)}};
  {
    auto out = open_output(base.string() + ".policy.csv");
    out << "state,action\n";
    for (state_index s = 0; s < m.num_states(); ++s) out << task.state_name(s) << ',' << task.action_name(sol.policy[s]) << '\n';
  }
  std::fprintf(stderr, "[catch] solve: %s after %zu sweeps in %.3f s\n", std::string(to_string(sol.status)).c_str(),
               sol.iterations, sol.time_s);

  // ---- check
  stage("check", "inducing the DTMC and checking P=? [ F \"unsafe\" ]");
  const auto check_start = std::chrono::steady_clock::now();
  const std::vector<state_label> labels{{"unsafe", [&](state_index s) { return task.is_unsafe(s); }},
                                        {"goal", [&](state_index s) { return task.is_goal(s); }},
                                        {"end", [&](state_index s) { return task.is_end(s); }}};
  const auto chain = induce(m, sol.policy, labels);
  const auto [reach_states, reach_transitions] = reachable_size(chain);
  const double build_s = seconds_since(check_start);
  const check_result unsafe = check(chain, "P=? [ F \"unsafe\" ]");
  const check_result goal = check(chain, "P=? [ F \"goal\" ]");
  const double check_s = seconds_since(check_start);
  std::vector<real> by_steps;
  const std::size_t max_k = req.steps ? req.steps : 30;
  for (std::size_t k = 1; k <= max_k; ++k)
    by_steps.push_back(check(chain, "P=? [ F<=" + std::to_string(k) + " \"unsafe\" ]").value);
  report["p_collision"] = unsafe.value;
  report["p_collision_error"] = unsafe.error_bound;
  report["p_goal"] = goal.value;
  report["p_collision_by_steps"] = by_steps;
  report["dtmc_states"] = reach_states;
  report["dtmc_transitions"] = reach_transitions;
  report["dtmc_states_total"] = chain.num_states();
  report["dtmc_build_time_s"] = build_s;
  report["check_time_s"] = check_s;
  std::fprintf(stderr, "[catch] check: P(collision) = %.6g, P(catch) = %.6g; %zu reachable states, %zu transitions, %.3f s\n",
               unsafe.value, goal.value, reach_states, reach_transitions, check_s);
  stage("check", "writing PRISM and DRN files of the induced chain");
  {
    auto tra = open_output(base.string() + ".tra");
    write_prism_tra(tra, chain);
    auto lab = open_output(base.string() + ".lab");
    write_prism_lab(lab, chain);
    auto pm = open_output(base.string() + ".pm");
    write_prism_pm(pm, chain, "dtplan_chain", chain.state_rewards());
    auto drn = open_output(base.string() + ".drn");
    write_drn(drn, chain);
  }

  // ---- unsafe: counterexample, then repair or synthesis
  int status = cli::ok;
  report["epsilon"] = req.epsilon;
  const bool planned_safe = unsafe.value + unsafe.error_bound <= req.epsilon;  // the unfavourable end
  report["safe"] = planned_safe;
  deterministic_policy final_policy = sol.policy;
  std::string final_name = "planned";
  if (!planned_safe) {
    stage("counterexample", "most probable paths into \"unsafe\"");
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", req.epsilon);
    const counterexample_result cx =
        counterexample(chain, std::string("P<=") + buf + " [ F \"unsafe\" ]", {.max_paths = 20, .subsystem = false});
    auto out = open_output(base.string() + ".counterexample.txt");
    out << "# the most probable paths into \"unsafe\" (probability, cumulative, states)\n";
    real cumulative = 0.0;
    for (const auto& p : cx.paths) {
      cumulative += p.probability;
      out << p.probability << ' ' << cumulative;
      for (state_index s : p.states) out << ' ' << task.state_name(s);
      out << '\n';
    }
    report["counterexample"] = {{"paths", cx.paths.size()}, {"mass", cx.mass}, {"status", to_string(cx.status)},
                                {"file", base.filename().string() + ".counterexample.txt"}};
    status = cli::property_violated;
    if (req.no_repair) {
      report["repair"] = "skipped (--no-repair)";
    } else {
      state_set unsafe_set(m.num_states());
      for (state_index s = 0; s < m.num_states(); ++s)
        if (task.is_unsafe(s)) unsafe_set.insert(s);
      const cli::safety_outcome safe =
          cli::make_safe(m, unsafe_set, sol.policy, unsafe.value,
                         {.epsilon = req.epsilon, .max_iterations = req.repair_iterations, .discount = {},
                          .max_paths = 10'000, .synthesise = true,
                          .log = [](const std::string& line) { stage("repair", line); }});
      nlohmann::json sj{{"step", cli::to_string(safe.step)}, {"p_collision_before", safe.p_before},
                        {"p_collision_after", safe.p_after}, {"safe", safe.safe}, {"reason", safe.reason},
                        {"repair_time_s", safe.repair_time_s}, {"synthesis_time_s", safe.synthesis_time_s}};
      if (safe.repair) {
        nlohmann::json rounds = nlohmann::json::array();
        for (const repair_step& st : safe.repair->steps)
          rounds.push_back({{"iteration", st.iteration}, {"action", st.action}, {"p_collision", st.risk},
                            {"reward", st.reward}, {"removed_actions", st.removed_actions},
                            {"changed_states", st.changed_states}, {"note", st.note}});
        sj["repair"] = {{"status", to_string(safe.repair->status)}, {"rounds", rounds},
                        {"best_achievable", safe.repair->best_achievable}, {"reason", safe.repair->reason}};
      }
      if (safe.synthesis) {
        const constrained_result& c = *safe.synthesis;
        sj["synthesis"] = {{"status", to_string(c.status)},        {"reward", c.reward},
                           {"risk", c.risk},                      {"checked_risk", c.checked_risk},
                           {"upper_bound", cli::number_or_null(c.upper_bound)}, {"min_risk", c.min_risk},
                           {"mixing_probability", c.mixing_probability},
                           {"note", "the optimum may randomise in one state; the executed policy is its "
                                    "deterministic feasible bracket"}};
      }
      report["repair"] = sj["repair"].is_null() ? nlohmann::json(nullptr) : sj["repair"];
      report["safety"] = sj;
      if (safe.step == cli::safety_step::repaired || safe.step == cli::safety_step::synthesised) {
        final_policy = safe.policy;
        final_name = safe.step == cli::safety_step::repaired ? "repaired" : "synthesised";
        auto csv = open_output(base.string() + ".final.policy.csv");
        csv << "state,action\n";
        for (state_index s = 0; s < m.num_states(); ++s)
          csv << task.state_name(s) << ',' << task.action_name(final_policy[s]) << '\n';
      }
      if (safe.safe) status = cli::ok;
      std::fprintf(stderr, "[catch] repair: %s, P(collision) %.6g -> %.6g (%s)\n", cli::to_string(safe.step),
                   safe.p_before, safe.p_after, safe.reason.c_str());
    }
  }
  const real p_final = final_name == "planned" ? unsafe.value : report["safety"]["p_collision_after"].get<real>();
  report["final_policy"] = final_name;
  report["p_collision_final"] = p_final;
  report["safe_final"] = final_name == "planned" ? planned_safe : report["safety"]["safe"].get<bool>();

  // ---- simulate
  task_simulation_options o = cli::simulation_options_for(config);
  o.episodes = req.episodes;
  o.seed = req.seed;
  o.traces = 10;
  stage("simulate", std::to_string(o.episodes) + " episodes, " + req.agent + " agent, sigma " + std::to_string(o.sigma) + " m");
  const task_simulation_result r = task.simulate(final_policy, o);
  cli::write_traces(base.string() + ".traces.csv", r, task);
  const nlohmann::json sim = cli::simulation_json(r, o, req.agent);
  for (const char* key : {"catch_rate", "collision_rate", "steps_to_catch_mean", "steps_to_catch_median"})
    report[key] = sim[key];
  report["simulation"] = sim;
  report["simulation"]["policy"] = final_name;
  const model_gap gap = compare_with_model(p_final, r.collisions, r.episodes);
  report["model_agrees"] = gap.agrees;
  if (!gap.agrees) report["model_note"] = gap.note;
  std::fprintf(stderr, "[catch] simulate: catch rate %.4f, collision rate %.4f, steps to catch mean %.3f (%.3f s)\n",
               r.catch_rate, r.collision_rate, r.steps_to_catch.mean, r.time_s);
  return status;
}

int run_pomdp(const catch_request& req, const sparse_pomdp& p, const state_labels& labels, const fs::path& base,
              nlohmann::json& report) {
  stage("solve", "SARSOP-like point-based solver, precision " + std::to_string(req.precision) + ", timeout " +
                     std::to_string(req.timeout_s) + " s");
  // Every trial's bounds go to NAME.bounds.csv (the solver's own progress reports, interval 0);
  // the terminal gets a progress line at most every 0.2 s.
  auto bounds = open_output(base.string() + ".bounds.csv");
  bounds << "time_s,trials,lower,upper\n";
  std::fprintf(stderr, "[catch] solve:%s\n", sarsop_progress_header().c_str());
  double printed = -1.0;
  const point_based_result r =
      solve(sarsop{.precision = req.precision, .timeout_s = req.timeout_s, .stop = cli::interrupt_stop(), .progress_interval_s = 0.0,
                   .progress =
                       [&bounds, &printed](const progress_report& q) {
                         bounds << q.elapsed_s << ',' << q.iteration << ',' << q.lower << ',' << q.upper << '\n';
                         if (printed < 0.0 || q.elapsed_s - printed >= 0.2) {
                           printed = q.elapsed_s;
                           std::fprintf(stderr, "[catch] solve:%s\n", sarsop_progress_line(q).c_str());
                         }
                       }},
            p);
  if (r.status == solver_status::interrupted) {
    char bounds_text[96];
    std::snprintf(bounds_text, sizeof bounds_text, "[%.6g, %.6g]", r.lower, r.upper);
    throw cli::interrupted("SARSOP stopped after " + std::to_string(r.iterations) + " trials with bounds " + bounds_text +
                           " at the start belief; no policy written");
  }
  write_appl_policy(r.policy, fs::path(base.string() + ".policy"));
  report["policy_time_s"] = r.time_s;
  report["solver"] = {{"algorithm", "sarsop"}, {"status", std::string(to_string(r.status))}, {"lower", r.lower},
                      {"upper", r.upper}, {"trials", r.iterations}, {"alpha_vectors", r.policy.size()}};
  std::fprintf(stderr, "[catch] solve: %s, bounds [%.6g, %.6g] in %.3f s\n", std::string(to_string(r.status)).c_str(),
               r.lower, r.upper, r.time_s);
  for (const char* key : {"catch_rate", "collision_rate", "steps_to_catch_mean", "steps_to_catch_median",
                          "dtmc_states", "dtmc_transitions"})
    report[key] = nullptr;
  // The policy as the agent runs it (belief updates, best vector), checked on its belief chain.
  stage("check", "P=? [ F \"unsafe\" ] under the POMDP policy, belief exploration up to " +
                     std::to_string(req.check_budget) + " beliefs");
  const policy_check_result c =
      check_policy(p, r.policy, pctl::parse("P=? [ F \"unsafe\" ]"), labels, {.budget = req.check_budget});
  report["p_collision"] = c.value;
  report["p_collision_error"] = c.error_bound;
  report["p_collision_lower"] = c.lower;
  report["p_collision_upper"] = c.upper;
  report["check_time_s"] = c.time_s;
  report["labels_file"] = base.filename().string() + ".labels";
  report["policy_check"] = {{"property", "P=? [ F \"unsafe\" ]"},
                            {"method", "belief exploration (check_policy)"},
                            {"budget", req.check_budget},
                            {"explored_beliefs", c.explored_beliefs},
                            {"frontier_beliefs", c.frontier_beliefs},
                            {"product_states", c.product_states},
                            {"product_transitions", c.product_transitions},
                            {"complete", c.complete},
                            {"stop", to_string(c.stop)},
                            {"memory_bytes", c.memory_bytes},
                            {"status", to_string(c.status)},
                            {"time_s", c.time_s}};
  std::fprintf(stderr, "[catch] check: P(F unsafe) in [%.6g, %.6g], %zu beliefs explored, %zu on the frontier (%.3f s)\n",
               c.lower, c.upper, c.explored_beliefs, c.frontier_beliefs, c.time_s);
  report["note"] = "a POMDP policy acts on beliefs: p_collision is bounded on its belief chain (policy_check); the "
                   "state simulator and the induced DTMC apply to MDP policies";
  return cli::ok;
}

int run(const catch_request& req) {
  const auto start = std::chrono::steady_clock::now();
  const task_config config = read_task_config(req.config);
  const std::string name = config.name.empty() ? fs::path(req.config).stem().string() : config.name;
  fs::create_directories(req.out);
  const fs::path base = fs::path(req.out) / name;
  nlohmann::json report{{"config", req.config}, {"name", name}, {"model", config.model}, {"protocol", config.protocol}};
  int status = cli::ok;
  with_task(config, [&](const auto& task) {
    using task_type = std::decay_t<decltype(task)>;
    stage("generate", "materialising " + std::to_string(task.num_states()) + " states x " +
                          std::to_string(task.num_actions()) + " actions");
    const auto gen_start = std::chrono::steady_clock::now();
    auto tables = materialise(task, {.names = true});
    const double domain_s = seconds_since(gen_start);
    report["states"] = tables.num_states();
    report["actions"] = tables.num_actions();
    report["transitions"] = tables.num_transitions();
    report["domain_time_s"] = domain_s;
    const bool models = req.model_files == "all";
    if (models) stage("generate", "writing " + base.filename().string() + ".pomdp and .pomdpx");
    report["model_files"] = models;
    if (req.model_files != "none") {
      stage("generate", "writing " + base.filename().string() + ".factored.pomdpx");
      write_pomdpx(catch_factored_pomdpx(task), fs::path(base.string() + ".factored.pomdpx"));
    }
    report["factored_model_file"] = req.model_files != "none";
    if constexpr (Pomdp<task_type>) {
      report["observations"] = tables.num_observations();
      if (models) {
        write_pomdp(tables, fs::path(base.string() + ".pomdp"));
        write_pomdpx(tables, fs::path(base.string() + ".pomdpx"));
      }
      {
        auto out = open_output(base.string() + ".labels");
        write_catch_labels(out, task);
      }
      status = run_pomdp(req, tables, catch_labels(task), base, report);
    } else {
      report["observations"] = tables.num_states();  // full observability: one observation per state
      if (models) {
        const sparse_pomdp full = fully_observable(tables);
        write_pomdp(full, fs::path(base.string() + ".pomdp"));
        write_pomdpx(tables, fs::path(base.string() + ".pomdpx"));
      }
      if constexpr (is_authors_task<task_type>)
        status = cli::run_authors(config, task, tables, base, req.steps ? req.steps : 1000, req.epsilon, report);
      else
        status = run_mdp(req, access(task, config, req.agent), tables, base, report, config);
    }
  });
  report["total_time_s"] = seconds_since(start);
  {
    auto out = open_output(base.string() + ".json");
    out << report.dump(2) << '\n';
  }
  if (req.json) {
    std::cout << report.dump(2) << '\n';
  } else {
    const auto num = [&](const char* k) { return report[k].is_number() ? report[k].get<double>() : std::nan(""); };
    std::printf("%s: %zu states, %zu actions, %zu observations; generated in %.3f s, planned in %.3f s\n", name.c_str(),
                report["states"].get<std::size_t>(), report["actions"].get<std::size_t>(),
                report["observations"].get<std::size_t>(), num("domain_time_s"), num("policy_time_s"));
    if (report.contains("p_collision_lower"))
      std::printf("P(collision) of the POMDP policy in [%.6g, %.6g] (%zu beliefs explored, %zu on the frontier, %.3f s)\n",
                  num("p_collision_lower"), num("p_collision_upper"),
                  report["policy_check"]["explored_beliefs"].get<std::size_t>(),
                  report["policy_check"]["frontier_beliefs"].get<std::size_t>(), num("check_time_s"));
    else if (report["p_collision"].is_number())
      std::printf("P(collision) = %.6g (DTMC %g states, %g transitions, %.3f s); simulated: catch %.4f, collision %s, "
                  "steps to catch mean %.3f, median %.1f\n",
                  num("p_collision"), num("dtmc_states"), num("dtmc_transitions"), num("check_time_s"),
                  num("catch_rate"),
                  report["collision_rate"].is_number() ? std::to_string(num("collision_rate")).c_str()
                                                       : "not tested (the authors' simulator)",
                  num("steps_to_catch_mean"), num("steps_to_catch_median"));
    std::printf("artefacts in %s\n", req.out.c_str());
  }
  return status;
}

const bool registered = dtplan::cli::register_command(
    {.name = "catch", .order = 70,
     .description = "The whole pipeline on one catch-task configuration: generate, solve, "
                    "check, simulate, and every artefact written",
     .setup = [](CLI::App& app) {
       auto r = std::make_shared<catch_request>();
       auto* cmd = app.add_subcommand("catch", "The whole pipeline on one catch-task configuration: generate, solve, "
                                               "check, simulate, and every artefact written");
       cmd->add_option("config", r->config, "task configuration (JSON)")->required()->check(CLI::ExistingFile);
       cmd->add_option("--out", r->out, "directory for the artefacts (default out)");
       cmd->add_option("--episodes", r->episodes, "simulated episodes (default 1000)")->check(CLI::Range(1, 100000000));
       cmd->add_option("--seed", r->seed, "simulation seed (default 1)");
       cmd->add_option("--agent", r->agent, "simulated agent: grid (default) or icub")->check(CLI::IsMember({"grid", "icub"}));
       cmd->add_option("--epsilon", r->epsilon, "the policy is unsafe when P(collision) > E (default 0.05)")
           ->check(CLI::Range(0.0, 1.0));
       cmd->add_option("--steps", r->steps,
                       "Figure 7a: P(collision within k steps) for k = 1..K (default 30; 1000 for the authors' protocol)");
       cmd->add_option("--timeout", r->timeout_s, "POMDP: solver time limit in seconds (default 60)");
       cmd->add_option("--precision", r->precision, "POMDP: target bound gap (default 1e-3)");
       cmd->add_option("--check-budget", r->check_budget,
                       "POMDP: beliefs the policy check expands at most (default 100000)")
           ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000'000}));
       cmd->add_option("--repair-iterations", r->repair_iterations,
                       "unsafe policy: rounds of the repair loop before constrained synthesis (default 10)");
       cmd->add_flag("--no-repair", r->no_repair, "unsafe policy: report it (exit 1) without repair or synthesis");
       cmd->add_option("--model-files", r->model_files,
                       "all (default): write NAME.pomdp, NAME.pomdpx (flat) and NAME.factored.pomdpx; factored: only "
                       "NAME.factored.pomdpx; none: none of them (the flat ones are large for noisy MDPs)")
           ->check(CLI::IsMember({"all", "factored", "none"}));
       cmd->add_flag("--json", r->json, "print the report as JSON");
       cmd->callback([r] { dtplan::cli::set_exit_status(run(*r)); });
     }});

}  // namespace cmd_catch
}  // namespace
