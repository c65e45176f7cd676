#pragma once
/// \file
/// `bellman_operator`: one-state Bellman backups over any `Mdp`, with a fast path
/// over the row-grouped CSR arrays of a `TabularMdp`; `greedy_policy` and `start_value`.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace dtplan {

/// How far ahead (in non-zeros) a CSR sweep asks the cache for value-vector entries: the columns are known
/// long before the gathers need them, and once the value vector outgrows the cache the gathers, not the
/// streaming, set the pace. Two requests per row (its first and fifth entry that far ahead) cut a sweep of
/// the 10⁶-state random model by 10–15 % (CPU time) and cost nothing at 10⁵ states; one per entry cost more
/// in instructions than it saved (benchmarks/mdp.cpp, bm_sweep and bm_sweep_compact).
namespace detail {
inline constexpr std::size_t gather_prefetch_distance = 64;
}  // namespace detail

/// The best action of a backup and its value.
struct backup_result {
  real value;
  action_index action;
};

/// Backups (LV)(s) = max_a [R(s,a) + γ Σ_s' T(s'|s,a) V(s')] for one state at a time.
///
/// \tparam M an `Mdp`; when it is a `TabularMdp` the backup reads the CSR arrays through
///   raw pointers (no virtual calls, no allocation, contiguous rows); otherwise it calls
///   `m.transition(s, a)` and iterates the distribution it returns.
/// The operator holds a reference to `m`, which must outlive it. Complexity of `backup(s)`:
/// O(Σ_a |supp T(·|s,a)|). Ties between actions go to the lowest index.
template <Mdp M>
class bellman_operator {
 public:
  bellman_operator(const M& m, real discount)
      : m_(m), num_actions_(static_cast<action_index>(m.num_actions())), discount_(discount) {
    if constexpr (TabularMdp<M>) {
      offsets_ = std::span<const nnz_index>(m.row_offsets()).data();
      columns_ = std::span<const state_index>(m.columns()).data();
      probabilities_ = std::span<const real>(m.probabilities()).data();
      rewards_ = std::span<const real>(m.rewards()).data();
      nnz_ = std::span<const state_index>(m.columns()).size();
    }
  }

  [[nodiscard]] std::size_t num_states() const { return m_.num_states(); }
  [[nodiscard]] action_index num_actions() const noexcept { return num_actions_; }
  [[nodiscard]] real discount() const noexcept { return discount_; }
  [[nodiscard]] const M& model() const noexcept { return m_; }

  /// Σ_s' T(s'|s,a) V(s'). Summed with four independent partial sums (k mod 4), in the same order
  /// on both paths: rows are short (a few successors), and one accumulator would make the sum wait
  /// on the latency of every multiply-add in turn.
  [[nodiscard]] real expectation(state_index s, action_index a, const real* v) const {
    if constexpr (TabularMdp<M>) {
      const std::size_t row = std::size_t{s} * num_actions_ + a;
      const nnz_index first = offsets_[row], last = offsets_[row + 1];
      // As compact_value_iteration.hpp's sweep: the gathers of later rows asked for early.
      if (last + detail::gather_prefetch_distance + 4 < nnz_) {
        __builtin_prefetch(v + columns_[first + detail::gather_prefetch_distance]);
        __builtin_prefetch(v + columns_[first + detail::gather_prefetch_distance + 4]);
      }
      return sum4(last - first, [&](std::size_t k) { return probabilities_[first + k] * v[columns_[first + k]]; });
    } else {
      const auto d = m_.transition(s, a);
      return sum4(d.size(), [&](std::size_t k) { return d.probability(k) * v[d.index(k)]; });
    }
  }

  [[nodiscard]] real reward(state_index s, action_index a) const {
    if constexpr (TabularMdp<M>)
      return rewards_[std::size_t{s} * num_actions_ + a];
    else
      return static_cast<real>(m_.reward(s, a));
  }

  /// Q(s, a) = R(s,a) + γ Σ_s' T(s'|s,a) V(s').
  [[nodiscard]] real q(state_index s, action_index a, const real* v) const {
    return reward(s, a) + discount_ * expectation(s, a, v);
  }

  /// T(s|s,a), the self-loop probability (zero when s is not a successor).
  [[nodiscard]] real self_loop(state_index s, action_index a) const {
    if constexpr (TabularMdp<M>) {
      const std::size_t row = std::size_t{s} * num_actions_ + a;
      for (nnz_index k = offsets_[row], e = offsets_[row + 1]; k < e; ++k)
        if (columns_[k] == s) return probabilities_[k];
      return 0.0;
    } else {
      const auto d = m_.transition(s, a);
      for (std::size_t k = 0; k < d.size(); ++k)
        if (d.index(k) == s) return d.probability(k);
      return 0.0;
    }
  }

  /// The fixed point in V(s) of Q(s, a) with the other states' values held: with p = T(s|s,a),
  /// [R(s,a) + γ Σ_{t≠s} T(t|s,a) V(t)] / (1 − γp) — Gauss–Seidel for the linear system, which divides
  /// by the diagonal. Equals `q` when there is no self-loop; when γp = 1 it falls back to `q`.
  [[nodiscard]] real q_in_place(state_index s, action_index a, const real* v) const {
    // One pass: the expectation (in `expectation`'s order) and the self-loop probability together.
    real p = 0.0, full;
    if constexpr (TabularMdp<M>) {
      const std::size_t row = std::size_t{s} * num_actions_ + a;
      const nnz_index first = offsets_[row];
      full = sum4(offsets_[row + 1] - first, [&](std::size_t k) {
        const state_index t = columns_[first + k];
        const real pk = probabilities_[first + k];
        p = t == s ? pk : p;
        return pk * v[t];
      });
    } else {
      const auto d = m_.transition(s, a);
      full = sum4(d.size(), [&](std::size_t k) {
        const auto t = d.index(k);
        const real pk = d.probability(k);
        p = t == s ? pk : p;
        return pk * v[t];
      });
    }
    if (p == 0.0 || discount_ * p >= 1.0) return reward(s, a) + discount_ * full;
    return (reward(s, a) + discount_ * (full - p * v[s])) / (1.0 - discount_ * p);
  }

  /// max_a of `q_in_place` and its argmax: the exact solution for state s given the others. As a map of
  /// the other states' values it is monotone and raises by at most γc when they rise by c ≥ 0
  /// (the factor is γ(1−p)/(1−γp) ≤ γ), and V* is its fixed point: the bounds of Gauss–Seidel hold for it.
  [[nodiscard]] backup_result backup_in_place(state_index s, const real* v) const {
    backup_result best{-std::numeric_limits<real>::infinity(), 0};
    for (action_index a = 0; a < num_actions_; ++a) {
      const real value = q_in_place(s, a, v);
      if (value > best.value) best = {value, a};
    }
    if (!(best.value > -std::numeric_limits<real>::infinity())) best.value = q_in_place(s, 0, v);
    return best;
  }

  /// max_a Q(s, a) and its argmax.
  [[nodiscard]] backup_result backup(state_index s, const real* v) const {
    backup_result best{-std::numeric_limits<real>::infinity(), 0};
    for (action_index a = 0; a < num_actions_; ++a) {
      const real value = q(s, a, v);
      if (value > best.value) best = {value, a};
    }
    if (!(best.value > -std::numeric_limits<real>::infinity())) best.value = q(s, 0, v);  // NaN propagates
    return best;
  }

 private:
  template <class Term>
  static real sum4(std::size_t count, Term term) {
    real a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
    std::size_t k = 0;
    for (; k + 4 <= count; k += 4) {
      a0 += term(k);
      a1 += term(k + 1);
      a2 += term(k + 2);
      a3 += term(k + 3);
    }
    for (; k < count; ++k) a0 += term(k);
    return (a0 + a1) + (a2 + a3);
  }

  const M& m_;
  action_index num_actions_;
  real discount_;
  const nnz_index* offsets_ = nullptr;
  const state_index* columns_ = nullptr;
  const real* probabilities_ = nullptr;
  const real* rewards_ = nullptr;
  std::size_t nnz_ = 0;
};

/// The policy greedy with respect to `values` (lowest action index on ties). O(nnz).
template <Mdp M>
[[nodiscard]] deterministic_policy greedy_policy(const M& m, std::span<const real> values) {
  const bellman_operator<M> op(m, static_cast<real>(m.discount()));
  deterministic_policy pi(m.num_states(), 0);
  for (state_index s = 0; s < m.num_states(); ++s) pi.set(s, op.backup(s, values.data()).action);
  return pi;
}

/// The policy greedy with respect to `values`, actions whose Q is within `tie_tolerance` of the
/// best counted as equal and the lowest index among them kept: what a planner that compares
/// values computed in another order (another tool, exact arithmetic) picks on symmetric ties.
template <Mdp M>
[[nodiscard]] deterministic_policy greedy_policy(const M& m, std::span<const real> values, real tie_tolerance) {
  const bellman_operator<M> op(m, static_cast<real>(m.discount()));
  deterministic_policy pi(m.num_states(), 0);
  for (state_index s = 0; s < m.num_states(); ++s) {
    const real best = op.backup(s, values.data()).value;
    for (action_index a = 0; a < m.num_actions(); ++a)
      if (op.q(s, a, values.data()) >= best - tie_tolerance) {
        pi.set(s, a);
        break;
      }
  }
  return pi;
}

/// ‖LV − V‖∞, the Bellman residual of `values` under discount `discount`. O(nnz).
template <Mdp M>
[[nodiscard]] real bellman_residual(const M& m, std::span<const real> values, real discount) {
  const bellman_operator<M> op(m, discount);
  real r = 0.0;
  for (state_index s = 0; s < m.num_states(); ++s) {
    const real d = op.backup(s, values.data()).value - values[s];
    r = d > r ? d : (-d > r ? -d : r);
  }
  return r;
}

/// The value of the start: Σ_s b0(s) V(s) when the model has a start distribution
/// (`initial_distribution()`), else V(initial_state()).
template <Mdp M>
[[nodiscard]] real start_value(const M& m, std::span<const real> values) {
  if constexpr (requires { m.initial_distribution(); }) {
    real acc = 0.0;
    for (auto [s, p] : m.initial_distribution()) acc += p * values[s];
    return acc;
  } else {
    return values[m.initial_state()];
  }
}

}  // namespace dtplan
