#pragma once
/// \file
/// `Distribution<D>`: a finite sparse distribution over indices.
///
/// Required expressions, for `const D& d` and `std::size_t k < d.size()`:
/// - `d.size()` → `std::size_t`: number of stored entries;
/// - `d.index(k)` → an unsigned index; `d.probability(k)` → `real`;
/// - `for (auto [i, p] : d)`: iteration as `weighted_index`.
/// Entries are stored with distinct indices; zero entries may be stored.
#include <dtplan/core/sparse_distribution.hpp>

#include <concepts>
#include <cstddef>
#include <ranges>

namespace dtplan {

template <class D>
concept Distribution = std::ranges::range<const D> &&
    std::convertible_to<std::ranges::range_value_t<const D>, weighted_index> &&
    requires(const D& d, std::size_t k) {
      { d.size() } -> std::convertible_to<std::size_t>;
      { d.index(k) } -> std::convertible_to<std::uint32_t>;
      { d.probability(k) } -> std::convertible_to<real>;
    };

}  // namespace dtplan
