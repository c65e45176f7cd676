// Counterexamples and constrained synthesis (issue 9).
//
// - bm_paths_random140: the first 1,000 most probable paths (REA, building the enumerator included)
//   on a random DTMC of the paper's size (140 states, ~500 transitions, with cycles).
// - bm_paths_catch/<sigma>: the same on the reachable part of the catch task's policy-induced DTMC
//   (paper_task with the human arm, reward-optimal policy), renumbered into a sparse_dtmc as PRISM builds it.
// - bm_constrained_catch/<sigma>: max reward s.t. P(F unsafe) <= 0.01 on the catch task's MDP
//   (10,584 states, 16 actions), materialisation outside the timing; /global:0 is the default
//   topological method (SCCs once, one exact pass per relaxed solve and evaluation), /global:1 the
//   baseline (constrained_global_baseline.hpp: Gauss–Seidel over all states, a sparse LU of I − P per
//   evaluation), both in this run.
#include "constrained_global_baseline.hpp"

#include <dtplan/model/materialise.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/counterexample.hpp>

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

using namespace dtplan;

namespace {

sparse_dtmc random_dtmc(state_index n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  sparse_dtmc_builder b(n);
  const state_index bad = n - 2, good = n - 1;
  for (state_index s = 0; s < bad; ++s) {
    const int k = 2 + static_cast<int>(rng() % 4);  // 2..5 successors: ~3.5 per state, ~490 transitions
    std::vector<real> w(k);
    real total = 0;
    for (auto& x : w) total += (x = 1.0 + static_cast<real>(rng() % 9));
    for (int i = 0; i < k; ++i) b.add_transition(s, static_cast<state_index>(rng() % n), w[i] / total);
  }
  b.add_transition(bad, bad, 1).add_transition(good, good, 1).add_label("collision", bad);
  return std::move(b).build();
}

struct catch_case {
  sparse_mdp mdp;
  state_set unsafe;
  sparse_dtmc chain;  // reachable part of the induced DTMC
};

const catch_case& catch_model(real sigma) {
  static std::vector<std::pair<real, std::unique_ptr<catch_case>>> cache;
  for (auto& [s, c] : cache)
    if (s == sigma) return *c;
  const mdp<paper_task> task(paper_parameters(sigma, true));
  auto c = std::make_unique<catch_case>();
  c->mdp = materialise(task);
  const std::size_t n = c->mdp.num_states();
  c->unsafe = state_set(n);
  for (state_index s = 0; s < n; ++s)
    if (task.is_unsafe(s)) c->unsafe.insert(s);
  const auto plan = detail::solve_relaxed(c->mdp, c->unsafe, 0.0, 1.0, 1e-10, 100000);
  const auto induced = induce(c->mdp, plan.policy);
  std::vector<state_index> local(n, ~0u), order;
  for (auto [s, p] : induced.initial_distribution()) local[s] = static_cast<state_index>(order.size()), order.push_back(s);
  for (std::size_t i = 0; i < order.size(); ++i)
    for_each_successor(induced, order[i], [&](state_index t, real) {
      if (local[t] == ~0u) local[t] = static_cast<state_index>(order.size()), order.push_back(t);
    });
  sparse_dtmc_builder b(static_cast<state_index>(order.size()));
  b.declare_label("collision");
  for (std::size_t i = 0; i < order.size(); ++i) {
    for_each_successor(induced, order[i], [&](state_index t, real p) { b.add_transition(static_cast<state_index>(i), local[t], p); });
    if (c->unsafe.contains(order[i])) b.add_label("collision", static_cast<state_index>(i));
  }
  b.set_initial_distribution(sparse_distribution::point(0));
  c->chain = std::move(b).build();
  cache.emplace_back(sigma, std::move(c));
  return *cache.back().second;
}

void run_paths(benchmark::State& state, const sparse_dtmc& d) {
  const state_set all(d.num_states(), true);
  const state_set& target = d.label("collision");
  std::size_t count = 0;
  real mass = 0;
  for (auto _ : state) {
    path_enumerator e(d, all, target);
    count = 0;
    mass = 0;
    while (count < 1000) {
      auto p = e.next();
      if (!p) break;
      mass += p->probability;
      ++count;
    }
    benchmark::DoNotOptimize(mass);
  }
  state.counters["states"] = static_cast<double>(d.num_states());
  state.counters["transitions"] = static_cast<double>(d.num_transitions());
  state.counters["paths"] = static_cast<double>(count);
  state.counters["mass"] = mass;
}

void bm_paths_random140(benchmark::State& state) { run_paths(state, random_dtmc(140, 7)); }
BENCHMARK(bm_paths_random140)->Unit(benchmark::kMillisecond);

void bm_paths_catch(benchmark::State& state) {
  run_paths(state, catch_model(static_cast<real>(state.range(0))).chain);
}
BENCHMARK(bm_paths_catch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Arg 1: 0 = solve_constrained (the library's method), 1 = baseline::solve_constrained_global.
void bm_constrained_catch(benchmark::State& state) {
  const catch_case& c = catch_model(static_cast<real>(state.range(0)));
  const bool global = state.range(1) != 0;
  constrained_result r;
  for (auto _ : state) {
    r = global ? baseline::solve_constrained_global(c.mdp, c.unsafe, {.epsilon = 0.01})
               : solve_constrained(c.mdp, c.unsafe, {.epsilon = 0.01});
    benchmark::DoNotOptimize(r);  // the whole result: GCC 12 garbles a double member under DoNotOptimize's "+m,r"
  }
  state.counters["states"] = static_cast<double>(c.mdp.num_states());
  state.counters["reward"] = r.reward;
  state.counters["risk"] = r.checked_risk;
  state.counters["solves"] = static_cast<double>(r.relaxed_solves);
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["sweeps"] = static_cast<double>(r.sweeps);
  state.counters["cyclic_sccs"] = static_cast<double>(r.cyclic_components);
  state.counters["largest_scc"] = static_cast<double>(r.largest_component);
  state.counters["gap"] = r.upper_bound - r.reward;
}
BENCHMARK(bm_constrained_catch)->ArgNames({"sigma", "global"})->Args({1, 0})->Args({2, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(bm_constrained_catch)
    ->ArgNames({"sigma", "global"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
