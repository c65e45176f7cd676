// POMDP solvers against SARSOP (APPL 0.96) on the standard benchmark files, and the paper's
// static-ball POMDP (404 states, 404 observations; 84,639 s for SARSOP in the paper).
//
// For every file, one run of dtplan's SARSOP-like solver:
// Times are process CPU seconds on both sides (SARSOP's --timeout and report are std::clock()).
// - files SARSOP solved to its default precision: dtplan runs to SARSOP's *final gap*, and the
//   counters give dtplan's time, SARSOP's CPU time (facts/sarsop.md) and their ratio;
// - files where SARSOP timed out: dtplan runs for SARSOP's budget (or DTPLAN_POMDP_BUDGET seconds
//   if smaller) and the counters give both gaps and their ratio (< 1: dtplan is tighter), and
//   dtplan's gap at half the budget.
// Counters also give the bounds, consistency with SARSOP's (1 = dtplan's L ≤ SARSOP's U and
// dtplan's U ≥ SARSOP's L, within 1e-6 plus the table's rounding) and the peak resident memory
// of the process so far (run one model per process with --benchmark_filter for per-model figures;
// SARSOP's RSS is in the counter sarsop_rss_mb).
//
//   build/pomdp-bench/benchmarks/bench_pomdp --benchmark_filter='network'
//   DTPLAN_POMDP_BUDGET=10 build/pomdp-bench/benchmarks/bench_pomdp
#include <dtplan/io/read_model.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/static_ball.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <variant>

namespace {

using namespace dtplan;

struct sarsop_row {
  const char* file;
  double budget_s;  // SARSOP's --timeout
  double time_s;    // SARSOP's CPU time
  double lower, upper;
  bool timed_out;
  double rss_mb;
};

// facts/sarsop.md, every discounted file SARSOP ran (1d.noisy and 4x4.95: the renormalised variants' rows).
constexpr sarsop_row rows[] = {
    {"cassandra/1d.POMDP", 60, 0.0, 1.26034, 1.26133, false, 5},
    {"cassandra/4x3.95.POMDP", 60, 0.48, 1.88988, 1.89085, false, 8},
    {"cassandra/cheese.95.POMDP", 60, 0.01, 3.48525, 3.48624, false, 5},
    {"cassandra/parr95.95.POMDP", 60, 0.0, 7.20012, 7.20104, false, 5},
    {"cassandra/shuttle.95.POMDP", 60, 0.01, 32.889, 32.8897, false, 5},
    {"cassandra/tiger.95.POMDP", 60, 0.01, 19.3711, 19.3721, false, 5},
    {"cassandra/tiger.aaai.POMDP", 60, 0.0, 1.93301, 1.9339, false, 5},
    {"cassandra/uav-search.raissa-bravo.orig.POMDP", 60, 0.0, 4.29598, 4.29647, false, 4},
    {"pomdpfiles-jl/1d.noisy.POMDP", 60, 0.0, 1.24159, 1.24237, false, 5},
    {"pomdpfiles-jl/4x4.95.POMDP", 60, 0.01, 3.73227, 3.73313, false, 5},
    {"pomdpfiles-jl/ejs-ft-counter.POMDP", 60, 0.0, -3.1819, -3.18182, false, 5},
    {"pomdpfiles-jl/marking.POMDP", 60, 0.0, 2.75127, 2.75224, false, 5},
    {"pomdpfiles-jl/mcc-example1.POMDP", 60, 0.0, 0.379311, 0.380169, false, 4},
    {"pomdpfiles-jl/mcc-example2.POMDP", 60, 0.0, 0.379311, 0.380169, false, 5},
    {"pomdpfiles-jl/paint.95.POMDP", 60, 0.04, 3.29358, 3.29456, false, 5},
    {"pomdpfiles-jl/saci-s100-a10-z31.POMDP", 30, 0.13, 16.6206, 16.6214, false, 13},
    {"pomdpfiles-jl/saci-s12-a6-z5.95.POMDP", 60, 0.0, 14.8338, 14.8345, false, 5},
    {"pomdpfiles-jl/web-mall.POMDP", 60, 0.01, 6.90423, 6.90512, false, 5},
    {"rocksample-zmdp/RockSample_4_4.pomdp", 60, 0.25, 17.9245, 17.9245, false, 9},
    {"sarsop/Tiger.pomdp", 60, 0.01, 19.3711, 19.3721, false, 5},
    {"pomdpfiles-jl/aloha.10.POMDP", 30, 30.03, 535.041, 544.948, true, 61},
    {"pomdpfiles-jl/aloha.30.POMDP", 30, 30.01, 1171.2, 1253.8, true, 65},
    {"pomdpfiles-jl/cit.POMDP", 30, 31.36, 0.766392, 0.839946, true, 127},
    {"pomdpfiles-jl/fourth.POMDP", 30, 34.15, 0.268467, 0.617548, true, 122},
    {"pomdpfiles-jl/iff.POMDP", 30, 32.89, 9.01137, 9.92138, true, 51},
    {"pomdpfiles-jl/machine.POMDP", 30, 30.7, 490.175, 645.815, true, 24},
    {"pomdpfiles-jl/mit.POMDP", 60, 63.41, 0.813651, 0.885363, true, 196},
    {"pomdpfiles-jl/network.POMDP", 60, 60.23, 293.185, 293.277, true, 61},
    {"pomdpfiles-jl/pentagon.POMDP", 30, 31.44, 0.628511, 0.827328, true, 140},
    {"pomdpfiles-jl/query.s2.POMDP", 60, 60.03, 490.743, 496.36, true, 60},
    {"pomdpfiles-jl/query.s4.POMDP", 30, 30.09, 568.856, 623.681, true, 71},
    {"pomdpfiles-jl/sunysb.POMDP", 30, 30.15, 0.463371, 0.798037, true, 119},
    {"pomdpfiles-jl/tiger-grid.POMDP", 60, 60.06, 2.25478, 2.53179, true, 135},
    {"rocksample-zmdp/RockSample_5_5.pomdp", 60, 60.57, 19.2369, 20.4409, true, 94},
    {"rocksample-zmdp/RockSample_7_8.pomdp", 60, 64.54, 20.3879, 25.3244, true, 393},
    {"sarsop/Hallway.pomdp", 60, 60.22, 0.993717, 1.20639, true, 147},
    {"sarsop/TagAvoid.pomdp", 60, 60.54, -6.20107, -1.93024, true, 73},
    {"sarsop-pomdpx/Hallway.pomdpx", 30, 30.01, 0.98743, 1.20947, true, 107},
    {"sarsop-pomdpx/TagAvoid.pomdpx", 30, 30.01, -5.95855, -2.66256, true, 107},
    {"sarsop-pomdpx/RockSample_7_8.pomdpx", 60, 60.39, 21.1251, 24.5356, true, 431},
};

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double budget_cap() {
  const char* env = std::getenv("DTPLAN_POMDP_BUDGET");
  return env ? std::atof(env) : std::numeric_limits<double>::infinity();
}

double rounding(double v) { return v == 0.0 ? 0.0 : 0.5e-5 * std::pow(10.0, std::floor(std::log10(std::abs(v)))); }

void bm_sarsop_file(benchmark::State& state, const sarsop_row& row) {
  const std::filesystem::path path = std::filesystem::path(DTPLAN_BENCHMARK_DATA) / "pomdp" / row.file;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("benchmark file not found");
    return;
  }
  stopwatch load;
  auto model = read_model(path);
  const sparse_pomdp m = std::get<sparse_pomdp>(std::move(model));
  const double load_s = load.seconds();
  const double sarsop_gap = row.upper - row.lower;
  point_based_result r;
  double half_gap = NAN;
  for (auto _ : state) {
    // SARSOP's final gap as the target where it converged (its printed gap, at least 1e-12);
    // its budget where it timed out.
    const real precision = row.timed_out ? 0.0 : std::max(sarsop_gap, 1e-12);
    const double budget = std::min(row.timed_out ? row.budget_s : 2.0 * row.budget_s, budget_cap());
    // The bounds at half the budget too, from the progress reports (every 0.1 s).
    r = solve(sarsop{.precision = precision,
                     .timeout_s = budget,
                     .cpu_time = true,
                     .progress_interval_s = 0.1,
                     .progress = [&](const progress_report& p) {
                       if (p.elapsed_s <= budget / 2) half_gap = p.upper - p.lower;
                     }},
              m);
    benchmark::DoNotOptimize(r);  // the whole result: GCC 12 garbles a double member under DoNotOptimize's "+m,r"
  }
  const bool consistent = r.lower <= row.upper + 1e-6 + rounding(row.upper) &&
                          r.upper >= row.lower - 1e-6 - rounding(row.lower);
  state.counters["states"] = m.num_states();
  state.counters["load_s"] = load_s;
  state.counters["dtplan_cpu_s"] = r.time_s;
  state.counters["sarsop_s"] = row.time_s;
  state.counters["time_ratio"] = row.time_s > 0 ? r.time_s / row.time_s : 0.0;
  state.counters["L"] = r.lower;
  state.counters["U"] = r.upper;
  state.counters["gap"] = r.gap();
  state.counters["sarsop_gap"] = sarsop_gap;
  state.counters["gap_ratio"] = sarsop_gap > 0 ? r.gap() / sarsop_gap : 0.0;
  state.counters["gap_at_half_budget"] = half_gap;
  state.counters["consistent"] = consistent ? 1.0 : 0.0;
  state.counters["reached"] = (!row.timed_out && r.gap() <= sarsop_gap + 1e-12) || (row.timed_out && r.gap() <= sarsop_gap) ? 1.0 : 0.0;
  state.counters["alphas"] = static_cast<double>(r.policy.size());
  state.counters["peak_rss_mb"] = peak_rss_mb();
  state.counters["sarsop_rss_mb"] = row.rss_mb;
  state.SetLabel(std::string(to_string(r.status)));
}

// The paper's static-ball POMDP: gap ≤ 1% of |L(b0)| (and SARSOP's default 1e-3) in under 60 s.
void bm_static_ball(benchmark::State& state) {
  stopwatch build;
  const sparse_pomdp m = materialise(make_static_ball_pomdp(static_cast<real>(state.range(0))));
  const double build_s = build.seconds();
  point_based_result r;
  for (auto _ : state) {
    r = solve(sarsop{.precision = 1e-3, .timeout_s = 60.0, .cpu_time = true}, m);
    benchmark::DoNotOptimize(r);  // the whole result: GCC 12 garbles a double member under DoNotOptimize's "+m,r"
  }
  state.counters["states"] = m.num_states();
  state.counters["observations"] = m.num_observations();
  state.counters["build_s"] = build_s;
  state.counters["dtplan_cpu_s"] = r.time_s;
  state.counters["paper_sarsop_s"] = 84639.0;
  state.counters["L"] = r.lower;
  state.counters["U"] = r.upper;
  state.counters["gap_percent_of_L"] = 100.0 * r.gap() / std::abs(r.lower);
  state.counters["alphas"] = static_cast<double>(r.policy.size());
  state.counters["peak_rss_mb"] = peak_rss_mb();
  state.SetLabel(std::string(to_string(r.status)));
}

const bool registered = [] {
  for (const auto& row : rows)
    benchmark::RegisterBenchmark(("sarsop/" + std::string(row.file)).c_str(), bm_sarsop_file, row)
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
  benchmark::RegisterBenchmark("sarsop/static_ball_404", bm_static_ball)
      ->Arg(1)
      ->Arg(2)
      ->Iterations(1)
      ->Unit(benchmark::kSecond);
  return true;
}();

}  // namespace
