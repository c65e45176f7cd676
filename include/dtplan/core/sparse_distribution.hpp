#pragma once
/// \file
/// Sparse discrete distributions over indices, and a non-owning view of one
/// row of a CSR table. Both iterate as `weighted_index {index, probability}`,
/// so `for (auto [s, p] : m.transition(s0, a))` works on either.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// One entry of a sparse distribution.
struct weighted_index {
  std::uint32_t index;
  real probability;
  friend bool operator==(const weighted_index&, const weighted_index&) = default;
};

/// Default tolerance on |Σp − 1| for distributions that dtplan builds itself.
inline constexpr real default_sum_tolerance = 1e-9;

namespace detail {
/// Iterates two parallel arrays (indices, probabilities) as weighted_index values.
class weighted_index_iterator {
 public:
  using iterator_category = std::random_access_iterator_tag;
  using iterator_concept = std::random_access_iterator_tag;
  using value_type = weighted_index;
  using difference_type = std::ptrdiff_t;
  using reference = weighted_index;
  using pointer = void;

  weighted_index_iterator() = default;
  weighted_index_iterator(const std::uint32_t* i, const real* p) : i_(i), p_(p) {}

  weighted_index operator*() const { return {*i_, *p_}; }
  weighted_index operator[](difference_type n) const { return {i_[n], p_[n]}; }
  weighted_index_iterator& operator++() { ++i_; ++p_; return *this; }
  weighted_index_iterator operator++(int) { auto t = *this; ++*this; return t; }
  weighted_index_iterator& operator--() { --i_; --p_; return *this; }
  weighted_index_iterator operator--(int) { auto t = *this; --*this; return t; }
  weighted_index_iterator& operator+=(difference_type n) { i_ += n; p_ += n; return *this; }
  weighted_index_iterator& operator-=(difference_type n) { i_ -= n; p_ -= n; return *this; }
  friend weighted_index_iterator operator+(weighted_index_iterator it, difference_type n) { return it += n; }
  friend weighted_index_iterator operator+(difference_type n, weighted_index_iterator it) { return it += n; }
  friend weighted_index_iterator operator-(weighted_index_iterator it, difference_type n) { return it -= n; }
  friend difference_type operator-(const weighted_index_iterator& a, const weighted_index_iterator& b) { return a.i_ - b.i_; }
  friend bool operator==(const weighted_index_iterator& a, const weighted_index_iterator& b) { return a.i_ == b.i_; }
  friend auto operator<=>(const weighted_index_iterator& a, const weighted_index_iterator& b) { return a.i_ <=> b.i_; }

 private:
  const std::uint32_t* i_ = nullptr;
  const real* p_ = nullptr;
};
}  // namespace detail

/// A non-owning view of a sparse row: parallel spans of indices and probabilities.
/// This is what CSR models return from `transition(s, a)`: no copy, no allocation.
class sparse_row_view {
 public:
  sparse_row_view() = default;
  sparse_row_view(std::span<const std::uint32_t> indices, std::span<const real> probabilities)
      : indices_(indices), probabilities_(probabilities) {}

  [[nodiscard]] std::size_t size() const noexcept { return indices_.size(); }
  [[nodiscard]] bool empty() const noexcept { return indices_.empty(); }
  [[nodiscard]] std::uint32_t index(std::size_t k) const { return indices_[k]; }
  [[nodiscard]] real probability(std::size_t k) const { return probabilities_[k]; }
  [[nodiscard]] std::span<const std::uint32_t> indices() const noexcept { return indices_; }
  [[nodiscard]] std::span<const real> probabilities() const noexcept { return probabilities_; }
  [[nodiscard]] detail::weighted_index_iterator begin() const { return {indices_.data(), probabilities_.data()}; }
  [[nodiscard]] detail::weighted_index_iterator end() const {
    return {indices_.data() + indices_.size(), probabilities_.data() + probabilities_.size()};
  }

 private:
  std::span<const std::uint32_t> indices_;
  std::span<const real> probabilities_;
};

/// An owning sparse distribution: entries sorted by index, no duplicates.
///
/// Build it with `add` (duplicates are summed), or from a dense vector. `check`
/// names the offending entry; `normalise` rescales to sum one.
class sparse_distribution {
 public:
  sparse_distribution() = default;

  /// The one-point distribution on `i`.
  [[nodiscard]] static sparse_distribution point(std::uint32_t i) {
    sparse_distribution d;
    d.indices_.push_back(i);
    d.probabilities_.push_back(1.0);
    return d;
  }

  /// The uniform distribution over 0..n-1.
  [[nodiscard]] static sparse_distribution uniform(std::uint32_t n) {
    sparse_distribution d;
    d.indices_.resize(n);
    std::iota(d.indices_.begin(), d.indices_.end(), 0u);
    d.probabilities_.assign(n, n == 0 ? 0.0 : 1.0 / n);
    return d;
  }

  /// The non-zero entries of a dense vector.
  [[nodiscard]] static sparse_distribution from_dense(std::span<const real> dense) {
    sparse_distribution d;
    for (std::size_t i = 0; i < dense.size(); ++i)
      if (dense[i] != 0.0) {
        d.indices_.push_back(static_cast<std::uint32_t>(i));
        d.probabilities_.push_back(dense[i]);
      }
    return d;
  }

  /// Adds `p` to the probability of `i`; amortised O(1) when indices come in order.
  void add(std::uint32_t i, real p) {
    if (indices_.empty() || indices_.back() < i) {
      indices_.push_back(i);
      probabilities_.push_back(p);
      return;
    }
    const auto it = std::lower_bound(indices_.begin(), indices_.end(), i);
    const auto k = static_cast<std::size_t>(it - indices_.begin());
    if (it != indices_.end() && *it == i) {
      probabilities_[k] += p;
    } else {
      indices_.insert(it, i);
      probabilities_.insert(probabilities_.begin() + static_cast<std::ptrdiff_t>(k), p);
    }
  }

  /// Room for `n` entries: a distribution built with `add` then holds exactly what it needs.
  void reserve(std::size_t n) {
    indices_.reserve(n);
    probabilities_.reserve(n);
  }

  /// Removes entries whose probability is exactly zero.
  void prune_zeros() {
    std::size_t out = 0;
    for (std::size_t k = 0; k < indices_.size(); ++k)
      if (probabilities_[k] != 0.0) {
        indices_[out] = indices_[k];
        probabilities_[out++] = probabilities_[k];
      }
    indices_.resize(out);
    probabilities_.resize(out);
  }

  [[nodiscard]] std::size_t size() const noexcept { return indices_.size(); }
  [[nodiscard]] bool empty() const noexcept { return indices_.empty(); }
  [[nodiscard]] std::uint32_t index(std::size_t k) const { return indices_[k]; }
  [[nodiscard]] real probability(std::size_t k) const { return probabilities_[k]; }
  [[nodiscard]] std::span<const std::uint32_t> indices() const noexcept { return indices_; }
  [[nodiscard]] std::span<const real> probabilities() const noexcept { return probabilities_; }

  /// Probability of index `i` (zero when absent); O(log n).
  [[nodiscard]] real operator[](std::uint32_t i) const {
    const auto it = std::lower_bound(indices_.begin(), indices_.end(), i);
    return it != indices_.end() && *it == i ? probabilities_[static_cast<std::size_t>(it - indices_.begin())] : 0.0;
  }

  [[nodiscard]] real sum() const { return std::accumulate(probabilities_.begin(), probabilities_.end(), 0.0); }

  /// Rescales to sum one. Throws when the sum is not positive: there is nothing to normalise.
  void normalise() {
    const real total = sum();
    if (!(total > 0.0) || !std::isfinite(total))
      throw error({.message = "cannot normalise a distribution", .expected = "a positive finite sum",
                   .found = std::to_string(total)});
    for (real& p : probabilities_) p /= total;
  }

  /// Throws `error` naming the first entry that is not a probability, or the
  /// sum when it is further than `tolerance` from one.
  void check(real tolerance = default_sum_tolerance) const {
    for (std::size_t k = 0; k < size(); ++k)
      if (!(probabilities_[k] >= 0.0 && probabilities_[k] <= 1.0))
        throw error({.message = "entry " + std::to_string(k) + " (index " + std::to_string(indices_[k]) +
                                ") is not a probability",
                     .expected = "a value in [0, 1]", .found = std::to_string(probabilities_[k])});
    const real total = sum();
    if (!(std::abs(total - 1.0) <= tolerance))
      throw error({.message = "probabilities do not sum to one",
                   .expected = "1 within " + std::to_string(tolerance), .found = std::to_string(total),
                   .hint = "normalise() the distribution if the entries are only rounded"});
  }

  [[nodiscard]] operator sparse_row_view() const noexcept { return {indices_, probabilities_}; }
  [[nodiscard]] detail::weighted_index_iterator begin() const { return {indices_.data(), probabilities_.data()}; }
  [[nodiscard]] detail::weighted_index_iterator end() const {
    return {indices_.data() + indices_.size(), probabilities_.data() + probabilities_.size()};
  }

  friend bool operator==(const sparse_distribution&, const sparse_distribution&) = default;

 private:
  std::vector<std::uint32_t> indices_;
  std::vector<real> probabilities_;
};

/// The most probable index of `d` (the lowest on ties; 0 for an empty distribution): a model's start state.
[[nodiscard]] inline std::uint32_t most_probable(const sparse_distribution& d) {
  std::uint32_t best = 0;
  real best_p = -1.0;
  for (auto [i, p] : d)
    if (p > best_p) best = i, best_p = p;
  return best;
}

}  // namespace dtplan
