// The catch task: domain generation for every row of the paper's Figure 6 (the paper took
// 0.19-1.88 s per MDP row and 3.19 s for the static POMDP), and value iteration on an implicit
// model of more than ten million states (no materialised tables).
//
//   bench_task --benchmark_filter=generate      # Figure 6 rows (ideal controller, and each with the iCub
//                                               # Cartesian controller: BM_generate_cartesian, IK tables included)
//   bench_task --benchmark_filter=scale         # the 10-million-state implicit solve (~1 min)
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/problems/icub_task.hpp>
#include <dtplan/problems/static_ball.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <filesystem>
#include <string>

namespace {

std::filesystem::path config_dir() {
  return std::filesystem::path(__FILE__).parent_path() / ".." / "examples" / "icub_catch" / "configs";
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

/// Domain generation of one configuration file: build the composed task, materialise its tables.
void generate_row(benchmark::State& state, const std::string& name) {
  const dtplan::task_config c = dtplan::read_task_config(config_dir() / (name + ".json"));
  std::size_t states = 0, transitions = 0;
  for (auto _ : state) {
    if (c.model == "pomdp") {
      const auto p = dtplan::with_task(c, [](const auto& t) {
        if constexpr (dtplan::Pomdp<std::decay_t<decltype(t)>>) return dtplan::materialise(t);
        else return dtplan::sparse_pomdp{};
      });
      states = p.num_states();
      transitions = p.num_transitions() + p.num_observation_entries();
      benchmark::DoNotOptimize(p);
    } else {
      const auto m = dtplan::with_task_mdp(c, [](const auto& t) { return dtplan::materialise(t); });
      states = m.num_states();
      transitions = m.num_transitions();
      benchmark::DoNotOptimize(m);
    }
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["nonzeros"] = static_cast<double>(transitions);
}

/// The compile-time composition (mdp<paper_task>), without the JSON layer.
void BM_generate_paper_task(benchmark::State& state) {
  const auto p = dtplan::paper_parameters(static_cast<double>(state.range(0)), state.range(1) != 0);
  for (auto _ : state) {
    const dtplan::mdp<dtplan::paper_task> m(p);
    const auto e = dtplan::materialise(m);
    benchmark::DoNotOptimize(e);
  }
  state.SetLabel("sigma " + std::to_string(state.range(0)) + (state.range(1) ? ", human arm" : ", no arm"));
}
BENCHMARK(BM_generate_paper_task)->Args({0, 0})->Args({1, 0})->Args({3, 1})->Unit(benchmark::kMillisecond);

/// Domain generation with the iCub Cartesian controller and the human arm. The controller is
/// built once outside the loop (its reachability table: one IK solve per cell; and its tabulated
/// moves: one IK solve per cell and move); BM_icub_controller_tables times that part.
void BM_generate_icub_cartesian(benchmark::State& state) {
  const auto p = dtplan::icub_paper_parameters(static_cast<double>(state.range(0)), true);
  for (auto _ : state) {
    const dtplan::mdp<dtplan::icub_paper_task> m(p);
    const auto e = dtplan::materialise(m);
    benchmark::DoNotOptimize(e);
  }
  state.SetLabel("sigma " + std::to_string(state.range(0)) + ", human arm, left arm, torso free");
  state.counters["unreachable_cells"] = static_cast<double>(p.controller.unreachable_cells().size());
}
BENCHMARK(BM_generate_icub_cartesian)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

/// The controller's IK tables for the paper's box: 588 cells, 8 moves each.
void BM_icub_controller_tables(benchmark::State& state) {
  for (auto _ : state) {
    auto p = dtplan::icub_paper_parameters(0.0, true);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_icub_controller_tables)->Unit(benchmark::kMillisecond);

/// The scale run: a 1 cm grid of 51 x 10 x 51 hand cells, a 200-sample ball line (0.25 cm per
/// step) and the human arm: 51·10·51·2·200 = 10,404,000 states, solved by Gauss–Seidel value
/// iteration on the implicit model (successors computed on the fly, nothing materialised).
void BM_scale_implicit_value_iteration(benchmark::State& state) {
  auto p = dtplan::paper_parameters(0.0, true);
  const dtplan::uniform_grid<3> ws(dtplan::box<3>{{-0.25, 0.57, 0.10}, {0.25, 0.66, 0.60}}, {0.01, 0.01, 0.01});
  p.workspace = ws;
  p.controller = dtplan::ideal_controller(ws, dtplan::edge_rule::stay);
  p.trajectory = dtplan::line_trajectory{.start = {-0.25, 0.53, 0.35}, .velocity = 0.0025, .samples = 200};
  p.catching.distance = 0.01;  // the grid is twice as fine: so is the catch tolerance
  p.reward.term<0>().scale = dtplan::diagonal<dtplan::l2>(ws.region());
  p.start_hand = {0.0, 0.66, 0.40};
  dtplan::mdp_solution r;
  std::size_t states = 0;
  dtplan::state_index start = 0;
  for (auto _ : state) {
    const dtplan::mdp<dtplan::paper_task> m(p);
    states = m.num_states();
    start = m.initial_state();
    r = dtplan::solve(dtplan::value_iteration{.epsilon = 1e-6, .order = dtplan::sweep_order::gauss_seidel}, m);
    benchmark::DoNotOptimize(r);
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["sweeps"] = static_cast<double>(r.iterations);
  state.counters["converged"] = r.status == dtplan::solver_status::converged ? 1 : 0;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
  state.counters["V_start"] = r.values.empty() ? 0.0 : r.values[start];
}
BENCHMARK(BM_scale_implicit_value_iteration)->Iterations(1)->Unit(benchmark::kSecond);

/// Bytes of the explicit tables per state (paper task, sigma = 3: five successors per row), from
/// which the largest explicit model that fits in 24 GB follows.
void BM_explicit_bytes_per_state(benchmark::State& state) {
  const dtplan::mdp<dtplan::paper_task> m(dtplan::paper_parameters(static_cast<double>(state.range(0)), true));
  dtplan::sparse_mdp e;
  for (auto _ : state) {
    e = dtplan::materialise(m);
    benchmark::DoNotOptimize(e);
  }
  // The tables plus what value iteration adds per state (values, next values, policy).
  const double per_state = static_cast<double>(e.memory_bytes()) / e.num_states() + 2 * 8 + 4;
  state.counters["bytes_per_state"] = per_state;
  state.counters["states_in_24GB"] = 24e9 / per_state;
}
BENCHMARK(BM_explicit_bytes_per_state)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);

/// A Figure 6 MDP row with `"controller": {"type": "cartesian"}`: everything the JSON path does,
/// the iCub arm's reachability table and tabulated moves (IK solves) included, and with the human
/// arm the per-(cell, sample) distances of the arm's shapes to the forearm cylinder.
void generate_cartesian_row(benchmark::State& state, const std::string& name) {
  dtplan::task_config c = dtplan::read_task_config(config_dir() / (name + ".json"));
  c.controller.type = "cartesian";
  std::size_t states = 0, transitions = 0;
  for (auto _ : state) {
    const auto m = dtplan::with_task_mdp(c, [](const auto& t) { return dtplan::materialise(t); });
    states = m.num_states();
    transitions = m.num_transitions();
    benchmark::DoNotOptimize(m);
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["nonzeros"] = static_cast<double>(transitions);
}

const bool rows_registered = [] {
  for (const char* row : {"fig6_free_nonoise", "fig6_free_s1", "fig6_free_s2", "fig6_free_s3", "fig6_arm_s1",
                          "fig6_arm_s2", "fig6_arm_s3", "fig6_pomdp_static"})
    benchmark::RegisterBenchmark((std::string("BM_generate/") + row).c_str(),
                                 [name = std::string(row)](benchmark::State& s) { generate_row(s, name); })
        ->Unit(benchmark::kMillisecond);
  for (const char* row : {"fig6_free_nonoise", "fig6_free_s1", "fig6_free_s2", "fig6_free_s3", "fig6_arm_s1",
                          "fig6_arm_s2", "fig6_arm_s3"})
    benchmark::RegisterBenchmark((std::string("BM_generate_cartesian/") + row).c_str(),
                                 [name = std::string(row)](benchmark::State& s) { generate_cartesian_row(s, name); })
        ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
