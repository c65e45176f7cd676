// Verification benchmarks: PRISM's exported benchmark DTMCs loaded and checked (beside PRISM's
// own figures from facts/prism.md, explicit engine, imported files), and the paper-sized
// policy-induced DTMC (140 states, 501 transitions) built from a policy and checked.
//
// Counters: value and error_bound (dtplan's guaranteed bound), prism_s (PRISM's time for the
// same work on a machine of this kind) and speedup = prism_s / dtplan's mean time.
//
// dtmc_sweep/{double,float}: one interval iteration sweep (lower and upper vectors, Gauss–Seidel) of a
// generated 10⁶-state system with 8 successors per state, far larger than the cache, over the double
// system and over its compact copy (float entries rounded down, 32-bit offsets;
// engine/compact_interval_iteration.hpp); bytes_per_second counts the matrix streamed and the two vectors.
// dtmc_solve/{double,float}: the whole engine on the same system to precision 1e-6.
#include <dtplan/io/prism.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify.hpp>
#include <dtplan/verify/engine/compact_fixpoint_system.hpp>
#include <dtplan/verify/engine/compact_interval_iteration.hpp>
#include <dtplan/verify/engine/interval_iteration.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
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

// ---- interval iteration sweeps on a system larger than the cache: double against float storage ----

// x = A·x + b on n states, one strongly connected component: each row has 7 successors within ±64 of
// it (the locality of a grid model's neighbours) and one anywhere, weights drawn at random (almost never
// float numbers) scaled to 0.98, b = 0.01 (the target) and 0.01 lost (a prob0 state): P ≈ 1/2.
engine::fixpoint_system large_system(state_index n) {
  constexpr int successors = 8;
  std::uint64_t seed = 2026;
  auto next = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return seed >> 11;
  };
  engine::fixpoint_system m;
  m.global.resize(n);
  for (state_index s = 0; s < n; ++s) m.global[s] = s;
  m.components = {0, n};
  m.b.assign(n, 0.01);
  m.offsets.reserve(std::size_t{n} + 1);
  m.columns.reserve(std::size_t{n} * successors);
  m.values.reserve(std::size_t{n} * successors);
  for (state_index s = 0; s < n; ++s) {
    real w[successors], sum = 0.0;
    for (real& x : w) sum += x = 1.0 + static_cast<real>(next() % 1000);
    for (int k = 0; k < successors; ++k) {
      const auto near = static_cast<std::int64_t>(s) + static_cast<std::int64_t>(next() % 129) - 64;
      const state_index t = k == 0 ? static_cast<state_index>(next() % n)
                                   : static_cast<state_index>((near + static_cast<std::int64_t>(n)) % n);
      m.columns.push_back(t);
      m.values.push_back(0.98 * w[k] / sum);
    }
    m.offsets.push_back(m.columns.size());
  }
  return m;
}

constexpr state_index large_states = 1'000'000;

const engine::fixpoint_system& large() {
  static const engine::fixpoint_system m = large_system(large_states);
  return m;
}

// Per sweep: the sweep's own loop (engine::interval_sweep, compact_interval_sweep), warm vectors.
template <class Sweep>
void time_interval_sweeps(benchmark::State& state, double bytes, Sweep sweep) {
  engine::interval_sweep_stats st;
  const auto t0 = clock_type::now();
  for (auto _ : state) {
    st = sweep();
    benchmark::DoNotOptimize(st);
    benchmark::ClobberMemory();
  }
  const double elapsed = std::chrono::duration<double>(clock_type::now() - t0).count();
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes * static_cast<double>(state.iterations())));
  state.counters["states"] = large_states;
  state.counters["nnz"] = static_cast<double>(large().values.size());
  state.counters["sweep_MB"] = bytes / 1e6;
  state.counters["ms_per_sweep"] = 1e3 * elapsed / static_cast<double>(state.iterations());
  state.counters["width"] = st.width;
}

void dtmc_sweep_double(benchmark::State& state) {
  const engine::fixpoint_system& m = large();
  std::vector<real> lo(m.size(), 0.0), hi(m.size(), 1.0);
  for (int k = 0; k < 3; ++k) (void)engine::interval_sweep(m, 0, m.size(), lo.data(), hi.data());
  const double bytes = static_cast<double>(m.offsets.size() * sizeof(std::size_t) + m.columns.size() * sizeof(state_index) +
                                           m.values.size() * sizeof(real) + m.b.size() * sizeof(real) +
                                           2 * m.size() * sizeof(real));
  time_interval_sweeps(state, bytes, [&] { return engine::interval_sweep(m, 0, m.size(), lo.data(), hi.data()); });
}

void dtmc_sweep_float(benchmark::State& state) {
  const engine::fixpoint_system& m = large();
  const engine::compact_fixpoint_system<> c(m);
  std::vector<real> lo(m.size(), 0.0), hi(m.size(), 1.0);
  for (int k = 0; k < 3; ++k) (void)engine::compact_interval_sweep(c, 0, c.size(), lo.data(), hi.data());
  const double bytes = static_cast<double>(c.memory_bytes() + 2 * c.size() * sizeof(real));
  time_interval_sweeps(state, bytes, [&] { return engine::compact_interval_sweep(c, 0, c.size(), lo.data(), hi.data()); });
}

// The whole engine to precision 1e-6 (the float copy made inside, as the checker makes it).
void dtmc_solve(benchmark::State& state, bool compact) {
  const engine::fixpoint_system& m = large();
  const engine::engine_settings settings{.precision = 1e-6};
  engine::interval_solution x;
  for (auto _ : state) {
    x = compact ? engine::compact_interval_iteration(m, settings) : engine::interval_iteration(m, settings);
    benchmark::DoNotOptimize(x.lo.data());
  }
  real width = 0.0;
  for (std::size_t i = 0; i < x.lo.size(); ++i) width = std::max(width, x.hi[i] - x.lo[i]);
  state.counters["sweeps"] = static_cast<double>(x.iterations);
  state.counters["converged"] = x.status == check_status::converged;
  state.counters["width"] = width;
  state.counters["lo_0"] = x.lo[0];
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
  benchmark::RegisterBenchmark("dtmc_sweep/double", dtmc_sweep_double)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("dtmc_sweep/float", dtmc_sweep_float)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("dtmc_solve/double", dtmc_solve, false)->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("dtmc_solve/float", dtmc_solve, true)->Unit(benchmark::kMillisecond)->Iterations(1);
  return true;
}();

}  // namespace
