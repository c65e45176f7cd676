// Verifying POMDP policies (issue 17).
//
// check_policy/static_ball*: the static-ball POMDP of the paper's Figure 6 (404 states, 404
// observations, σ in grid steps), its SARSOP-like policy checked for P=? [ F "unsafe" ] by belief
// exploration (verify/check_policy.hpp) at a budget of beliefs, and its policy graph (merge
// tolerance 1e-9) checked as a finite-state controller on the product chain; beside it the MDP
// policy of the same task (full observability, value iteration) on its induced chain. The paper's
// static experiment has no human arm (then no state is unsafe and every bound is 0); the `_arm`
// rows consider the forearm as the moving-ball rows of Figure 6 do (problems/forearm_cylinder.hpp
// defaults, the same as examples/icub_catch/configs/fig6_pomdp_static_arm.json).
//
// check_policy/Hallway, check_policy/RockSample_5_5: benchmark models (DTPLAN_BENCHMARK_DATA,
// skipped when absent), planned here with the SARSOP-like solver (precision 1e-2, at most 20 s CPU),
// their policies checked for reaching the goal (Hallway: states 56-59, the rewarded goal
// location) or the exit state "st" (RockSample) at budgets of 10^3 to 10^5 beliefs. Args: order
// (0 most probable first, 1 breadth first), budget, memory cap in MB (0: none).
//
// Counters: explored_beliefs, frontier_beliefs, product_states, product_transitions of the checked
// chain, lower and upper bounds, exploration_s and check_s (the time is the check alone; planning
// is done once, before the timed loop), memory_mb (the exploration's own estimate), peak_rss_mb
// (the process's resident high-water mark during the row: reset through /proc/self/clear_refs
// before it, read from /proc/self/status VmHWM after; it includes the model and policy, ~0 when
// /proc is absent), stopped_by_memory.
#include <dtplan/io/cassandra.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_labels.hpp>
#include <dtplan/problems/static_ball.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>

namespace {

using namespace dtplan;

struct planned_static_ball {
  sparse_pomdp model;
  state_labels labels;
  alpha_vector_policy policy;
  real sarsop_gap = 0.0, sarsop_s = 0.0, mdp_policy_unsafe = 0.0;
};

// Planned once per (arm, σ): the timed loop checks only.
const planned_static_ball& static_ball(bool arm, int sigma) {
  static std::map<std::pair<bool, int>, planned_static_ball> cache;
  auto it = cache.find({arm, sigma});
  if (it != cache.end()) return it->second;
  auto p = static_ball_parameters();
  p.human = forearm_cylinder{.considered = arm};
  const pomdp<static_ball_task> task(p, observation_noise{.mu = 0.0, .sigma = static_cast<real>(sigma), .neighbours = 7});
  planned_static_ball out;
  out.model = materialise(task, {.names = true});
  out.labels = catch_labels(task);
  const auto planned = solve(sarsop{.precision = 1e-3, .timeout_s = 30.0, .cpu_time = true}, out.model);
  out.policy = planned.policy;
  out.sarsop_gap = planned.gap();
  out.sarsop_s = planned.time_s;
  const state_set unsafe = out.labels[0].second;
  const auto vi = solve(value_iteration{.epsilon = 1e-6}, out.model.as_mdp());
  const auto chain = induce(out.model.as_mdp(), vi.policy,
                            {state_label{"unsafe", [unsafe](state_index s) { return unsafe.contains(s); }}});
  out.mdp_policy_unsafe = check(chain, "P=? [ F \"unsafe\" ]").value;
  return cache.emplace(std::pair{arm, sigma}, std::move(out)).first->second;
}

// The resident high-water mark: reset before a row, read after it (Linux; 0 elsewhere).
void reset_peak_rss() {
  std::ofstream clear("/proc/self/clear_refs");
  if (clear) clear << "5";
}
double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0.0;
      status >> kb;
      return kb / 1024.0;
    }
    status.ignore(1 << 16, '\n');
  }
  return 0.0;
}

void set_counters(benchmark::State& state, const policy_check_result& r) {
  state.counters["explored_beliefs"] = static_cast<double>(r.explored_beliefs);
  state.counters["frontier_beliefs"] = static_cast<double>(r.frontier_beliefs);
  state.counters["product_states"] = static_cast<double>(r.product_states);
  state.counters["product_transitions"] = static_cast<double>(r.product_transitions);
  state.counters["lower"] = r.lower;
  state.counters["upper"] = r.upper;
  state.counters["exploration_s"] = r.exploration_s;
  state.counters["check_s"] = r.check_s;
  state.counters["memory_mb"] = static_cast<double>(r.memory_bytes) / (1024.0 * 1024.0);
  state.counters["stopped_by_memory"] = r.stop == exploration_stop::memory ? 1.0 : 0.0;
  state.SetLabel(r.complete ? "complete" : (r.stop == exploration_stop::memory ? "frontier, memory cap" : "frontier"));
}

// Args: arm (0/1), σ, budget.
void bm_static_ball(benchmark::State& state) {
  const planned_static_ball& b = static_ball(state.range(0) != 0, static_cast<int>(state.range(1)));
  const pctl::property unsafe = pctl::parse("P=? [ F \"unsafe\" ]");
  policy_check_result r;
  reset_peak_rss();
  for (auto _ : state) {
    r = check_policy(b.model, b.policy, unsafe, b.labels, {.budget = static_cast<std::size_t>(state.range(2))});
    benchmark::DoNotOptimize(r);  // the whole result: a register constraint on one double member garbled it (GCC 12)
  }
  state.counters["peak_rss_mb"] = peak_rss_mb();
  set_counters(state, r);
  // The policy graph as a controller, checked on the product chain (exact for the controller).
  const policy_graph g = make_policy_graph(b.model, b.policy, {.max_beliefs = static_cast<std::size_t>(state.range(2))});
  const policy_check_result fsc = check_controller(b.model, g.controller(), unsafe, b.labels);
  state.counters["states"] = static_cast<double>(b.model.num_states());
  state.counters["unsafe_states"] = static_cast<double>(b.labels[0].second.count());
  state.counters["sarsop_alphas"] = static_cast<double>(b.policy.size());
  state.counters["sarsop_gap"] = b.sarsop_gap;
  state.counters["graph_nodes"] = static_cast<double>(g.nodes.size());
  state.counters["graph_open"] = static_cast<double>(g.open_nodes());
  state.counters["fsc_product_states"] = static_cast<double>(fsc.product_states);
  state.counters["fsc_lower"] = fsc.lower;
  state.counters["fsc_upper"] = fsc.upper;
  state.counters["mdp_policy_unsafe"] = b.mdp_policy_unsafe;
}

struct planned_file {
  sparse_pomdp model;
  state_labels labels;
  alpha_vector_policy policy;
  real sarsop_gap = 0.0;
  std::string error;
};

const planned_file& benchmark_file(const std::string& file) {
  static std::map<std::string, planned_file> cache;
  if (auto it = cache.find(file); it != cache.end()) return it->second;
  planned_file out;
  const std::filesystem::path path = std::filesystem::path(DTPLAN_BENCHMARK_DATA) / file;
  if (!std::filesystem::exists(path)) {
    out.error = path.string() + " not found";
    return cache.emplace(file, std::move(out)).first->second;
  }
  out.model = read_pomdp(path);
  state_set target(out.model.num_states());
  if (file.find("Hallway") != std::string::npos) {
    for (state_index s = 56; s < 60; ++s) target.insert(s);
  } else {
    const auto& names = out.model.metadata().state_names;
    for (std::size_t s = 0; s < names.size(); ++s)
      if (names[s] == "st") target.insert(s);
  }
  out.labels = {{"target", std::move(target)}};
  const auto planned = solve(sarsop{.precision = 1e-2, .timeout_s = 20.0, .cpu_time = true}, out.model);
  out.policy = planned.policy;
  out.sarsop_gap = planned.gap();
  return cache.emplace(file, std::move(out)).first->second;
}

void bm_file_policy(benchmark::State& state, const std::string& file) {
  const planned_file& f = benchmark_file(file);
  if (!f.error.empty()) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  const pctl::property reach = pctl::parse("P=? [ F \"target\" ]");
  policy_check_result r;
  const policy_check_options options{
      .budget = static_cast<std::size_t>(state.range(1)),
      .max_memory_bytes = static_cast<std::size_t>(state.range(2)) * 1024 * 1024,
      .order = state.range(0) == 0 ? exploration_order::most_probable_first : exploration_order::breadth_first};
  reset_peak_rss();
  for (auto _ : state) {
    r = check_policy(f.model, f.policy, reach, f.labels, options);
    benchmark::DoNotOptimize(r);  // the whole result: a register constraint on one double member garbled it (GCC 12)
  }
  state.counters["peak_rss_mb"] = peak_rss_mb();
  set_counters(state, r);
  state.counters["states"] = static_cast<double>(f.model.num_states());
  state.counters["target_states"] = static_cast<double>(f.labels[0].second.count());
  state.counters["sarsop_alphas"] = static_cast<double>(f.policy.size());
  state.counters["sarsop_gap"] = f.sarsop_gap;
}

const bool registered = [] {
  benchmark::RegisterBenchmark("check_policy/static_ball", bm_static_ball)
      ->Args({0, 1, 100'000})
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("check_policy/static_ball_arm", bm_static_ball)
      ->Args({1, 1, 1'000})
      ->Args({1, 1, 100'000})
      ->Args({1, 2, 100'000})
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  for (const std::string file : {"pomdp/sarsop/Hallway.pomdp", "pomdp/rocksample-zmdp/RockSample_5_5.pomdp"})
    benchmark::RegisterBenchmark(("check_policy/" + std::filesystem::path(file).stem().string()).c_str(), bm_file_policy,
                                 file)
        ->Args({0, 1'000, 0})
        ->Args({0, 10'000, 0})
        ->Args({0, 100'000, 0})
        ->Args({1, 10'000, 0})
        ->Args({1, 100'000, 0})
        ->Args({0, 100'000, 512})
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
