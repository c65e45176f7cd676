#pragma once
/// \file
/// `evaluate_policy`: the exact value of a deterministic policy, V_π = (I − γ P_π)⁻¹ R_π,
/// by Eigen's sparse LU; and `evaluate_policy_sweeps`, k in-place sweeps of the same equation.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/bellman.hpp>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace dtplan {

namespace detail {
/// Solves (I − γ P_π) V = b, b(s) = reward(s, π(s)), by sparse LU: `evaluate_policy` with the
/// rewards given by the caller (e.g. 1 per step, for expected times to absorption).
template <Mdp M, class Reward>
[[nodiscard]] std::vector<real> solve_policy_system(const M& m, const deterministic_policy& pi, real discount,
                                                    Reward reward) {
  const std::size_t n = m.num_states();
  if (pi.num_states() != n)
    throw error({.message = "policy evaluation: the policy does not fit the model",
                 .expected = std::to_string(n) + " states", .found = std::to_string(pi.num_states())});
  std::vector<Eigen::Triplet<real, int>> entries;
  entries.reserve(n * 4);
  Eigen::VectorXd b(static_cast<Eigen::Index>(n));
  for (state_index s = 0; s < n; ++s) {
    const action_index a = pi[s];
    b[s] = static_cast<real>(reward(s, a));
    entries.emplace_back(static_cast<int>(s), static_cast<int>(s), 1.0);
    // With γ = 1 an absorbing state (self-loop with probability 1, reward 0) has value 0: its row
    // 1 − 1 = 0 would make the system singular, so it is written as V(s) = 0.
    bool absorbing = discount == 1.0 && b[s] == 0.0;
    for (auto [t, p] : m.transition(s, a))
      if (p != 0.0 && t != s) absorbing = false;
    if (absorbing) continue;
    for (auto [t, p] : m.transition(s, a))
      if (p != 0.0) entries.emplace_back(static_cast<int>(s), static_cast<int>(t), -discount * p);
  }
  Eigen::SparseMatrix<real> a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  a.setFromTriplets(entries.begin(), entries.end());  // sums the diagonal with self-loops
  a.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<real>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success)
    throw error({.message = "policy evaluation: I − γ·P_π is singular",
                 .found = lu.lastErrorMessage(),
                 .hint = "with discount 1 every policy must reach an absorbing state with probability 1"});
  const Eigen::VectorXd v = lu.solve(b);
  if (lu.info() != Eigen::Success) throw error("policy evaluation: the sparse LU solve failed");
  return {v.data(), v.data() + v.size()};
}
}  // namespace detail

/// Solves (I − γ P_π) V = R_π exactly (up to rounding) with `Eigen::SparseLU` (COLAMD ordering).
///
/// Complexity: the factorisation's, which depends on the fill-in; fine for models up to about
/// 10⁵ states with few successors. Throws `error` when the system is singular, which for γ = 1
/// means that π does not reach an absorbing state with probability 1 from some state.
template <Mdp M>
[[nodiscard]] std::vector<real> evaluate_policy(const M& m, const deterministic_policy& pi, real discount) {
  return detail::solve_policy_system(m, pi, discount, [&m](state_index s, action_index a) { return m.reward(s, a); });
}

/// k Gauss–Seidel sweeps (self-loops divided out) of V = R_π + γ P_π V.
/// O(k · Σ_s |supp T(·|s,π(s))|), no allocation.
template <Mdp M>
void evaluate_policy_sweeps(const bellman_operator<M>& op, const deterministic_policy& pi, std::span<real> values,
                            std::size_t sweeps) {
  const std::size_t n = values.size();
  for (std::size_t k = 0; k < sweeps; ++k)
    for (state_index s = 0; s < n; ++s) values[s] = op.q_in_place(s, pi[s], values.data());
}

}  // namespace dtplan
