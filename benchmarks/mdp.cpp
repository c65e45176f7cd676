// MDP solvers at memory-bandwidth speed (issue 4).
//
// - bm_sweep/<model>: one Jacobi Bellman sweep over the CSR arrays, timed, beside a STREAM-like
//   triad a = b + s·c over arrays of the same total size measured in the same run; counters:
//   sweep_GBps (bytes of the CSR arrays, rewards and value vectors the sweep touches, per second),
//   triad_GBps, bw_fraction = sweep / triad.
// - bm_sweep_compact/<model>: the same sweep over `compact_mdp<float>` (8 bytes per non-zero, 32-bit
//   offsets, the deficit term; solver/compact_value_iteration.hpp), with the same counters, and
//   read_GBps / read_fraction against a STREAM-like dot product (reads only) over the same bytes.
//   Built with OpenMP (bench_mdp_openmp), every sweep splits the states across OMP_NUM_THREADS threads,
//   and so does the dot product: run with OMP_NUM_THREADS=1 and 2 for one and two cores.
// - bm_solve/<model>/<algorithm>: end-to-end solve with a guaranteed ‖V − V*‖∞ ≤ 1e-6; counters:
//   iterations, bound, aitoolbox_s (AI-Toolbox's ValueIteration time on the same instance, quiet-machine
//   figures of ../shared/facts/aitoolbox.md), speedup = aitoolbox_s / time, mem_ratio = (model bytes +
//   the solver's peak heap) / (CSR arrays + two value vectors), counted by a replaced operator new.
// The instances are regenerated from the specification (tests/solver/generators.hpp). The 10⁶-state
// ones (1.5 GB and 0.15 GB of CSR) run only with DTPLAN_BENCH_LARGE=1 in the environment.
#include <dtplan/model.hpp>
#include <dtplan/model/compact_mdp.hpp>
#include <dtplan/solver.hpp>
#include <dtplan/solver/compact_value_iteration.hpp>

#include "../tests/solver/generators.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <vector>

// ---- heap accounting: current and peak bytes allocated through operator new ----
namespace {
std::atomic<std::size_t> heap_current{0};
std::atomic<std::size_t> heap_peak{0};
void* counted_alloc(std::size_t n) {
  void* p = std::malloc(n + 16);
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = n;
  const std::size_t now = heap_current.fetch_add(n) + n;
  std::size_t peak = heap_peak.load();
  while (now > peak && !heap_peak.compare_exchange_weak(peak, now)) {
  }
  return static_cast<char*>(p) + 16;
}
void counted_free(void* p) noexcept {
  if (!p) return;
  void* base = static_cast<char*>(p) - 16;
  heap_current.fetch_sub(*static_cast<std::size_t*>(base));
  std::free(base);
}
}  // namespace
void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }

namespace {

using namespace dtplan;

struct instance {
  const char* name;
  double aitoolbox_vi_s;  // facts/aitoolbox.md (quiet machine where given, else the loaded-machine figure)
  bool large;
  sparse_mdp (*make)();
  double aitoolbox_v0, aitoolbox_mean;  // AI-Toolbox's V[0] and mean V (its own stopping error: ~2e-5)
};

const instance instances[] = {
    {"random_10584", 0.39, false, [] { return test::random_sparse_mdp(10584, 16, 8, 20240601); }, 18.8368076546,
     18.8885265793},
    {"random_100000", 5.16, false, [] { return test::random_sparse_mdp(100000, 16, 8, 20240601); }, 18.8579786259,
     18.8988491703},
    {"random_1000000", 138.2, true, [] { return test::random_sparse_mdp(1000000, 16, 8, 20240601); }, 18.9175092199,
     18.8962982360},
    {"gridrand_84x126", 0.031, false, [] { return test::gridrand_mdp(84, 126, 777); }, 16.2278804812, 16.1071169837},
    {"gridrand_316x316", 0.34, false, [] { return test::gridrand_mdp(316, 316, 777); }, 14.8142739770,
     16.1449141136},
    {"gridrand_1000x1000", 8.05, true, [] { return test::gridrand_mdp(1000, 1000, 777); }, 14.4154353238,
     16.1367813227},
};

const sparse_mdp& model(int i) {
  static std::map<int, std::unique_ptr<sparse_mdp>> cache;
  auto& slot = cache[i];
  if (!slot) {
    cache.clear();  // one large model in memory at a time
    auto& fresh = cache[i];
    fresh = std::make_unique<sparse_mdp>(instances[i].make());
    return *fresh;
  }
  return *slot;
}

bool skip_large(benchmark::State& state, int i) {
  if (instances[i].large && !std::getenv("DTPLAN_BENCH_LARGE")) {
    state.SkipWithError("set DTPLAN_BENCH_LARGE=1 for the 10^6-state instances");
    return true;
  }
  return false;
}

// Bytes a Jacobi sweep streams: row offsets, columns, probabilities, rewards, the value vector read
// once (at least), the new values and actions written.
double sweep_bytes(const sparse_mdp& m) {
  const double n = m.num_states();
  return static_cast<double>(m.memory_bytes()) + n * (sizeof(real) * 2 + sizeof(action_index));
}

// Best-of-5 triad bandwidth over three arrays whose total size is `bytes`.
double triad_bandwidth(double bytes) {
  const std::size_t len = static_cast<std::size_t>(bytes / (3 * sizeof(double))) + 1;
  std::vector<double> a(len, 0.0), b(len, 1.0), c(len, 2.0);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const double s = 3.0 + rep;
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
    for (std::size_t i = 0; i < len; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(pa);
    benchmark::ClobberMemory();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 3.0 * sizeof(double) * static_cast<double>(len) / best;
}

// Best-of-5 read bandwidth: a dot product of two arrays whose total size is `bytes` (split across threads
// with OpenMP, as the sweeps are).
double read_bandwidth(double bytes) {
  const std::size_t len = static_cast<std::size_t>(bytes / (2 * sizeof(double))) + 1;
  std::vector<double> a(len, 1.0), b(len, 0.5);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    double sum = 0.0;
    const auto n = static_cast<std::ptrdiff_t>(len);
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) reduction(+ : sum)
#endif
    for (std::ptrdiff_t i = 0; i < n; ++i) sum += a[i] * b[i];
    benchmark::DoNotOptimize(sum);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 2.0 * sizeof(double) * static_cast<double>(len) / best;
}

// Times `sweep` in the benchmark loop and sets the counters both sweep benchmarks report: bytes per
// second against the triad and the read bandwidth measured over as many bytes, and ms per sweep.
template <class Sweep>
void time_sweeps(benchmark::State& state, double bytes, std::size_t nnz, const char* label, Sweep sweep) {
  const double triad = triad_bandwidth(bytes), read = read_bandwidth(bytes);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    benchmark::DoNotOptimize(sweep());
    benchmark::ClobberMemory();
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double sweep_bw = bytes * static_cast<double>(state.iterations()) / elapsed;
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes * static_cast<double>(state.iterations())));
  state.counters["nnz"] = static_cast<double>(nnz);
  state.counters["sweep_MB"] = bytes / 1e6;
  state.counters["triad_GBps"] = triad / 1e9;
  state.counters["sweep_GBps"] = sweep_bw / 1e9;
  state.counters["bw_fraction"] = sweep_bw / triad;
  state.counters["read_GBps"] = read / 1e9;
  state.counters["read_fraction"] = sweep_bw / read;
  state.counters["ms_per_sweep"] = 1e3 * elapsed / static_cast<double>(state.iterations());
  state.SetLabel(label);
}

void bm_sweep(benchmark::State& state) {
  const int i = static_cast<int>(state.range(0));
  if (skip_large(state, i)) return;
  const sparse_mdp& m = model(i);
  const std::size_t n = m.num_states();
  const bellman_operator<sparse_mdp> op(m, m.discount());
  std::vector<real> v(n, 0.0), w(n);
  std::vector<action_index> act(n);
  for (int k = 0; k < 3; ++k) {  // warm, non-trivial values
    detail::jacobi_sweep(op, v.data(), w.data(), act.data(), n);
    v.swap(w);
  }
  time_sweeps(state, sweep_bytes(m), m.num_transitions(), instances[i].name,
              [&] { return detail::jacobi_sweep(op, v.data(), w.data(), act.data(), n); });
}

void bm_sweep_compact(benchmark::State& state) {
  const int i = static_cast<int>(state.range(0));
  if (skip_large(state, i)) return;
  const compact_mdp<float> m(model(i));
  const std::size_t n = m.num_states();
  std::vector<real> v(n, 0.0), w(n);
  std::vector<action_index> act(n);
  const real gamma = m.discount();
  for (int k = 0; k < 3; ++k) {  // warm, non-trivial values
    detail::compact_jacobi_sweep(m, gamma, 0.0, v.data(), w.data(), act.data());
    v.swap(w);
  }
  const double bytes = static_cast<double>(m.memory_bytes()) + static_cast<double>(n) * (sizeof(real) * 2 + sizeof(action_index));
  time_sweeps(state, bytes, m.num_transitions(), instances[i].name,
              [&] { return detail::compact_jacobi_sweep(m, gamma, 10.0, v.data(), w.data(), act.data()); });
}

enum algorithm { vi, gs, mpi, topo, pi, vi_float };
const char* const algorithm_names[] = {"vi", "gs", "mpi", "topological", "pi", "vi_float"};

void bm_solve(benchmark::State& state) {
  const int i = static_cast<int>(state.range(0));
  const auto alg = static_cast<algorithm>(state.range(1));
  if (skip_large(state, i)) return;
  const sparse_mdp& m = model(i);
  // The float copy is made once, outside the timed solves (as a model is read once and solved often).
  const std::unique_ptr<compact_mdp<float>> compact = alg == vi_float ? std::make_unique<compact_mdp<float>>(m) : nullptr;
  mdp_solution r;
  std::size_t peak = 0;
  for (auto _ : state) {
    const std::size_t base = heap_current.load();
    heap_peak.store(base);
    switch (alg) {
      case vi: r = solve(value_iteration{.epsilon = 1e-6}, m); break;
      case gs: r = solve(value_iteration{.epsilon = 1e-6, .order = sweep_order::gauss_seidel}, m); break;
      case mpi: r = solve(policy_iteration{.epsilon = 1e-6, .evaluation_sweeps = 30}, m); break;
      case topo: r = solve(topological_value_iteration{.epsilon = 1e-6}, m); break;
      case pi: r = solve(policy_iteration{.epsilon = 1e-6, .exact_evaluation = true}, m); break;
      case vi_float: r = solve(value_iteration{.epsilon = 1e-6}, *compact); break;
    }
    peak = std::max(peak, heap_peak.load() - base);
    benchmark::DoNotOptimize(r.values.data());
  }
  const double n = m.num_states();
  const double csr = static_cast<double>(m.memory_bytes());
  state.counters["iterations"] = static_cast<double>(r.iterations);
  state.counters["bound"] = r.bound;
  state.counters["converged"] = r.status == solver_status::converged;
  state.counters["solve_s"] = r.time_s;
  state.counters["aitoolbox_s"] = instances[i].aitoolbox_vi_s;
  state.counters["speedup"] = instances[i].aitoolbox_vi_s / r.time_s;
  state.counters["mem_ratio"] = (csr + static_cast<double>(peak)) / (csr + 2.0 * n * sizeof(real));
  // The answer against AI-Toolbox's on the same instance: both should be within ~2e-5 (its error).
  double mean = 0.0;
  for (const real v : r.values) mean += v;
  mean /= n;
  state.counters["dV0_vs_aitoolbox"] = std::abs(r.values.empty() ? 0.0 : r.values[0] - instances[i].aitoolbox_v0);
  state.counters["dmean_vs_aitoolbox"] = std::abs(mean - instances[i].aitoolbox_mean);
  state.SetLabel(std::string(instances[i].name) + "/" + algorithm_names[alg]);
}

void sweep_args(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < 6; ++i) b->Arg(i);
}
void solve_args(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < 6; ++i)
    for (int a = 0; a < 6; ++a)
      if (a != pi || i == 3 || i == 4) b->Args({i, a});  // exact PI: the grids only (LU fill-in)
}

BENCHMARK(bm_sweep)->Apply(sweep_args)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(bm_sweep_compact)->Apply(sweep_args)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(bm_solve)->Apply(solve_args)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
