#pragma once
// Independent truths for the POMDP tests, written here rather than taken from the solvers:
//  - policy_graph_value: the exact value of executing a belief policy, by a linear solve over the policy's
//    graph (the beliefs it reaches, with the action it takes in each) — not the policy's own α·b.
//  - tight_bracket: V*(b) between H-step exhaustive belief-space VI ended at a lower bound (the best blind
//    policy) and at an upper bound (QMDP): the γ^H tail is the gap of the two, not the reward range.
#include "problems.hpp"

#include <dtplan/core/sparse_distribution.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace dtplan::test {

struct policy_graph_result {
  real value = 0.0;        ///< at the initial belief
  std::size_t nodes = 0;   ///< distinct beliefs the policy reaches
};

// The exact value at b0 of executing `policy` (anything `action(policy, belief)` accepts) with exact Bayesian
// belief updates. The reachable beliefs are found breadth first (dense, merged when equal to 1e-9); with
// a_n the action at node n and τ(n, o) the successor, the values V(n, s) for s in the support of node n solve
//   V(n, s) = R(s, a_n) + γ Σ_s' T(s' | s, a_n) Σ_o O(o | s', a_n) V(τ(n, o), s')
// by one sparse LU; the value is Σ_s b0(s) V(0, s). With γ = 1 a state that is absorbing with reward 0 under
// every action is worth 0. Nothing when the policy reaches more than max_nodes beliefs (no small controller).
template <class Policy>
std::optional<policy_graph_result> policy_graph_value(const sparse_pomdp& m, const Policy& policy,
                                                      std::size_t max_nodes = 20000) {
  const std::size_t ns = m.num_states(), no = m.num_observations();
  const real gamma = m.discount();
  std::vector<bool> goal(ns, false);
  if (!(gamma < 1.0))
    for (state_index s = 0; s < ns; ++s) {
      bool absorbing = true;
      for (action_index a = 0; a < m.num_actions() && absorbing; ++a) {
        real self = 0.0;
        for (auto [t, p] : m.transition(s, a)) self += t == s ? p : 0.0;
        absorbing = self == 1.0 && m.reward(s, a) == 0.0;
      }
      goal[s] = absorbing;
    }
  struct node {
    std::vector<real> b;
    action_index a = 0;
    std::vector<std::size_t> next;  // per observation; SIZE_MAX where P(o | b, a) = 0
  };
  std::vector<node> nodes;
  std::map<std::vector<std::int64_t>, std::size_t> index;
  auto intern = [&](std::vector<real> b) -> std::size_t {
    // The support is part of the key: beliefs equal to 1e-9 but for a state of mass below it (a rock
    // nearly known after many checks) have different (node, state) unknowns.
    std::vector<std::int64_t> key(2 * ns);
    for (std::size_t s = 0; s < ns; ++s) key[s] = std::llround(b[s] * 1e9), key[ns + s] = b[s] > 0.0;
    auto [it, fresh] = index.try_emplace(std::move(key), nodes.size());
    if (fresh) nodes.push_back({std::move(b), 0, {}});
    return it->second;
  };
  std::vector<real> b0(ns, 0.0);
  for (auto [s, p] : initial_belief(m)) b0[s] = p;
  intern(b0);
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (nodes.size() > max_nodes) return std::nullopt;
    const std::vector<real> b = nodes[n].b;
    const action_index a = action(policy, sparse_distribution::from_dense(b));
    std::vector<real> pred(ns, 0.0);
    for (state_index s = 0; s < ns; ++s)
      if (b[s] > 0.0)
        for (auto [t, p] : m.transition(s, a)) pred[t] += b[s] * p;
    std::vector<std::size_t> next(no, SIZE_MAX);
    for (observation_index o = 0; o < no; ++o) {
      std::vector<real> nb(ns, 0.0);
      real po = 0.0;
      for (state_index t = 0; t < ns; ++t)
        if (pred[t] > 0.0)
          for (auto [obs, q] : m.observation(a, t))
            if (obs == o) nb[t] += q * pred[t], po += q * pred[t];
      if (po <= 0.0) continue;
      for (real& x : nb) x /= po;
      next[o] = intern(std::move(nb));
    }
    nodes[n].a = a;
    nodes[n].next = std::move(next);
  }
  // Unknowns: (node, state) with the state in the node's support and not a goal.
  std::vector<std::vector<std::int64_t>> var(nodes.size(), std::vector<std::int64_t>(ns, -1));
  std::int64_t count = 0;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (std::size_t s = 0; s < ns; ++s)
      if (nodes[n].b[s] > 0.0 && !goal[s]) var[n][s] = count++;
  std::vector<Eigen::Triplet<real>> entries;
  Eigen::VectorXd rhs(count);
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (state_index s = 0; s < ns; ++s) {
      const std::int64_t i = var[n][s];
      if (i < 0) continue;
      const action_index a = nodes[n].a;
      rhs[i] = m.reward(s, a);
      entries.emplace_back(i, i, 1.0);
      for (auto [t, p] : m.transition(s, a))
        for (auto [o, q] : m.observation(a, t)) {
          if (p * q == 0.0 || goal[t]) continue;
          const std::size_t succ = nodes[n].next[o];
          if (succ == SIZE_MAX || var[succ][t] < 0) throw std::runtime_error("policy graph: a reachable pair lost");
          entries.emplace_back(i, var[succ][t], -gamma * p * q);
        }
    }
  Eigen::SparseMatrix<real> A(count, count);
  A.setFromTriplets(entries.begin(), entries.end());  // duplicates are summed
  Eigen::SparseLU<Eigen::SparseMatrix<real>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw std::runtime_error("policy graph: singular system (an improper policy?)");
  const Eigen::VectorXd v = lu.solve(rhs);
  real value = 0.0;
  for (std::size_t s = 0; s < ns; ++s)
    if (var[0][s] >= 0) value += b0[s] * v[var[0][s]];
  return policy_graph_result{value, nodes.size()};
}

// [lower, upper] ∋ V*(b) for a discounted POMDP: H steps of exhaustive belief-space VI ended at
// L0(b) = max_a b·α_a (α_a the exact value of always playing a, by a dense LU) ≤ V*(b), and at
// U0(b) = QMDP(b) = max_a Σ_s b(s) Q_MDP(s, a) + 1e-9 ≥ V*(b) (Q_MDP from test::mdp_values, converged to
// 1e-13). The Bellman operator is monotone, so V_H[L0] ≤ V* ≤ V_H[U0]: the width is at most γ^H·max(U0 − L0),
// not the γ^H·(R_max − R_min)/(1 − γ) of exhaustive_solver::bracket. One recursion for both ends, no memo:
// for models whose beliefs do not repeat (random dense ones), |A|^H |O|^H leaves.
inline std::pair<real, real> tight_bracket(const sparse_pomdp& m, const std::vector<real>& b, int horizon) {
  const std::size_t ns = m.num_states(), na = m.num_actions();
  const real gamma = m.discount();
  std::vector<Eigen::VectorXd> blind;
  for (action_index a = 0; a < na; ++a) {
    const auto n = static_cast<Eigen::Index>(ns);
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd r(n);
    for (state_index s = 0; s < ns; ++s) {
      r[s] = m.reward(s, a);
      for (auto [t, p] : m.transition(s, a)) A(s, t) -= gamma * p;
    }
    blind.push_back(A.partialPivLu().solve(r));
  }
  const std::vector<real> vmdp = mdp_values(m);
  std::vector<real> qmdp(ns * na);
  for (state_index s = 0; s < ns; ++s)
    for (action_index a = 0; a < na; ++a) {
      real q = m.reward(s, a);
      for (auto [t, p] : m.transition(s, a)) q += gamma * p * vmdp[t];
      qmdp[s * na + a] = q;
    }
  auto value = [&](auto&& self, const std::vector<real>& x, int h) -> std::pair<real, real> {
    real lo = -std::numeric_limits<real>::infinity(), hi = lo;
    if (h == 0) {
      for (action_index a = 0; a < na; ++a) {
        real l = 0.0, u = 1e-9;
        for (std::size_t s = 0; s < ns; ++s) l += x[s] * blind[a][static_cast<Eigen::Index>(s)], u += x[s] * qmdp[s * na + a];
        lo = std::max(lo, l), hi = std::max(hi, u);
      }
      return {lo, hi};
    }
    for (action_index a = 0; a < na; ++a) {
      real l = 0.0;
      std::vector<real> pred(ns, 0.0);
      for (state_index s = 0; s < ns; ++s) {
        l += x[s] * m.reward(s, a);
        for (auto [t, p] : m.transition(s, a)) pred[t] += x[s] * p;
      }
      real u = l;
      for (observation_index o = 0; o < m.num_observations(); ++o) {
        std::vector<real> next(ns, 0.0);
        real po = 0.0;
        for (state_index t = 0; t < ns; ++t)
          for (auto [obs, q] : m.observation(a, t))
            if (obs == o) next[t] += q * pred[t], po += q * pred[t];
        if (po <= 0.0) continue;
        for (real& y : next) y /= po;
        const auto [cl, cu] = self(self, next, h - 1);
        l += gamma * po * cl, u += gamma * po * cu;
      }
      lo = std::max(lo, l), hi = std::max(hi, u);
    }
    return {lo, hi};
  };
  return value(value, b, horizon);
}

}  // namespace dtplan::test
