// The pattern for dtplan's suites: build the input once outside the timed loop,
// time one operation per iteration, report items or bytes processed.
#include <dtplan/model.hpp>

#include <benchmark/benchmark.h>

#include <random>

namespace {

dtplan::sparse_mdp random_mdp(dtplan::state_index n, dtplan::action_index actions, unsigned successors) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<dtplan::state_index> pick(0, n - 1);
  dtplan::sparse_mdp_builder builder(n, actions);
  for (dtplan::state_index s = 0; s < n; ++s)
    for (dtplan::action_index a = 0; a < actions; ++a)
      for (unsigned k = 0; k < successors; ++k) builder.add_transition(s, a, pick(rng), 1.0 / successors);
  return std::move(builder).build();
}

void bm_build_sparse_mdp(benchmark::State& state) {
  const auto n = static_cast<dtplan::state_index>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(random_mdp(n, 16, 8));
  state.SetItemsProcessed(state.iterations() * state.range(0) * 16 * 8);
}
BENCHMARK(bm_build_sparse_mdp)->Arg(10584)->Unit(benchmark::kMillisecond);

void bm_check_model(benchmark::State& state) {
  const auto m = random_mdp(static_cast<dtplan::state_index>(state.range(0)), 16, 8);
  for (auto _ : state) benchmark::DoNotOptimize(dtplan::check_model(m).ok());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * m.memory_bytes()));
}
BENCHMARK(bm_check_model)->Arg(10584)->Unit(benchmark::kMillisecond);

}  // namespace
