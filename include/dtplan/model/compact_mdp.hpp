#pragma once
/// \file
/// `compact_mdp<Probability, Offset>`: a copy of a tabular MDP's CSR arrays at a chosen storage precision
/// and offset width, for sweeps that stream the model from memory.
///
/// A Jacobi sweep reads every non-zero once: with `double` probabilities and 32-bit columns that is
/// 12 bytes per non-zero, plus an 8-byte offset and an 8-byte reward per row. `compact_mdp<float>` stores
/// 8 bytes per non-zero and a 4-byte offset (`Offset = std::uint32_t`, checked to fit), so on models larger
/// than the cache a sweep moves about 30 % fewer bytes.
///
/// Rounding the probabilities changes the model, so the copy keeps what is needed to bound the change
/// against the model it was made from (the one whose V* the solvers certify):
/// - `deficit(row)` = Σ p − Σ p̃ over the row (p the original probabilities, p̃ the stored ones), stored as a
///   `Probability` too; a sweep adds c·deficit to the row's expectation, so that what is left of the
///   rounding is Σ (p̃ − p)(V − c), which is small when c is the middle of V's range (values far from zero
///   with a narrow range, the usual case of discounted rewards, lose almost nothing);
/// - `rounding_error()` = e = max over rows of Σ |p − p̃|. Each p − p̃ is exact in `double` (p̃ is p rounded),
///   and Σ p V = Σ p̃ V + c·deficit + Σ (p − p̃)(V − c) + c·(Σ (p − p̃) − deficit), so in every row
///   |Σ p̃ V + c·deficit − Σ p V| ≤ e·(‖V − c‖∞ + u·|c|), u the unit roundoff of `Probability` (the stored
///   deficit's rounding). As for the `double` sweeps, the rounding of the sums themselves (a few ulp of
///   ‖V‖∞) is not counted.
/// `solve(value_iteration{...}, compact)` (solver/compact_value_iteration.hpp) folds that into its bound.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace dtplan {

template <std::floating_point Probability = float, std::unsigned_integral Offset = std::uint32_t>
class compact_mdp {
 public:
  using probability_type = Probability;
  using offset_type = Offset;

  /// Copies `m`'s arrays at this precision. Throws `error` when the non-zeros do not fit `Offset`.
  template <TabularMdp M>
  explicit compact_mdp(const M& m)
      : num_states_(static_cast<state_index>(m.num_states())),
        num_actions_(static_cast<action_index>(m.num_actions())),
        discount_(static_cast<real>(m.discount())),
        columns_(m.columns().begin(), m.columns().end()),
        rewards_(m.rewards().begin(), m.rewards().end()),
        initial_(m.initial_distribution()) {
    const std::span<const nnz_index> offsets = m.row_offsets();
    const std::span<const real> p = m.probabilities();
    if (p.size() > std::numeric_limits<Offset>::max())
      throw error({.message = "the model has too many non-zeros for the compact copy's offsets",
                   .expected = "at most " + std::to_string(std::numeric_limits<Offset>::max()) + " non-zeros",
                   .found = std::to_string(p.size()),
                   .hint = "use compact_mdp<Probability, std::uint64_t>"});
    row_offsets_.assign(offsets.begin(), offsets.end());
    probabilities_.resize(p.size());
    const std::size_t rows = offsets.size() - 1;
    deficits_.resize(rows);
    for (std::size_t r = 0; r < rows; ++r) {
      real deficit = 0.0, spread = 0.0;
      for (nnz_index k = offsets[r]; k < offsets[r + 1]; ++k) {
        probabilities_[k] = static_cast<Probability>(p[k]);
        const real change = p[k] - static_cast<real>(probabilities_[k]);
        deficit += change;
        spread += std::abs(change);
      }
      deficits_[r] = static_cast<Probability>(deficit);
      rounding_error_ = std::max(rounding_error_, spread);
    }
  }

  [[nodiscard]] state_index num_states() const noexcept { return num_states_; }
  [[nodiscard]] action_index num_actions() const noexcept { return num_actions_; }
  [[nodiscard]] real discount() const noexcept { return discount_; }
  [[nodiscard]] std::size_t num_transitions() const noexcept { return columns_.size(); }
  [[nodiscard]] real reward(state_index s, action_index a) const { return rewards_[row(s, a)]; }
  [[nodiscard]] const sparse_distribution& initial_distribution() const noexcept { return initial_; }
  [[nodiscard]] state_index initial_state() const { return most_probable(initial_); }

  /// T̃(· | s, a) as stored, probabilities widened to `real` (the rounded model, for generic algorithms).
  [[nodiscard]] sparse_distribution transition(state_index s, action_index a) const {
    const std::size_t r = row(s, a);
    sparse_distribution d;
    for (std::size_t k = row_offsets_[r]; k < row_offsets_[r + 1]; ++k)
      d.add(columns_[k], static_cast<real>(probabilities_[k]));
    return d;
  }

  [[nodiscard]] std::size_t row(state_index s, action_index a) const noexcept {
    return std::size_t{s} * num_actions_ + a;
  }
  [[nodiscard]] std::span<const Offset> row_offsets() const noexcept { return row_offsets_; }
  [[nodiscard]] std::span<const state_index> columns() const noexcept { return columns_; }
  [[nodiscard]] std::span<const Probability> probabilities() const noexcept { return probabilities_; }
  [[nodiscard]] std::span<const Probability> deficits() const noexcept { return deficits_; }
  [[nodiscard]] std::span<const real> rewards() const noexcept { return rewards_; }

  /// e: |Σ p̃ V + c·deficit − Σ p V| ≤ e·(‖V − c‖∞ + u·|c|) in every row (file comment).
  [[nodiscard]] real rounding_error() const noexcept { return rounding_error_; }
  /// The unit roundoff u of `Probability`, which the deficit term carries.
  [[nodiscard]] static constexpr real unit_roundoff() noexcept {
    return std::numeric_limits<Probability>::epsilon() / 2;
  }

  /// Bytes a sweep streams from the model: offsets, columns, probabilities, deficits, rewards.
  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    return row_offsets_.size() * sizeof(Offset) + columns_.size() * sizeof(state_index) +
           probabilities_.size() * sizeof(Probability) + deficits_.size() * sizeof(Probability) +
           rewards_.size() * sizeof(real);
  }

 private:
  state_index num_states_;
  action_index num_actions_;
  real discount_;
  std::vector<Offset> row_offsets_;
  std::vector<state_index> columns_;
  std::vector<Probability> probabilities_;
  std::vector<Probability> deficits_;
  std::vector<real> rewards_;
  sparse_distribution initial_;
  real rounding_error_ = 0.0;
};

}  // namespace dtplan
