#pragma once
/// \file
/// The point-based backup shared by SARSOP, PBVI and Perseus.
///
/// At belief b, for each action a and observation o pick α_{a,o} = argmax_{α ∈ Γ} α·τ(b,a,o)
/// (at observations with P(o|b,a) = 0 any vector will do: it weighs only states off the
/// support, and the vector best at b is taken), then
///   α_a(s) = R(s, a) + γ Σ_s′ T(s′|s,a) Σ_o O(o|a,s′) α_{a,o}(s′),
/// and keep the α_a with the largest α_a·b. The result is the value of an executable
/// conditional plan (do a, then follow α_{a,o}'s plan), so max over Γ stays a lower bound.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/solver/belief.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace dtplan {

/// Index of the vector of Γ maximising α·b, and that value (index 0 and −∞ for an empty Γ).
template <Distribution B>
[[nodiscard]] std::pair<std::uint32_t, real> best_alpha(const std::vector<alpha_vector>& gamma, const B& b) {
  std::uint32_t arg = 0;
  real best = -std::numeric_limits<real>::infinity();
  for (std::size_t k = 0; k < gamma.size(); ++k) {
    const real v = gamma[k].dot(b);
    if (v > best) best = v, arg = static_cast<std::uint32_t>(k);
  }
  return {arg, best};
}

/// y(s′) = Σ_o O(o|a,s′) α_{a,o}(s′), the value after landing in s′, with α_{a,o}(s′) from
/// `alpha_at(o, s′)`.
template <Pomdp M, class AlphaAt>
[[nodiscard]] real observation_mix(const M& m, action_index a, state_index s2, AlphaAt&& alpha_at) {
  real x = 0.0;
  for (auto [o, q] : m.observation(a, s2)) x += q * alpha_at(o, s2);
  return x;
}

/// α_a(s) = R(s, a) + γ Σ_s′ T(s′|s,a) y(s′), with y(s′) from `y_at(s′)` (`observation_mix`).
template <Pomdp M, class YAt>
[[nodiscard]] real backed_up_value(const M& m, action_index a, state_index s, YAt&& y_at) {
  real x = 0.0;
  for (auto [s2, t] : m.transition(s, a)) x += t * y_at(s2);
  return m.reward(s, a) + m.discount() * x;
}

/// The workspace of `backup_alpha_values`: y(s′) memoised within one call.
struct alpha_backup_scratch {
  std::vector<real> y;
  std::vector<std::uint32_t> stamp;  ///< y[s′] is this call's when stamp[s′] == call
  std::uint32_t call = 0;
};

/// α_a(s) for the states s of `rows` (in order) into `out`, with α_{a,o}(s′) from `alpha_at(o, s′)`:
/// for a solver whose vectors hold values on a slice of the states (mixed observability), or any
/// subset. y(s′) is computed once per successor state reached, so the cost is the rows' transitions
/// plus the observations of the states they reach, not O(nnz(O_a)).
template <Pomdp M, class Rows, class AlphaAt>
  requires requires(const Rows& r, std::size_t i) {
    { r.size() } -> std::convertible_to<std::size_t>;
    { r[i] } -> std::convertible_to<state_index>;
  }
void backup_alpha_values(const M& m, action_index a, const Rows& rows, AlphaAt&& alpha_at, alpha_backup_scratch& w,
                         std::vector<real>& out) {
  if (w.y.size() != m.num_states()) w.y.assign(m.num_states(), 0.0), w.stamp.assign(m.num_states(), 0), w.call = 0;
  if (++w.call == 0) std::fill(w.stamp.begin(), w.stamp.end(), 0), w.call = 1;
  const auto y_at = [&](state_index s2) {
    if (w.stamp[s2] != w.call) w.y[s2] = observation_mix(m, a, s2, alpha_at), w.stamp[s2] = w.call;
    return w.y[s2];
  };
  out.clear();
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) out.push_back(backed_up_value(m, a, static_cast<state_index>(rows[i]), y_at));
}

/// α_a(s) = R(s, a) + γ Σ_s′ T(s′|s,a) Σ_o O(o|a,s′) Γ[choice[o]](s′) over every state: the formula
/// of `backup_alpha_values`, with y(s′) for every state computed in one pass first (every state is
/// reached, so no memo is needed). `scratch` is resized to |S|. Complexity: O(nnz(T_a) + nnz(O_a)).
template <Pomdp M>
[[nodiscard]] alpha_vector backup_alpha_vector(const M& m, action_index a, const std::vector<alpha_vector>& gamma,
                                               std::span<const std::uint32_t> choice, std::vector<real>& scratch) {
  const std::size_t ns = m.num_states();
  const auto alpha_at = [&](observation_index o, state_index s2) { return gamma[choice[o]].values[s2]; };
  scratch.resize(ns);
  for (std::size_t s2 = 0; s2 < ns; ++s2) scratch[s2] = observation_mix(m, a, static_cast<state_index>(s2), alpha_at);
  alpha_vector alpha;
  alpha.action = a;
  alpha.values.resize(ns);
  for (std::size_t s = 0; s < ns; ++s)
    alpha.values[s] = backed_up_value(m, a, static_cast<state_index>(s), [&](state_index s2) { return scratch[s2]; });
  return alpha;
}

/// The workspace of `point_based_backup`: an updater and scratch vectors.
template <Pomdp M>
struct backup_workspace {
  explicit backup_workspace(const M& m) : updater(m), choice(m.num_observations(), 0) {}
  belief_updater<M> updater;
  std::vector<belief_successor> successors;
  std::vector<std::uint32_t> choice;
  std::vector<std::uint32_t> best_choice;
  std::vector<real> scratch;
};

/// The point-based backup of Γ at b: the new vector and its value at b.
/// Precondition: Γ is not empty. Complexity: O(|A|·(|O|·|Γ|·nnz(τ) + update)) + one vector build.
template <Pomdp M>
[[nodiscard]] std::pair<alpha_vector, real> point_based_backup(const M& m, backup_workspace<M>& w,
                                                               const std::vector<alpha_vector>& gamma,
                                                               const belief& b) {
  const auto fallback = best_alpha(gamma, b).first;
  real best_value = -std::numeric_limits<real>::infinity();
  action_index best_a = 0;
  for (action_index a = 0; a < m.num_actions(); ++a) {
    real v = 0.0;
    for (auto [s, p] : b) v += p * m.reward(s, a);
    w.updater.successors(b, a, w.successors);
    std::fill(w.choice.begin(), w.choice.end(), fallback);
    real future = 0.0;
    for (const auto& c : w.successors) {
      const auto [k, value] = best_alpha(gamma, c.next);
      w.choice[c.observation] = k;
      future += c.probability * value;
    }
    v += m.discount() * future;
    if (v > best_value) best_value = v, best_a = a, w.best_choice = w.choice;
  }
  return {backup_alpha_vector(m, best_a, gamma, w.best_choice, w.scratch), best_value};
}

}  // namespace dtplan
