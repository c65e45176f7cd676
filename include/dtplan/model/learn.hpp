#pragma once
/// \file
/// `learn(task, samples, rng)`: the paper's Algorithm 1. Estimates T and R from simulated
/// transitions instead of enumerating the successor distributions: for every state and action,
/// `samples` steps are simulated (the object by its trajectory and noise, the robot by its
/// controller) and T̂(s′|s, a) is the observed frequency, R̂(s, a) the mean observed reward.
///
/// The estimate is unbiased; each row's expected total-variation distance to the exact row
/// falls like 1/√samples. Complexity: O(|S|·|A|·samples).
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/model/sparse_mdp.hpp>

#include <algorithm>
#include <chrono>
#include <concepts>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// A model that can simulate one step: `m.sample_transition(s, a, rng)` → next state and
/// `m.transition_reward(s, a, s′)` → r(s, a, s′), with the sizes and discount of an `Mdp`.
template <class M, class Rng>
concept GenerativeModel = requires(const M& m, state_index s, action_index a, Rng& rng) {
  { m.num_states() } -> std::convertible_to<std::size_t>;
  { m.num_actions() } -> std::convertible_to<std::size_t>;
  { m.discount() } -> std::convertible_to<real>;
  { m.initial_state() } -> std::convertible_to<state_index>;
  { m.sample_transition(s, a, rng) } -> std::convertible_to<state_index>;
  { m.transition_reward(s, a, s) } -> std::convertible_to<real>;
};

/// Tables estimated from `samples` simulated steps per state and action (samples >= 1).
template <class M, class Rng>
  requires GenerativeModel<M, Rng>
[[nodiscard]] sparse_mdp learn(const M& m, std::size_t samples, Rng& rng, const progress_callback& progress = {}) {
  if (samples == 0)
    throw error({.message = "learn needs samples", .expected = "at least 1 sample per state and action", .found = "0"});
  const auto start = std::chrono::steady_clock::now();
  const std::size_t ns = m.num_states(), na = m.num_actions();
  std::vector<nnz_index> offsets{0};
  offsets.reserve(ns * na + 1);
  std::vector<state_index> columns;
  std::vector<real> values, rewards(ns * na, 0.0);
  std::vector<state_index> draws(samples);
  for (std::size_t s = 0; s < ns; ++s) {
    for (std::size_t a = 0; a < na; ++a) {
      const auto si = static_cast<state_index>(s);
      const auto ai = static_cast<action_index>(a);
      real r = 0.0;
      for (std::size_t i = 0; i < samples; ++i) {
        draws[i] = m.sample_transition(si, ai, rng);
        r += m.transition_reward(si, ai, draws[i]);
      }
      rewards[s * na + a] = r / static_cast<real>(samples);
      std::sort(draws.begin(), draws.end());
      for (std::size_t i = 0; i < samples;) {
        std::size_t j = i;
        while (j < samples && draws[j] == draws[i]) ++j;
        columns.push_back(draws[i]);
        values.push_back(static_cast<real>(j - i) / static_cast<real>(samples));
        i = j;
      }
      offsets.push_back(columns.size());
    }
    if (progress && (s + 1) % 10000 == 0) {
      progress_report rep;
      rep.stage = "learn";
      rep.iteration = s + 1;
      rep.size = ns;
      rep.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress(rep);
    }
  }
  model_metadata meta;
  meta.source = "dtplan learn (" + std::to_string(samples) + " samples per state and action)";
  return sparse_mdp(static_cast<state_index>(ns), static_cast<action_index>(na), std::move(offsets), std::move(columns),
                    std::move(values), std::move(rewards), m.discount(), sparse_distribution::point(m.initial_state()),
                    std::move(meta));
}

}  // namespace dtplan
