#pragma once
/// \file
/// Evaluating a POMDP policy: Monte-Carlo simulation (mean discounted reward with a 95%
/// interval, fixed seeds), and exact evaluation of a belief policy on small models
/// (the belief tree the policy reaches, expanded to a horizon, with the discounted tail
/// bounded by the reward range).
#include <dtplan/concepts/policy.hpp>
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/solver/belief.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace dtplan {

/// Options of `simulate_policy`.
struct simulation_options {
  std::size_t episodes = 1000;
  std::size_t horizon = 0;     ///< steps per episode; 0: until γ^t < 1e-3 (100 when γ = 1), as pomdpsim
  std::uint64_t seed = 1;      ///< episode k draws from a generator seeded with (seed, k): reproducible
};

/// Mean discounted reward Σ_t γ^t R(s_t, a_t) over the episodes and its 95% interval
/// (normal approximation: mean ± 1.96·sd/√n).
struct simulation_result {
  real mean = 0.0;
  real half_width = 0.0;  ///< of the 95% interval
  real stddev = 0.0;
  std::size_t episodes = 0;
  std::size_t horizon = 0;
  [[nodiscard]] real low() const noexcept { return mean - half_width; }
  [[nodiscard]] real high() const noexcept { return mean + half_width; }
};

namespace detail {
template <Distribution D, class Rng>
std::uint32_t sample_index(const D& d, Rng& rng) {
  std::uniform_real_distribution<real> u(0.0, 1.0);
  real x = u(rng), acc = 0.0;
  std::uint32_t last = 0;
  for (auto [i, p] : d) {
    if (p <= 0.0) continue;
    acc += p;
    last = i;
    if (x < acc) return i;
  }
  return last;  // round-off: the last index with positive mass
}

inline std::size_t default_horizon(real gamma) {
  if (!(gamma < 1.0)) return 100;
  return std::min<std::size_t>(1000, static_cast<std::size_t>(std::ceil(std::log(1e-3) / std::log(gamma))));
}
}  // namespace detail

/// Simulates policy `p` on `m` from b0, tracking the belief with `belief_updater`.
/// The reward of a step is the expected immediate reward R(s, a) of the true state, which
/// has the mean of pomdpsim's sampled R(s, a, s′, o) with less variance.
/// \tparam P a `PolicyFor<P, belief>`: `action(p, b)`.
/// Complexity: O(episodes · horizon · (cost of action + a belief update)).
template <Pomdp M, PolicyFor<belief> P>
[[nodiscard]] simulation_result simulate_policy(const M& m, const P& p, simulation_options opt = {}) {
  if (opt.episodes == 0) throw error("simulate_policy needs at least one episode");
  const std::size_t horizon = opt.horizon ? opt.horizon : detail::default_horizon(m.discount());
  belief_updater<M> updater(m);
  const belief b0 = initial_belief(m);
  real sum = 0.0, sum_sq = 0.0;
  for (std::size_t k = 0; k < opt.episodes; ++k) {
    std::seed_seq seq{static_cast<std::uint32_t>(opt.seed), static_cast<std::uint32_t>(opt.seed >> 32),
                      static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k >> 32)};
    std::mt19937_64 rng(seq);
    belief b = b0;
    state_index s = detail::sample_index(b0, rng);
    real total = 0.0, discount = 1.0;
    for (std::size_t t = 0; t < horizon; ++t) {
      const action_index a = action(p, b);
      total += discount * m.reward(s, a);
      discount *= m.discount();
      const state_index next = detail::sample_index(m.transition(s, a), rng);
      const auto o = static_cast<observation_index>(detail::sample_index(m.observation(a, next), rng));
      auto nb = updater.try_update(b, a, o);
      if (!nb) throw error("simulate_policy: the model produced an observation of probability zero under the belief");
      b = std::move(*nb);
      s = next;
    }
    sum += total;
    sum_sq += total * total;
  }
  simulation_result r;
  r.episodes = opt.episodes;
  r.horizon = horizon;
  r.mean = sum / static_cast<real>(opt.episodes);
  const real var = opt.episodes > 1 ? std::max(0.0, (sum_sq - sum * r.mean) / static_cast<real>(opt.episodes - 1)) : 0.0;
  r.stddev = std::sqrt(var);
  r.half_width = 1.96 * r.stddev / std::sqrt(static_cast<real>(opt.episodes));
  return r;
}

/// Options of `evaluate_policy_exact`.
struct exact_evaluation_options {
  real tolerance = 1e-6;            ///< width of the returned interval (sets the horizon)
  std::size_t max_beliefs = 2000000;  ///< distinct (depth, belief) pairs before giving up with an error
};

/// The value at b0 of following `p`, as an interval [lower, upper] of width ≤ tolerance.
struct exact_evaluation_result {
  real lower = 0.0;
  real upper = 0.0;
  std::size_t horizon = 0;
  std::size_t beliefs = 0;  ///< distinct (depth, belief) nodes evaluated
};

/// Exact evaluation of a belief policy on a small discounted model: V^π_H(b0) over the belief
/// tree that π reaches, memoised on (depth, belief), plus [R_min, R_max]·γ^H/(1−γ) for the tail.
/// Throws when γ = 1 or when the tree exceeds `max_beliefs`.
template <Pomdp M, PolicyFor<belief> P>
[[nodiscard]] exact_evaluation_result evaluate_policy_exact(const M& m, const P& p,
                                                            exact_evaluation_options opt = {}) {
  const real gamma = m.discount();
  if (!(gamma < 1.0))
    throw error({.message = "exact evaluation needs a discounted model", .found = "discount " + std::to_string(gamma),
                 .hint = "use simulate_policy with a finite horizon"});
  real rmin = std::numeric_limits<real>::infinity(), rmax = -rmin;
  for (std::size_t s = 0; s < m.num_states(); ++s)
    for (std::size_t a = 0; a < m.num_actions(); ++a) {
      const real r = m.reward(static_cast<state_index>(s), static_cast<action_index>(a));
      rmin = std::min(rmin, r), rmax = std::max(rmax, r);
    }
  const real range = std::max(rmax - rmin, 1e-300);
  std::size_t horizon = 0;
  while (std::pow(gamma, static_cast<real>(horizon)) * range / (1.0 - gamma) > opt.tolerance) ++horizon;

  belief_updater<M> updater(m);
  std::map<std::pair<std::size_t, std::vector<std::int64_t>>, real> memo;
  // Recursion depth = horizon, a few hundred frames for γ ≤ 0.99 and tolerance 1e-6.
  auto eval = [&](auto&& self, const belief& b, std::size_t depth) -> real {
    if (depth == horizon) return 0.0;
    std::vector<std::int64_t> key;
    key.reserve(2 * b.size());
    for (auto [s, q] : b) key.push_back(s), key.push_back(std::llround(q * 1e12));
    auto it = memo.find({depth, key});
    if (it != memo.end()) return it->second;
    if (memo.size() >= opt.max_beliefs)
      throw error({.message = "exact evaluation reached " + std::to_string(opt.max_beliefs) + " beliefs",
                   .hint = "the model is too large for exact evaluation; use simulate_policy, or raise max_beliefs"});
    const action_index a = action(p, b);
    real v = 0.0;
    for (auto [s, q] : b) v += q * m.reward(s, a);
    std::vector<belief_successor> children;
    updater.successors(b, a, children);
    real future = 0.0;
    for (const auto& c : children) future += c.probability * self(self, c.next, depth + 1);
    v += gamma * future;
    memo.emplace(std::make_pair(depth, std::move(key)), v);
    return v;
  };
  const real v = eval(eval, initial_belief(m), 0);
  const real tail = std::pow(gamma, static_cast<real>(horizon)) / (1.0 - gamma);
  return {v + tail * rmin, v + tail * rmax, horizon, memo.size()};
}

}  // namespace dtplan
