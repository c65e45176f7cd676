#pragma once
// Small POMDPs built by hand for the pomdp tests, and an independent exact solver:
// exhaustive belief-space value iteration to a finite horizon (memoised recursion over
// the belief tree), which brackets V* by the discounted tail of the rewards.
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>
#include <dtplan/solver/belief.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <vector>

namespace dtplan::test {

// The tiger problem (Kaelbling, Littman, Cassandra 1998): states tiger-left (0), tiger-right (1);
// actions listen (0), open-left (1), open-right (2); observations hear-left (0), hear-right (1).
// Listening costs 1 and hears the correct side with 0.85; opening the tiger's door costs 100,
// the other door pays 10, and both reset the problem with a uniform observation.
inline sparse_pomdp tiger(real discount) {
  sparse_pomdp_builder b(2, 3, 2);
  for (state_index s = 0; s < 2; ++s) {
    b.add_transition(s, 0, s, 1.0);
    for (action_index a = 1; a < 3; ++a) b.add_transition(s, a, 0, 0.5).add_transition(s, a, 1, 0.5);
    b.set_reward(s, 0, -1.0);
    b.set_reward(s, 1, s == 0 ? -100.0 : 10.0);
    b.set_reward(s, 2, s == 1 ? -100.0 : 10.0);
    b.add_observation(0, s, s, 0.85).add_observation(0, s, 1 - s, 0.15);
    for (action_index a = 1; a < 3; ++a) b.add_observation(a, s, 0, 0.5).add_observation(a, s, 1, 0.5);
  }
  b.set_discount(discount);
  return std::move(b).build();
}

// A random dense POMDP (every row has full support), rewards in [-1, 1], deterministic in `seed`.
inline sparse_pomdp random_pomdp(state_index ns, action_index na, observation_index no, real discount,
                                 std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(0.05, 1.0), r(-1.0, 1.0);
  sparse_pomdp_builder b(ns, na, no);
  for (state_index s = 0; s < ns; ++s)
    for (action_index a = 0; a < na; ++a) {
      std::vector<real> row(ns);
      real sum = 0.0;
      for (auto& x : row) sum += (x = u(rng));
      for (state_index t = 0; t < ns; ++t) b.add_transition(s, a, t, row[t] / sum);
      b.set_reward(s, a, r(rng));
    }
  for (action_index a = 0; a < na; ++a)
    for (state_index s = 0; s < ns; ++s) {
      std::vector<real> row(no);
      real sum = 0.0;
      for (auto& x : row) sum += (x = u(rng) * u(rng));
      for (observation_index o = 0; o < no; ++o) b.add_observation(a, s, o, row[o] / sum);
    }
  b.set_discount(discount);
  return std::move(b).build();
}

// A POMDP whose observation is the next state itself, over a random sparse MDP; start state 0.
inline sparse_pomdp fully_observable(state_index ns, action_index na, real discount, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(0.0, 1.0), r(-1.0, 2.0);
  sparse_pomdp_builder b(ns, na, ns);
  for (state_index s = 0; s < ns; ++s)
    for (action_index a = 0; a < na; ++a) {
      const state_index t1 = static_cast<state_index>(rng() % ns), t2 = static_cast<state_index>(rng() % ns);
      const real p = u(rng);
      b.add_transition(s, a, t1, p).add_transition(s, a, t2, 1.0 - p);
      b.set_reward(s, a, r(rng));
    }
  for (action_index a = 0; a < na; ++a)
    for (state_index s = 0; s < ns; ++s) b.add_observation(a, s, s, 1.0);
  b.set_discount(discount);
  b.set_initial_belief(sparse_distribution::point(0));
  return std::move(b).build();
}

// V* of the underlying MDP by value iteration to 1e-12 (written here, independent of the library's solvers).
inline std::vector<real> mdp_values(const sparse_pomdp& m) {
  std::vector<real> v(m.num_states(), 0.0), next(v.size());
  for (int it = 0; it < 100000; ++it) {
    real diff = 0.0;
    for (state_index s = 0; s < m.num_states(); ++s) {
      real best = -std::numeric_limits<real>::infinity();
      for (action_index a = 0; a < m.num_actions(); ++a) {
        real x = m.reward(s, a);
        for (auto [t, p] : m.transition(s, a)) x += m.discount() * p * v[t];
        best = std::max(best, x);
      }
      next[s] = best;
      diff = std::max(diff, std::abs(next[s] - v[s]));
    }
    v.swap(next);
    if (diff < 1e-13) break;
  }
  return v;
}

// Exhaustive belief-space value iteration: V_H(b) = max_a [R(b,a) + γ Σ_o P(o|b,a) V_{H-1}(τ(b,a,o))],
// by recursion over dense beliefs, memoised on (depth, belief rounded to 1e-12).
class exhaustive_solver {
 public:
  explicit exhaustive_solver(const sparse_pomdp& m) : m_(m) {}

  real value(const std::vector<real>& b, int horizon) {
    if (horizon == 0) return 0.0;
    std::vector<long long> key{horizon};
    for (real p : b) key.push_back(std::llround(p * 1e12));
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    const std::size_t ns = m_.num_states();
    real best = -std::numeric_limits<real>::infinity();
    for (action_index a = 0; a < m_.num_actions(); ++a) {
      real v = 0.0;
      std::vector<real> pred(ns, 0.0);
      for (state_index s = 0; s < ns; ++s) {
        v += b[s] * m_.reward(s, a);
        for (auto [t, p] : m_.transition(s, a)) pred[t] += b[s] * p;
      }
      for (observation_index o = 0; o < m_.num_observations(); ++o) {
        std::vector<real> next(ns, 0.0);
        real po = 0.0;
        for (state_index t = 0; t < ns; ++t)
          for (auto [obs, q] : m_.observation(a, t))
            if (obs == o) next[t] += q * pred[t], po += q * pred[t];
        if (po <= 0.0) continue;
        for (real& x : next) x /= po;
        v += m_.discount() * po * value(next, horizon - 1);
      }
      best = std::max(best, v);
    }
    memo_[key] = best;
    return best;
  }

  // [V_H(b) + γ^H R_min/(1−γ), V_H(b) + γ^H R_max/(1−γ)] contains V*(b).
  std::pair<real, real> bracket(const std::vector<real>& b, int horizon) {
    real rmin = std::numeric_limits<real>::infinity(), rmax = -rmin;
    for (auto r : m_.rewards()) rmin = std::min(rmin, r), rmax = std::max(rmax, r);
    const real tail = std::pow(m_.discount(), horizon) / (1.0 - m_.discount());
    const real v = value(b, horizon);
    return {v + tail * rmin, v + tail * rmax};
  }

 private:
  const sparse_pomdp& m_;
  std::map<std::vector<long long>, real> memo_;
};

/// A sparse belief as a dense vector of length n (the exhaustive solver works on dense beliefs).
inline std::vector<real> dense(const belief& b, std::size_t n) {
  std::vector<real> d(n, 0.0);
  for (auto [s, p] : b) d[s] = p;
  return d;
}

}  // namespace dtplan::test
