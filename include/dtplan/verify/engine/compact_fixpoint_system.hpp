#pragma once
/// \file
/// `engine::compact_fixpoint_system<Value, Offset>`: a copy of a `fixpoint_system` (x = A·x + b) with A's
/// entries stored as `float` and 32-bit offsets, for interval iteration sweeps that stream the matrix from
/// memory (compact_interval_iteration.hpp).
///
/// A sweep of the double system reads 12 bytes per non-zero (an 8-byte value, a 4-byte column) and 16 per
/// row (an 8-byte offset, b); this copy reads 8 per non-zero and 20 per row (a 4-byte offset, b in double,
/// two 4-byte deficits), so on a chain with ~8 successors per state about 25 % fewer bytes.
///
/// Rounding A changes the system, so the copy is made such that bounds computed on it still hold for
/// the system as read:
/// - every entry is rounded down (toward zero): Ã ≤ A elementwise. Each A_ij − Ã_ij is then exact in
///   `double` (Sterbenz's lemma; below the normal range of `Value`, both are on A_ij's grid);
/// - each row keeps its deficit d_i = Σ_j (A_ij − Ã_ij) ≥ 0 as a pair `deficit_lo[i]` ≤ d_i ≤ `deficit_hi[i]`:
///   the `double` sum of k exact non-negative terms is within a relative (k − 1)·2⁻⁵³ of d_i, and one step
///   of `Value` beyond its rounding (a relative 2⁻²⁴ or more for `float`) covers that for any row of fewer
///   than 2²⁹ entries;
/// - b stays `double` (one value per row, and it carries the probability of reaching the target in one step).
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace dtplan::engine {

template <std::floating_point Value = float, std::unsigned_integral Offset = std::uint32_t>
class compact_fixpoint_system {
 public:
  using value_type = Value;
  using offset_type = Offset;

  /// Copies `m` with its entries rounded down to `Value`. Throws `error` when the non-zeros do not fit
  /// `Offset`, or when an entry is negative or not finite (A is a matrix of probabilities).
  explicit compact_fixpoint_system(const fixpoint_system& m)
      : columns_(m.columns), b_(m.b), components_(m.components) {
    const std::size_t rows = m.size(), nnz = m.values.size();
    if (nnz > std::numeric_limits<Offset>::max()) {
      std::string expected = "at most ";  // appended: GCC 12's -Wrestrict misfires on "literal" + std::string
      expected += std::to_string(std::numeric_limits<Offset>::max());
      expected += " non-zeros";
      throw error({.message = "the equation system has too many non-zeros for the compact copy's offsets",
                   .expected = std::move(expected),
                   .found = std::to_string(nnz),
                   .hint = "use compact_fixpoint_system<Value, std::uint64_t>, or double storage"});
    }
    offsets_.assign(m.offsets.begin(), m.offsets.end());
    values_.resize(nnz);
    deficit_lo_.resize(rows);
    deficit_hi_.resize(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      real deficit = 0.0;
      for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) {
        const real a = m.values[e];
        if (!(a >= 0.0) || !std::isfinite(a)) {
          std::string message = "row ";
          message += std::to_string(i);
          message += " of the equation system has an entry that is not a probability";
          throw error({.message = std::move(message), .expected = "a finite non-negative value", .found = std::to_string(a)});
        }
        values_[e] = round_down(a);
        deficit += a - static_cast<real>(values_[e]);  // exact: Ã_ij ≤ A_ij on A_ij's grid
      }
      deficit_lo_[i] = deficit > 0.0 ? step_down(round_down(deficit)) : Value{0};
      deficit_hi_[i] = deficit > 0.0 ? step_up(round_up(deficit)) : Value{0};
    }
  }

  [[nodiscard]] std::size_t size() const noexcept { return b_.size(); }
  [[nodiscard]] std::size_t num_entries() const noexcept { return values_.size(); }

  [[nodiscard]] std::span<const Offset> offsets() const noexcept { return offsets_; }
  [[nodiscard]] std::span<const state_index> columns() const noexcept { return columns_; }
  [[nodiscard]] std::span<const Value> values() const noexcept { return values_; }  ///< Ã ≤ A
  [[nodiscard]] std::span<const real> b() const noexcept { return b_; }
  /// deficit_lo[i] ≤ Σ_j (A_ij − Ã_ij) ≤ deficit_hi[i], both ≥ 0 (0 when the row's entries are all exact).
  [[nodiscard]] std::span<const Value> deficit_lo() const noexcept { return deficit_lo_; }
  [[nodiscard]] std::span<const Value> deficit_hi() const noexcept { return deficit_hi_; }
  /// The source's row ranges (strongly connected components, sinks first; fixpoint_system.hpp).
  [[nodiscard]] std::span<const std::size_t> components() const noexcept { return components_; }

  /// Bytes a sweep streams from the copy: offsets, columns, values, b, deficits.
  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    return offsets_.size() * sizeof(Offset) + columns_.size() * sizeof(state_index) + values_.size() * sizeof(Value) +
           b_.size() * sizeof(real) + (deficit_lo_.size() + deficit_hi_.size()) * sizeof(Value);
  }

 private:
  // x ≥ 0 rounded to a `Value` not above it (the cast rounds to nearest).
  static Value round_down(real x) {
    Value v = static_cast<Value>(x);
    if (static_cast<real>(v) > x) v = std::nextafter(v, Value{0});
    return v;
  }
  static Value round_up(real x) {
    Value v = static_cast<Value>(x);
    if (static_cast<real>(v) < x) v = std::nextafter(v, std::numeric_limits<Value>::infinity());
    return v;
  }
  static Value step_down(Value v) { return v > Value{0} ? std::nextafter(v, Value{0}) : v; }
  static Value step_up(Value v) { return std::nextafter(v, std::numeric_limits<Value>::infinity()); }

  std::vector<Offset> offsets_;
  std::vector<state_index> columns_;
  std::vector<Value> values_;
  std::vector<real> b_;
  std::vector<Value> deficit_lo_, deficit_hi_;
  std::vector<std::size_t> components_;
};

}  // namespace dtplan::engine
