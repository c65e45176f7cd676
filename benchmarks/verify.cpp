// Verification benchmarks: PRISM's exported benchmark DTMCs loaded and checked (beside PRISM's
// own figures from facts/prism.md, explicit engine, imported files), and the paper-sized
// policy-induced DTMC (140 states, 501 transitions) built from a policy and checked.
//
// Counters: value and error_bound (dtplan's guaranteed bound), prism_s (PRISM's time for the
// same work on a machine of this kind) and speedup = prism_s / dtplan's mean time.
#include <dtplan/io/prism.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace dtplan;
using clock_type = std::chrono::steady_clock;

struct property_case {
  const char* text;
  double prism_check_s;  // PRISM explicit engine, imported files: "Time for model checking"
};
struct dtmc_case {
  const char* name;
  double prism_load_s;  // PRISM explicit engine, imported files: "Time for model construction"
  std::vector<const char*> srew, trew;
  std::vector<property_case> properties;
};

const std::vector<dtmc_case> cases = {
    {"dice", 0.025, {".srew"}, {".trew"},
     {{"P=? [ F \"target\" ]", 0.033}, {"P=? [ F<=3 \"target\" ]", 0.004}, {"P=? [ F<=10 \"target\" ]", 0.001},
      {"R{\"coin_flips\"}=? [ F \"done\" ]", 0.027}}},
    {"brp_16_2", 0.108, {}, {},
     {{"P=? [ F \"target\" ]", 0.071}, {"P=? [ F<=50 \"target\" ]", 0.009}, {"P=? [ F<=200 \"target\" ]", 0.009}}},
    {"leader_sync_4_4", 0.151, {".srew"}, {".trew"},
     {{"P=? [ F \"target\" ]", 0.049}, {"P=? [ F<=5 \"target\" ]", 0.011}, {"P=? [ F<=20 \"target\" ]", 0.007},
      {"R{\"num_rounds\"}=? [ F \"target\" ]", 0.083}}},
    {"herman13", 9.04, {".srew"}, {".trew"},
     {{"P=? [ F \"target\" ]", 0.56}, {"P=? [ F<=10 \"target\" ]", 0.08}, {"P=? [ F<=50 \"target\" ]", 0.127},
      {"R{\"steps\"}=? [ F \"target\" ]", 1.099}}},
    {"egl_5_2", 0.793, {"1.srew", "2.srew"}, {"1.trew", "2.trew"},
     {{"P=? [ F \"target\" ]", 0.332}, {"P=? [ F<=50 \"target\" ]", 0.09}, {"P=? [ F<=200 \"target\" ]", 0.079},
      {"R{\"messages_A_needs\"}=? [ F \"phase4\" ]", 0.716}}},
    {"nand_40_1", 5.628, {".srew"}, {".trew"},
     {{"P=? [ F \"target\" ]", 5.818}, {"P=? [ F<=100 \"target\" ]", 0.959}, {"P=? [ F<=1000 \"target\" ]", 6.357},
      {"R=? [ F \"done\" ]", 15.949}}},
};

std::filesystem::path data_dir() { return std::filesystem::path(DTPLAN_BENCHMARK_DATA) / "dtmc"; }

prism_files files_of(const dtmc_case& c) {
  prism_files f;
  const std::string base = (data_dir() / c.name / c.name).string();
  f.tra = base + ".tra";
  f.lab = base + ".lab";
  for (const char* s : c.srew) f.srew.emplace_back(base + s);
  for (const char* s : c.trew) f.trew.emplace_back(base + s);
  return f;
}

std::vector<reward_structure> rewards_of(const prism_model& m) {
  std::vector<reward_structure> out;
  for (const auto& r : m.rewards) out.push_back({r.name, r.state_rewards, r.transition_rewards});
  return out;
}

bool available(const dtmc_case& c) { return std::filesystem::exists(data_dir() / c.name); }

// Load the files and check `P=? [ F "target" ]` with a guaranteed error <= 1e-9: the headline case.
void load_and_check(benchmark::State& state, const dtmc_case* c) {
  if (!available(*c)) {
    state.SkipWithError("benchmark DTMC absent");
    return;
  }
  double total = 0.0, value = 0.0, bound = 0.0;
  for (auto _ : state) {
    const auto start = clock_type::now();
    const prism_model m = read_prism(files_of(*c));
    const check_result r = check(m.dtmc, c->properties.front().text, {.precision = 1e-9});
    total += std::chrono::duration<double>(clock_type::now() - start).count();
    value = r.value;
    bound = r.error_bound;
    benchmark::DoNotOptimize(r.values.data());
  }
  const double prism = c->prism_load_s + c->properties.front().prism_check_s;
  state.counters["value"] = value;
  state.counters["error_bound"] = bound;
  state.counters["prism_s"] = prism;
  state.counters["speedup"] = prism / (total / static_cast<double>(state.iterations()));
}

// Check one property on a loaded chain (loading timed separately by load_only).
void check_only(benchmark::State& state, const dtmc_case* c, std::size_t k) {
  if (!available(*c)) {
    state.SkipWithError("benchmark DTMC absent");
    return;
  }
  const prism_model m = read_prism(files_of(*c));
  const std::vector<reward_structure> rewards = rewards_of(m);
  double total = 0.0, value = 0.0, bound = 0.0;
  for (auto _ : state) {
    const auto start = clock_type::now();
    const check_result r = check(m.dtmc, c->properties[k].text, {.precision = 1e-9, .rewards = rewards});
    total += std::chrono::duration<double>(clock_type::now() - start).count();
    value = r.value;
    bound = r.error_bound;
    benchmark::DoNotOptimize(r.values.data());
  }
  state.counters["value"] = value;
  state.counters["error_bound"] = bound;
  state.counters["prism_s"] = c->properties[k].prism_check_s;
  state.counters["speedup"] = c->properties[k].prism_check_s / (total / static_cast<double>(state.iterations()));
}

void load_only(benchmark::State& state, const dtmc_case* c) {
  if (!available(*c)) {
    state.SkipWithError("benchmark DTMC absent");
    return;
  }
  double total = 0.0;
  std::size_t states = 0;
  for (auto _ : state) {
    const auto start = clock_type::now();
    const prism_model m = read_prism(files_of(*c));
    total += std::chrono::duration<double>(clock_type::now() - start).count();
    states = m.dtmc.num_states();
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["prism_s"] = c->prism_load_s;
  state.counters["speedup"] = c->prism_load_s / (total / static_cast<double>(state.iterations()));
}

// ---- the paper-sized DTMC: 140 states, 501 transitions, induced from an MDP and a policy ----

// 138 working states, a goal (138) and a collision state (139), both absorbing; two actions.
// Under the chosen action, 85 states have 4 successors and 53 have 3: 85·4 + 53·3 + 2 = 501.
sparse_mdp paper_sized_mdp() {
  constexpr state_index n = 140, goal = 138, collision = 139;
  sparse_mdp_builder b(n, 2);
  std::uint64_t seed = 12345;
  auto next = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<state_index>(seed >> 33);
  };
  for (state_index s = 0; s < goal; ++s) {
    // Action 1 (the policy's): forward moves with noise, sometimes a collision.
    const int successors = s < 85 ? 4 : 3;
    std::vector<state_index> targets;
    targets.push_back(s + 1 < goal ? s + 1 : goal);
    targets.push_back(s + 2 < goal ? s + 2 : goal);
    targets.push_back(s % 5 == 0 ? collision : (s > 0 ? s - 1 : goal));
    if (successors == 4) targets.push_back(goal);
    std::sort(targets.begin(), targets.end());
    targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
    while (static_cast<int>(targets.size()) < successors) {
      const state_index t = next() % goal;
      if (std::find(targets.begin(), targets.end(), t) == targets.end()) targets.push_back(t);
    }
    const real p = 1.0 / static_cast<real>(targets.size());
    for (state_index t : targets) b.add_transition(s, 1, t, p);
    b.add_transition(s, 0, s, 1.0);  // action 0: wait
    b.set_reward(s, 1, -1.0 / 138);
  }
  for (state_index s : {goal, collision})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  b.set_initial_state(0);
  return std::move(b).build();
}

void paper_sized_dtmc(benchmark::State& state) {
  const sparse_mdp m = paper_sized_mdp();
  const deterministic_policy policy(std::vector<action_index>(140, 1));
  const std::vector<state_label> labels = {{"goal", [](state_index s) { return s == 138; }},
                                           {"collision", [](state_index s) { return s == 139; }}};
  const pctl::property property = pctl::parse("P=? [ F \"collision\" ]");
  double total = 0.0, value = 0.0, bound = 0.0;
  std::size_t transitions = 0;
  for (auto _ : state) {
    const auto start = clock_type::now();
    const auto d = induce(m, policy, labels);
    const check_result r = check(d, property, {.precision = 1e-9});
    total += std::chrono::duration<double>(clock_type::now() - start).count();
    value = r.value;
    bound = r.error_bound;
    benchmark::DoNotOptimize(r.values.data());
  }
  transitions = induce(m, policy).num_transitions();
  state.counters["states"] = 140;
  state.counters["transitions"] = static_cast<double>(transitions);
  state.counters["value"] = value;
  state.counters["error_bound"] = bound;
  state.counters["time_s"] = total / static_cast<double>(state.iterations());
  // No ratio to the paper's 2,294 s: that is PRISM's symbolic build of the authors' module, not this work.
}

const bool registered = [] {
  for (const dtmc_case& c : cases) {
    const bool big = std::string(c.name) == "nand_40_1" || std::string(c.name) == "herman13";
    auto* b = benchmark::RegisterBenchmark((std::string("load_and_check/") + c.name).c_str(), load_and_check, &c);
    b->Unit(benchmark::kMillisecond);
    if (big) b->Iterations(3);
    auto* l = benchmark::RegisterBenchmark((std::string("load/") + c.name).c_str(), load_only, &c);
    l->Unit(benchmark::kMillisecond);
    if (big) l->Iterations(3);
    for (std::size_t k = 0; k < c.properties.size(); ++k) {
      auto* p = benchmark::RegisterBenchmark((std::string("check/") + c.name + "/" + c.properties[k].text).c_str(),
                                             check_only, &c, k);
      p->Unit(benchmark::kMillisecond);
      if (big) p->Iterations(3);
    }
  }
  benchmark::RegisterBenchmark("paper_sized_dtmc/induce_and_check_140_states", paper_sized_dtmc)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
