#pragma once
/// \file
/// `lookahead_policy`: acting by one step of lookahead on an alpha-vector value,
/// action(b) = argmax_a R(b, a) + γ Σ_o P(o | b, a) V(τ(b, a, o)) with V(b) = max_α α·b,
/// the rule APPL's pomdpsim and pomdpeval apply to a .policy file. It ignores the vectors'
/// action tags, so it earns V(b0) only when V is uniformly improvable
/// (V ≤ the Bellman backup of V along the beliefs reached), as the SARSOP-like solver's Γ is at
/// its expanded beliefs; simulating both rules shows what a peer's simulator will report.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/solver/belief.hpp>

#include <limits>
#include <vector>

namespace dtplan {

/// One-step lookahead on `values` over `m`; both are referenced, not copied, and must outlive it.
/// Not thread-safe: it keeps the belief updater's scratch space.
template <Pomdp M>
class lookahead_policy {
 public:
  lookahead_policy(const M& m, const alpha_vector_policy& values) : m_(&m), values_(&values), updater_(m) {}

  /// R(b, a) + γ Σ_o P(o | b, a) V(τ(b, a, o)).
  [[nodiscard]] real q_value(const belief& b, action_index a) const {
    real q = 0.0;
    for (auto [s, p] : b) q += p * m_->reward(s, a);
    updater_.successors(b, a, successors_);
    for (const auto& next : successors_) q += m_->discount() * next.probability * value(*values_, next.next);
    return q;
  }

  /// The first action of largest q_value.
  [[nodiscard]] action_index choose(const belief& b) const {
    action_index best = 0;
    real best_q = -std::numeric_limits<real>::infinity();
    for (std::size_t a = 0; a < m_->num_actions(); ++a) {
      const real q = q_value(b, static_cast<action_index>(a));
      if (q > best_q) best_q = q, best = static_cast<action_index>(a);
    }
    return best;
  }

 private:
  const M* m_;
  const alpha_vector_policy* values_;
  mutable belief_updater<M> updater_;
  mutable std::vector<belief_successor> successors_;
};

template <Pomdp M>
[[nodiscard]] action_index action(const lookahead_policy<M>& p, const belief& b) {
  return p.choose(b);
}

}  // namespace dtplan
