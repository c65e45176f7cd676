#pragma once
/// \file
/// `small_distribution<Capacity>`: a sparse distribution stored inline, without allocation.
/// What implicit models return from `transition(s, a)`: a solver sweeping ten million states
/// calls it a hundred million times per sweep, and a heap allocation per call would dominate.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace dtplan {

/// Up to `Capacity` entries, kept sorted by index with duplicates summed. Models `Distribution`.
/// Complexity: `add` is O(size) (insertion into a sorted array); everything else O(1).
template <std::size_t Capacity>
class small_distribution {
 public:
  static constexpr std::size_t capacity = Capacity;

  small_distribution() = default;

  [[nodiscard]] static small_distribution point(std::uint32_t i) {
    small_distribution d;
    d.add(i, 1.0);
    return d;
  }

  /// Adds p to the probability of i. Throws `error` when a new index would exceed the capacity.
  void add(std::uint32_t i, real p) {
    std::size_t k = size_;
    while (k > 0 && indices_[k - 1] > i) --k;
    if (k > 0 && indices_[k - 1] == i) {
      probabilities_[k - 1] += p;
      return;
    }
    if (size_ == Capacity)
      throw error({.message = "too many successors for an inline distribution",
                   .expected = "at most " + std::to_string(Capacity) + " entries",
                   .found = std::to_string(Capacity + 1),
                   .hint = "reduce the noise neighbour count or the controller's outcomes"});
    for (std::size_t j = size_; j > k; --j) {
      indices_[j] = indices_[j - 1];
      probabilities_[j] = probabilities_[j - 1];
    }
    indices_[k] = i;
    probabilities_[k] = p;
    ++size_;
  }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] std::uint32_t index(std::size_t k) const { return indices_[k]; }
  [[nodiscard]] real probability(std::size_t k) const { return probabilities_[k]; }
  [[nodiscard]] real sum() const noexcept {
    real s = 0.0;
    for (std::size_t k = 0; k < size_; ++k) s += probabilities_[k];
    return s;
  }
  /// Probability of index i (zero when absent).
  [[nodiscard]] real operator[](std::uint32_t i) const noexcept {
    for (std::size_t k = 0; k < size_; ++k)
      if (indices_[k] == i) return probabilities_[k];
    return 0.0;
  }

  [[nodiscard]] detail::weighted_index_iterator begin() const { return {indices_.data(), probabilities_.data()}; }
  [[nodiscard]] detail::weighted_index_iterator end() const {
    return {indices_.data() + size_, probabilities_.data() + size_};
  }
  [[nodiscard]] operator sparse_row_view() const noexcept {
    return {std::span<const std::uint32_t>(indices_.data(), size_), std::span<const real>(probabilities_.data(), size_)};
  }

 private:
  // Left uninitialised on purpose: only the first size_ entries are ever read, and zeroing
  // 768 bytes per call would cost more than computing the successors.
  std::array<std::uint32_t, Capacity> indices_;
  std::array<real, Capacity> probabilities_;
  std::size_t size_ = 0;
};

}  // namespace dtplan
