// paper_tables [CONFIG_DIR] [--out DIR] [--episodes N] [--agent grid|icub|both] [--pomdp-timeout S]
//              [--bounds-model M.pomdp]... [--pomdp-checks-only]
//
// The paper's Figure 6 and Figure 7 reproduced: every Figure 6 row (examples/icub_catch/
// configs/fig6_*.json) generated, planned and simulated, printed beside the paper's figures
// with the speed-up as a ratio (paper time / dtplan time, both wall-clock; the paper's on its
// 2017 machine with APPL). Steps to catch come from the continuous-space simulator with the
// iCub agent (the left arm v1, torso free, by inverse kinematics: the paper's Agent
// Controller) and with the grid agent (the model's ideal controller) side by side (--agent
// both, the default). Figure 7: P(reaching an unsafe state) for each σ of the arm rows,
// for the policy planned at σ and for policies planned at one σ and checked at another, the
// bounded probabilities P(F<=k unsafe) (Figure 7a's curves), and the induced DTMC's states,
// transitions and build time beside Figure 7b. Writes DIR/paper_tables.json and
// DIR/fig7a.csv (k, log10 k, sigma, p) for scripts/plot_safety.py, the trade-off curve of
// constrained synthesis (max reward s.t. P(F unsafe) <= eps, for a grid of eps) as DIR/tradeoff.csv
// (sigma, epsilon, reward, risk, status) for scripts/plot_tradeoff.py, and the SARSOP-like solver's
// bounds at b0 after every trial (time_s, trials, lower, upper) of the static-ball POMDP as
// DIR/fig6_pomdp_static.bounds.csv, and of each --bounds-model file as DIR/STEM.bounds.csv, for
// scripts/plot_pomdp_bounds.py. Not a Google Benchmark: one run, wall-clock seconds.
//
// Then the POMDP policies checked (fig6_pomdp_static_arm, fig6_pomdp_moving_arm: the human arm, the
// hand sensed with noise, and for the moving ball its sample too): each SARSOP-like policy's
// P(F unsafe) bounded on its belief chain (verify/check_policy.hpp) beside the MDP policy of the
// same task, in paper_tables.json under "pomdp_policy_checks"; --pomdp-checks-only runs this part
// alone and writes DIR/pomdp_checks.json.
//
// First, the authors' protocol (configs authors_*.json, problems/authors_protocol.hpp) against
// the paper number for number: states, actions, steps to catch as their simulator counted them,
// the chain their model checker was given (PRISM's count of its (s, f) pairs, P(F f)) and its
// Figure 7b rows; DIR/fig7a_authors.csv (k, log10_k, mu, sigma, p_unsafe) for k = 1..1000, drawn
// beside dtplan's model by scripts/plot_fig7a.py.
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/task_config.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/authors_protocol.hpp>
#include <dtplan/problems/catch_labels.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/sim.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/pctl_parser.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace dtplan;
namespace fs = std::filesystem;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct paper_row {
  const char* file;
  const char* label;
  double domain_s, policy_s;
  const char* steps;  // "7", "fail", "-"
};

// Figure 6 of the paper.
const paper_row paper_rows[] = {
    {"fig6_free_nonoise", "Collision free: moving ball, no noise", 0.19, 6.92, "7"},
    {"fig6_free_s1", "Collision free: moving ball, sigma_1", 1.71, 538.48, "9"},
    {"fig6_free_s2", "Collision free: moving ball, sigma_2", 1.88, 537.65, "11"},
    {"fig6_free_s3", "Collision free: moving ball, sigma_3", 1.65, 537.73, "19"},
    {"fig6_arm_s1", "Collision: moving ball, sigma_1", 1.76, 540.96, "8"},
    {"fig6_arm_s2", "Collision: moving ball, sigma_2", 1.76, 545.52, "11"},
    {"fig6_arm_s3", "Collision: moving ball, sigma_3", 1.76, 538.39, "fail"},
    {"fig6_pomdp_static", "POMDP static ball: 404 states, 404 observations", 3.19, 84639.0, "-"},
};

// Figure 7b of the paper: DTMC states, transitions, PRISM model generation time (s).
const double paper_dtmc_build_s[] = {2294.061, 2351.027, 2918.313};
const double paper_unsafe_level[] = {0.36, 0.48, 0.51};  // Figure 7a's plateaus, read off the plot

// The authors' protocol: the rows of the paper's Figure 6 in their configurations.
struct authors_row {
  const char* file;
  const char* paper_steps;
  double paper_unsafe;  // Figure 7a's plateau at the row's sigma (arm rows), NAN elsewhere
};
const authors_row authors_rows[] = {
    {"authors_free_nonoise", "7", NAN}, {"authors_free_s1", "9", NAN}, {"authors_free_s2", "11", NAN},
    {"authors_free_s3", "19", NAN},     {"authors_arm_s1", "8", 0.36}, {"authors_arm_s2", "11", 0.48},
    {"authors_arm_s3", "fail", 0.51},
    // The facts file's reading, with the z bump in the domain: not what the authors' checker was given.
    {"authors_bump_arm_s1", "8", NAN},
};

// SARSOP (pomdpsol) on the factored POMDPX of each configuration, from the summary that
// benchmarks/sarsop_factored.sh writes (its raw outputs beside it): the like-for-like replacement
// of the paper's "pi Gen. Time" (APPL on the authors' POMDPX). Returns the rows as JSON.
nlohmann::json print_sarsop_factored(const fs::path& summary) {
  nlohmann::json rows = nlohmann::json::array();
  std::ifstream in(summary);
  if (!in) {
    std::printf("\nSARSOP on the factored POMDPX: %s not found (run bash benchmarks/sarsop_factored.sh)\n",
                summary.string().c_str());
    return rows;
  }
  std::printf("\nSARSOP (APPL pomdpsol, CPU s, target gap 1e-3) on the factored POMDPX beside the paper's pi Gen. Time, "
              "from %s\n%-22s %6s %8s | %8s %8s %8s %10s %10s %9s | %8s %9s | %10s\n",
              summary.string().c_str(), "config", "states", "file MB", "load", "solve", "process", "L(b0)", "U(b0)",
              "end", "dtplan", "dtplan/U", "paper pi");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, '\t');) f.push_back(x);
    if (f.size() < 18) continue;
    const std::string& name = f[0];
    std::string paper_name = name.rfind("authors_", 0) == 0 ? "fig6_" + name.substr(8) : name;
    double paper = NAN;
    for (const paper_row& r : paper_rows)
      if (paper_name == r.file) paper = r.policy_s;
    const auto num = [](const std::string& x) { return x.empty() || x == "nan" ? NAN : std::stod(x); };
    std::printf("%-22s %6s %8.2f | %8.2f %8.2f %8.2f %10.6g %10.6g %9s | %8.3f %9.6g | %10.2f\n", name.c_str(), f[1].c_str(),
                num(f[2]) / 1e6, num(f[5]), num(f[7]), num(f[11]), num(f[8]), num(f[9]), f[10].c_str(), num(f[13]),
                num(f[15]), paper);
    rows.push_back({{"config", name}, {"states", num(f[1])}, {"bytes", num(f[2])}, {"sarsop_load_s", num(f[5])},
                    {"sarsop_solve_s", num(f[7])}, {"sarsop_process_cpu_s", num(f[11])}, {"sarsop_lower", num(f[8])},
                    {"sarsop_upper", num(f[9])}, {"sarsop_end", f[10]}, {"dtplan_solve_s", num(f[13])},
                    {"dtplan_lower", num(f[14])}, {"dtplan_upper", num(f[15])}, {"paper_policy_s", paper}});
  }
  std::printf("load: SARSOP's parse and setup; solve: its last progress line's time; process: its whole run (GNU time "
              "user + sys); dtplan: its SARSOP-like solver on the same file (solve, wall clock)\n");
  return rows;
}

// Runs the authors' rows; prints their table; fills the JSON and the curve file.
nlohmann::json run_authors_protocol(const fs::path& dir, const fs::path& out) {
  std::printf("The authors' protocol (their develop branch: a static ball in the MDP, state rewards in cm, their simulator "
              "and the chain their model checker was given), against the paper\n");
  std::printf("%-22s %7s %4s | %7s %5s | %6s %6s | %9s %9s | %8s %8s | %8s\n", "row", "states", "acts", "steps", "(p)",
              "dtmc", "trans", "(p)", "", "P(F f)", "(p)", "plan");
  nlohmann::json rows = nlohmann::json::array();
  std::ofstream curve(out / "fig7a_authors.csv");
  curve << "k,log10_k,mu,sigma,p_unsafe,row\n";
  for (const authors_row& row : authors_rows) {
    const fs::path file = dir / (std::string(row.file) + ".json");
    if (!fs::exists(file)) throw error({.message = "the authors' configuration is missing", .where = source_location{file.string()}});
    const task_config c = read_task_config(file);
    with_task(c, [&](const auto& task) {
      if constexpr (is_authors_task<std::decay_t<decltype(task)>>) {
        const sparse_mdp m = materialise(task);
        const mdp_solution sol = plan_authors(m);
        const authors_simulation_result sim = simulate_authors(
            task, sol.policy,
            {.start = static_cast<state_index>(c.start_state.value_or(task.initial_state())), .loop = c.simulator.loop});
        const authors_chain_options o{.initial = static_cast<state_index>(c.check.initial_state), .mu = c.check.mu,
                                      .sigma = c.check.sigma};
        const authors_chain_result chain = authors_chain(task, sol.policy, o);
        const real p = check(chain.chain, "P=? [ F \"unsafe\" ]").value;
        const std::vector<real> by_k = authors_bounded_curve(chain, 1000);
        for (std::size_t k = 1; k <= 1000; ++k)
          curve << k << ',' << std::log10(static_cast<double>(k)) << ',' << o.mu << ',' << o.sigma << ',' << by_k[k - 1]
                << ',' << row.file << '\n';
        std::printf("%-22s %7zu %4zu | %7s %5s | %6zu %6zu | %9s %9s | %8.4f %8s | %7.3fs\n", row.file,
                    std::size_t{m.num_states()}, std::size_t{m.num_actions()}, sim.reached ? std::to_string(sim.steps).c_str() : "fail", row.paper_steps,
                    chain.states, chain.transitions, "140/501", "", p,
                    std::isnan(row.paper_unsafe) ? "-" : std::to_string(row.paper_unsafe).substr(0, 4).c_str(), sol.time_s);
        nlohmann::json chains = nlohmann::json::array();
        for (const authors_chain_row& r : authors_figure7b(task, sol.policy, o))
          chains.push_back({{"mu", r.mu}, {"sigma", r.sigma}, {"states", r.states}, {"transitions", r.transitions},
                            {"build_time_s", r.build_time_s}, {"p_unsafe", r.p_unsafe}});
        rows.push_back({{"row", row.file}, {"states", m.num_states()}, {"actions", m.num_actions()},
                        {"steps_to_catch", sim.reached ? nlohmann::json(sim.steps) : nlohmann::json(nullptr)},
                        {"paper_steps", row.paper_steps}, {"dtmc_states", chain.states},
                        {"dtmc_transitions", chain.transitions}, {"p_unsafe", p},
                        {"paper_p_unsafe", std::isnan(row.paper_unsafe) ? nlohmann::json(nullptr) : nlohmann::json(row.paper_unsafe)},
                        {"check_sigma", o.sigma}, {"policy_time_s", sol.time_s}, {"figure7b", chains}});
      }
    });
  }
  std::printf("(paper: 140 states and 501 transitions at every sigma; P(F f) levelling off near 0.36, 0.48, 0.51)\n");
  // Figure 7b on the authors' protocol: the arm_s1 policy checked at each (mu, sigma), as the paper's table.
  std::printf("\nFigure 7b on the authors' protocol (the authors_arm_s1 policy)\n%5s %6s %8s %11s %12s %14s %9s\n", "mu",
              "sigma", "states", "transitions", "P(F f)", "build (paper)", "build");
  const double paper_build[] = {NAN, 2294.061, 2351.027, 2918.313, NAN, NAN, NAN, NAN};
  for (const auto& r : rows)
    if (r["row"].get<std::string>() == "authors_arm_s1") {
      std::size_t i = 0;
      for (const auto& e : r["figure7b"]) {
        std::printf("%5g %6g %8zu %11zu %12.4f %13.3fs %8.5fs\n", e["mu"].get<double>(), e["sigma"].get<double>(),
                    e["states"].get<std::size_t>(), e["transitions"].get<std::size_t>(), e["p_unsafe"].get<double>(),
                    paper_build[i++], e["build_time_s"].get<double>());
      }
    }
  std::printf("(paper: 140 states and 501 transitions; the paper's build time is PRISM's symbolic construction of the "
              "generated module, dtplan's the explicit chain: not the same work)\n\n");
  return rows;
}

struct arm_model {
  sparse_mdp m;
  deterministic_policy pi;
  state_set unsafe, goal;
  double sigma = 0.0;
};

struct measured {
  std::size_t states = 0, actions = 0, observations = 0;
  double domain_s = 0.0, policy_s = 0.0;
  task_simulation_result sim, sim_icub;  // grid agent, iCub agent
  task_simulation_options sim_options;
  bool simulated = false, simulated_icub = false;
  std::string solver_status;
  double lower = NAN, upper = NAN;
};

real metres_per_sample(const task_config& c) { return c.trajectory.type == "line" ? std::abs(c.trajectory.velocity) : 0.02; }

// Writes the solver's bounds at b0 at every progress report (interval 0: after every trial).
progress_callback bounds_writer(std::ofstream& out) {
  out.precision(12);
  out << "time_s,trials,lower,upper\n";
  return [&out](const progress_report& r) {
    out << r.elapsed_s << ',' << r.iteration << ',' << r.lower << ',' << r.upper << '\n';
  };
}

std::string machine() {
  std::string cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return std::string(date) + ", " + cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

// The POMDP policies checked (issue 17): for each POMDP configuration with the human arm, the
// SARSOP-like policy (gap 1e-3 within the POMDP timeout) checked for P(F unsafe) as the agent
// runs it (verify/check_policy.hpp: belief exploration up to 10^5 beliefs, sound lower and upper
// bounds), beside the MDP policy of the same task fully observed (value iteration, ε = 1e-6, its
// induced chain). Configurations absent from DIR are skipped with a line saying so.
const char* const pomdp_check_rows[][2] = {
    {"fig6_pomdp_static_arm", "POMDP static ball + arm (hand sensed, sigma 1)"},
    {"fig6_pomdp_moving_arm", "POMDP moving ball + arm (hand and ball sample sensed)"},
};

nlohmann::json print_pomdp_checks(const fs::path& dir, double pomdp_timeout) {
  nlohmann::json rows = nlohmann::json::array();
  std::printf("\nPOMDP policies checked: P(F unsafe) of the SARSOP-like policy on its belief chain (sound bounds, 10^5 "
              "beliefs) beside the MDP policy of the same task\n%-52s %6s %6s | %8s %10s %10s | %10s %10s %8s %8s | %9s\n",
              "row", "states", "obs", "plan s", "L(b0)", "U(b0)", "P lower", "P upper", "beliefs", "check s", "MDP P");
  for (const auto& row : pomdp_check_rows) {
    // Named copies, not structured bindings: clang 14 cannot capture those in the lambda below.
    const char* const file = row[0];
    const char* const label = row[1];
    const fs::path path = dir / (std::string(file) + ".json");
    if (!fs::exists(path)) {
      std::printf("%-52s skipped: %s not found\n", label, path.string().c_str());
      continue;
    }
    std::fprintf(stderr, "[paper_tables] %s\n", file);
    const task_config c = read_task_config(path);
    with_task(c, [&](const auto& task) {
      using task_type = std::decay_t<decltype(task)>;
      if constexpr (Pomdp<task_type>) {
        const sparse_pomdp m = materialise(task, {.names = true});
        const point_based_result s = solve(sarsop{.precision = 1e-3, .timeout_s = pomdp_timeout}, m);
        const state_labels labels = catch_labels(task);
        const policy_check_result r = check_policy(m, s.policy, pctl::parse("P=? [ F \"unsafe\" ]"), labels, {.budget = 100'000});
        const auto underlying = materialise(task.underlying());
        const mdp_solution vi = solve(value_iteration{.epsilon = 1e-6}, underlying);
        auto chain = induce(underlying, vi.policy);
        chain.add_label("unsafe", labels[0].second);
        const real mdp_unsafe = check(chain, "P=? [ F \"unsafe\" ]").value;
        std::printf("%-52s %6zu %6zu | %8.2f %10.6g %10.6g | %10.6g %10.6g %8zu %8.2f | %9.6g\n", label,
                    std::size_t{m.num_states()}, std::size_t{m.num_observations()}, s.time_s, s.lower, s.upper, r.lower, r.upper, r.explored_beliefs, r.time_s,
                    mdp_unsafe);
        rows.push_back({{"row", file},
                        {"label", label},
                        {"states", m.num_states()},
                        {"observations", m.num_observations()},
                        {"unsafe_states", labels[0].second.count()},
                        {"policy_time_s", s.time_s},
                        {"solver_status", std::string(to_string(s.status))},
                        {"pomdp_bounds", {s.lower, s.upper}},
                        {"alpha_vectors", s.policy.size()},
                        {"p_unsafe_lower", r.lower},
                        {"p_unsafe_upper", r.upper},
                        {"explored_beliefs", r.explored_beliefs},
                        {"frontier_beliefs", r.frontier_beliefs},
                        {"product_states", r.product_states},
                        {"product_transitions", r.product_transitions},
                        {"check_complete", r.complete},
                        {"check_time_s", r.time_s},
                        {"mdp_p_unsafe", mdp_unsafe},
                        {"mdp_policy_time_s", vi.time_s}});
      } else {
        std::printf("%-52s skipped: %s is not a POMDP configuration\n", label, path.string().c_str());
      }
    });
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path dir = "examples/icub_catch/configs", out = "out";
  std::size_t episodes = 1000, steps = 30;
  std::string agent = "both";
  double pomdp_timeout = 60.0;
  std::vector<fs::path> bounds_models;
  bool pomdp_checks_only = false;
  fs::path sarsop_summary = "benchmarks/results/2026-12-18/sarsop_factored/summary.tsv";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "paper_tables: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--out") out = value();
    else if (a == "--episodes") episodes = std::stoul(value());
    else if (a == "--agent") agent = value();
    else if (a == "--pomdp-timeout") pomdp_timeout = std::stod(value());
    else if (a == "--bounds-model") bounds_models.emplace_back(value());
    else if (a == "--sarsop-results") sarsop_summary = value();
    else if (a == "--pomdp-checks-only") pomdp_checks_only = true;
    else if (a == "--help" || a == "-h") {
      std::printf("paper_tables [CONFIG_DIR] [--out DIR] [--episodes N] [--agent grid|icub|both] [--pomdp-timeout S] "
                  "[--bounds-model M.pomdp]... [--sarsop-results SUMMARY.tsv] [--pomdp-checks-only]\n");
      return 0;
    } else dir = a;
  }
  if (agent != "grid" && agent != "icub" && agent != "both") {
    std::fprintf(stderr, "paper_tables: --agent is grid, icub or both\n");
    return 2;
  }
  fs::create_directories(out);
  try {
    if (pomdp_checks_only) {
      const nlohmann::json checks = print_pomdp_checks(dir, pomdp_timeout);
      std::ofstream(out / "pomdp_checks.json") << nlohmann::json{{"machine", machine()}, {"pomdp_policy_checks", checks}}.dump(2)
                                                << '\n';
      std::printf("\nwritten: %s\n", (out / "pomdp_checks.json").string().c_str());
      return 0;
    }
    const nlohmann::json authors = run_authors_protocol(dir, out);
    std::map<std::string, measured> results;
    std::vector<arm_model> arms;
    for (const paper_row& row : paper_rows) {
      const fs::path file = dir / (std::string(row.file) + ".json");
      if (!fs::exists(file)) {
        std::fprintf(stderr, "paper_tables: %s not found (give the configuration directory as the first argument)\n",
                     file.string().c_str());
        return 2;
      }
      std::fprintf(stderr, "[paper_tables] %s\n", row.file);
      const task_config c = read_task_config(file);
      measured& r = results[row.file];
      with_task(c, [&](const auto& task) {
        using task_type = std::decay_t<decltype(task)>;
        const auto t0 = std::chrono::steady_clock::now();
        auto tables = materialise(task);
        r.domain_s = since(t0);
        r.states = tables.num_states();
        r.actions = tables.num_actions();
        if constexpr (Pomdp<task_type>) {
          r.observations = tables.num_observations();
          std::ofstream bounds(out / (std::string(row.file) + ".bounds.csv"));
          const point_based_result s = solve(sarsop{.precision = 1e-3, .timeout_s = pomdp_timeout,
                                                    .progress_interval_s = 0.0, .progress = bounds_writer(bounds)},
                                             tables);
          r.policy_s = s.time_s;
          r.solver_status = std::string(to_string(s.status));
          r.lower = s.lower;
          r.upper = s.upper;
        } else {
          const mdp_solution s = solve(value_iteration{.epsilon = 1e-6}, tables);
          r.policy_s = s.time_s;
          r.solver_status = std::string(to_string(s.status));
          task_simulation_options o;
          o.episodes = episodes;
          o.seed = 1;
          o.sigma = c.simulator.noise_given ? c.simulator.sigma_m : c.noise.sigma * metres_per_sample(c);
          o.loop = c.simulator.loop;
          r.sim_options = o;
          if (agent != "icub") {
            r.sim = simulate(task, grid_agent{}, s.policy, o);
            r.simulated = true;
          }
          if (agent != "grid") {
            const icub_agent a = make_icub_agent(c.controller.arm == "right" ? arm_side::right : arm_side::left,
                                                 parse_icub_version(c.controller.version));
            const auto t1 = std::chrono::steady_clock::now();
            r.sim_icub = simulate(task, a, s.policy, o);
            std::fprintf(stderr, "[paper_tables]   iCub agent: %zu episodes in %.1f s\n", episodes, since(t1));
            r.simulated_icub = true;
          }
          if (c.human.enabled) {
            arm_model am{.m = {}, .pi = s.policy, .unsafe = state_set(tables.num_states()),
                         .goal = state_set(tables.num_states()), .sigma = c.noise.sigma};
            for (state_index x = 0; x < tables.num_states(); ++x) {
              if (task.is_unsafe(x)) am.unsafe.insert(x);
              if (task.is_goal(x)) am.goal.insert(x);
            }
            am.m = std::move(tables);
            arms.push_back(std::move(am));
          }
        }
      });
    }

    // ---- Figure 6
    std::printf("\nFigure 6 (paper beside dtplan; %s; simulated over %zu episodes: steps to catch mean and median, "
                "catch and collision rates, with the iCub agent and the grid agent)\n",
                machine().c_str(), episodes);
    std::printf("%-48s %7s %4s | %8s %8s %7s | %9s %9s %8s | %5s | %-27s | %-27s\n", "", "", "", "", "", "", "", "",
                "", "paper", "iCub agent (arm, IK)", "grid agent (ideal)");
    std::printf("%-48s %7s %4s | %8s %8s %7s | %9s %9s %8s | %5s | %6s %6s %6s %6s | %6s %6s %6s %6s\n", "row",
                "states", "acts", "gen(p)", "gen", "ratio", "plan(p)", "plan", "ratio", "steps", "mean", "median",
                "catch", "coll", "mean", "median", "catch", "coll");
    nlohmann::json j6 = nlohmann::json::array();
    const auto cells = [](bool have, const task_simulation_result& sim) {
      char buf[96] = "";
      if (!have) {
        std::snprintf(buf, sizeof buf, "%6s %6s %6s %6s", "-", "-", "-", "-");
        return std::string(buf);
      }
      const auto& st = sim.steps_to_catch;
      char mean[16] = "fail", median[16] = "-";
      if (st.count) std::snprintf(mean, sizeof mean, "%.2f", st.mean), std::snprintf(median, sizeof median, "%.0f", st.median);
      std::snprintf(buf, sizeof buf, "%6s %6s %6.3f %6.3f", mean, median, sim.catch_rate, sim.collision_rate);
      return std::string(buf);
    };
    const auto sim_json = [](const task_simulation_result& sim) {
      const auto& st = sim.steps_to_catch;
      return nlohmann::json{
          {"catch_rate", sim.catch_rate},
          {"collision_rate", sim.collision_rate},
          {"censored", sim.censored},
          {"step_limited", sim.misses - sim.censored},
          {"steps_to_catch_mean", st.count ? nlohmann::json(st.mean) : nlohmann::json(nullptr)},
          {"steps_to_catch_median", st.count ? nlohmann::json(st.median) : nlohmann::json(nullptr)},
          {"steps_to_catch_mean_95",
           st.count ? nlohmann::json({st.mean_interval.lower, st.mean_interval.upper}) : nlohmann::json(nullptr)},
          {"simulation_time_s", sim.time_s}};
    };
    for (const paper_row& row : paper_rows) {
      const measured& r = results[row.file];
      // The static-ball POMDP is a reconstruction (a box chosen to give 404 states, deterministic rows), not
      // the paper's model: no ratio against its times (benchmarks/compare_peers.sh runs SARSOP on this file).
      const bool same_model = r.observations == 0;
      char domain_ratio[16] = "-", policy_ratio[16] = "-";
      if (same_model) {
        std::snprintf(domain_ratio, sizeof domain_ratio, "%.0fx", row.domain_s / r.domain_s);
        std::snprintf(policy_ratio, sizeof policy_ratio, "%.0fx", row.policy_s / r.policy_s);
      }
      std::printf("%-48s %7zu %4zu | %7.2fs %7.4fs %7s | %8.2fs %8.4fs %8s | %5s | %s | %s\n", row.label,
                  r.states, r.actions, row.domain_s, r.domain_s, domain_ratio, row.policy_s, r.policy_s,
                  policy_ratio, row.steps, cells(r.simulated_icub, r.sim_icub).c_str(), cells(r.simulated, r.sim).c_str());
      nlohmann::json e{{"row", row.file},          {"label", row.label},
                       {"states", r.states},       {"actions", r.actions},
                       {"observations", r.observations},
                       {"paper_domain_time_s", row.domain_s}, {"domain_time_s", r.domain_s},
                       {"domain_speedup", same_model ? nlohmann::json(row.domain_s / r.domain_s) : nlohmann::json(nullptr)},
                       {"paper_policy_time_s", row.policy_s}, {"policy_time_s", r.policy_s},
                       {"policy_speedup", same_model ? nlohmann::json(row.policy_s / r.policy_s) : nlohmann::json(nullptr)},
                       {"solver_status", r.solver_status},
                       {"paper_steps", row.steps}};
      if (r.simulated || r.simulated_icub) e["sigma_m"] = r.sim_options.sigma;
      // The top-level simulation keys are the grid agent's when it ran (as before), else the iCub
      // agent's; "grid" and "icub" hold each.
      if (r.simulated || r.simulated_icub) {
        const nlohmann::json top = sim_json(r.simulated ? r.sim : r.sim_icub);  // named: items() refers to it
        for (const auto& [k, v] : top.items()) e[k] = v;
      }
      if (r.simulated) e["grid"] = sim_json(r.sim);
      if (r.simulated_icub) e["icub"] = sim_json(r.sim_icub);
      if (!r.simulated && !r.simulated_icub) e["pomdp_bounds"] = {r.lower, r.upper};
      j6.push_back(e);
    }
    const measured& pomdp = results["fig6_pomdp_static"];
    std::printf("POMDP: %s, bounds at b0 [%.6g, %.6g]\n", pomdp.solver_status.c_str(), pomdp.lower, pomdp.upper);

    // ---- Figure 7
    std::printf("\nFigure 7: P(reaching an unsafe state), policy planned at sigma (rows) checked at sigma' (columns), "
                "with the human arm\n%-22s", "planned \\ checked");
    for (const auto& a : arms) std::printf(" %10s", ("sigma=" + std::to_string(static_cast<int>(a.sigma))).c_str());
    std::printf(" %12s\n", "paper (7a)");
    nlohmann::json cross = nlohmann::json::array();
    std::vector<real> own(arms.size(), NAN);
    for (std::size_t i = 0; i < arms.size(); ++i) {
      std::printf("%-22s", ("sigma=" + std::to_string(static_cast<int>(arms[i].sigma))).c_str());
      for (std::size_t k = 0; k < arms.size(); ++k) {
        auto chain = induce(arms[k].m, arms[i].pi);
        chain.add_label("unsafe", arms[k].unsafe);
        const real p = check(chain, "P=? [ F \"unsafe\" ]").value;
        if (i == k) own[i] = p;
        std::printf(" %10.4f", p);
        cross.push_back({{"planned_sigma", arms[i].sigma}, {"checked_sigma", arms[k].sigma}, {"p_unsafe", p}});
      }
      std::printf(" %12.2f\n", i < 3 ? paper_unsafe_level[i] : NAN);
    }
    std::printf("\nFigure 7b: the induced DTMC (states reachable from the start)\n%5s %5s %8s %11s %14s %14s %9s\n",
                "mean", "sigma", "states", "transitions", "build (paper)", "build+check", "ratio");
    nlohmann::json j7b = nlohmann::json::array();
    std::ofstream curve(out / "fig7a.csv");
    curve << "k,log10_k,sigma,p_unsafe\n";
    for (std::size_t i = 0; i < arms.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      auto chain = induce(arms[i].m, arms[i].pi);
      chain.add_label("unsafe", arms[i].unsafe);
      std::vector<bool> seen(chain.num_states(), false);
      std::vector<state_index> stack{arms[i].m.initial_state()};
      seen[stack[0]] = true;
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
      const real p = check(chain, "P=? [ F \"unsafe\" ]").value;
      const double build_s = since(t0);
      (void)p;
      const double paper = i < 3 ? paper_dtmc_build_s[i] : NAN;
      std::printf("%5d %5d %8zu %11zu %13.3fs %13.5fs %8.0fx\n", 0, static_cast<int>(arms[i].sigma), states, transitions,
                  paper, build_s, paper / build_s);
      j7b.push_back({{"sigma", arms[i].sigma}, {"states", states}, {"transitions", transitions}, {"time_s", build_s},
                     {"paper_states", 140}, {"paper_transitions", 501}, {"paper_time_s", paper}});
      for (std::size_t k = 1; k <= 1000; k = k < 10 ? k + 1 : k < 100 ? k + 5 : k + 50) {
        const real pk = check(chain, "P=? [ F<=" + std::to_string(k) + " \"unsafe\" ]").value;
        curve << k << ',' << std::log10(static_cast<double>(k)) << ',' << arms[i].sigma << ',' << pk << '\n';
      }
    }
    (void)steps;
    std::printf("(paper: 140 states, 501 transitions for every sigma)\n");

    // ---- The trade-off of constrained synthesis: the best expected reward (undiscounted, from the
    // start) of a policy whose checked P(F unsafe) is at most epsilon.
    std::printf("\nConstrained synthesis: max reward subject to P(F unsafe) <= epsilon (checked risk in brackets)\n%-8s",
                "sigma");
    const real tradeoff_epsilons[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5};
    for (real e : tradeoff_epsilons) std::printf(" %16s", ("eps=" + std::to_string(e).substr(0, 4)).c_str());
    std::printf("\n");
    std::ofstream tradeoff(out / "tradeoff.csv");
    tradeoff << "sigma,epsilon,reward,risk,status\n";
    tradeoff.precision(10);
    nlohmann::json jt = nlohmann::json::array();
    for (const arm_model& a : arms) {
      std::fprintf(stderr, "[paper_tables] trade-off curve, sigma %g\n", a.sigma);
      const auto curve = tradeoff_curve(a.m, a.unsafe, tradeoff_epsilons);
      std::printf("%-8g", a.sigma);
      for (const tradeoff_point& pt : curve) {
        char cell[32];
        if (pt.status == constrained_status::infeasible) std::snprintf(cell, sizeof cell, "infeasible");
        else std::snprintf(cell, sizeof cell, "%.3f [%.3f]", pt.reward, pt.risk);
        std::printf(" %16s", cell);
        tradeoff << a.sigma << ',' << pt.epsilon << ',' << pt.reward << ',' << pt.risk << ',' << to_string(pt.status)
                 << '\n';
        jt.push_back({{"sigma", a.sigma}, {"epsilon", pt.epsilon}, {"reward", pt.reward}, {"risk", pt.risk},
                      {"status", to_string(pt.status)}});
      }
      std::printf("\n");
    }
    const nlohmann::json sarsop_rows = print_sarsop_factored(sarsop_summary);
    const nlohmann::json pomdp_checks = print_pomdp_checks(dir, pomdp_timeout);
    nlohmann::json all{{"machine", machine()}, {"episodes", episodes}, {"agent", agent}, {"figure6", j6},
                       {"sarsop_factored", sarsop_rows}, {"pomdp_policy_checks", pomdp_checks},
                       {"figure7_cross", cross}, {"figure7b", j7b}, {"tradeoff", jt}, {"authors", authors}};
    std::ofstream(out / "paper_tables.json") << all.dump(2) << '\n';
    for (const fs::path& model : bounds_models) {
      const sparse_pomdp pm = read_pomdp(model);
      const fs::path file = out / (model.stem().string() + ".bounds.csv");
      std::ofstream bounds(file);
      const point_based_result s = solve(sarsop{.precision = 1e-3, .timeout_s = pomdp_timeout,
                                                .progress_interval_s = 0.0, .progress = bounds_writer(bounds)},
                                         pm);
      std::printf("%s: SARSOP-like solver %s, bounds at b0 [%.6g, %.6g] after %zu trials in %.4f s -> %s\n",
                  model.filename().string().c_str(), std::string(to_string(s.status)).c_str(), s.lower, s.upper,
                  s.iterations, s.time_s, file.string().c_str());
    }
    std::printf("\nwritten: %s, %s, %s\n", (out / "paper_tables.json").string().c_str(), (out / "fig7a.csv").string().c_str(),
                (out / "tradeoff.csv").string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "paper_tables: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
