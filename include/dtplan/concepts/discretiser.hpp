#pragma once
/// \file
/// `Discretiser<D>`: the paper's D, a map from a continuous space onto indices 0..size()-1.
///
/// Required, for `const D& d`, `typename D::point_type p`, `std::size_t i < d.size()`:
/// - `d.size()` → number of cells;
/// - `d.contains(p)` → whether p lies in the discretised region;
/// - `d.index(p)` → the cell of p (precondition: `contains(p)`; throws `error` otherwise);
/// - `d.representative(i)` → the point that stands for cell i.
/// Laws (tests/core/discretise.cpp): index(representative(i)) == i; representative(index(p))
/// is the nearest representative to p.
#include <concepts>
#include <cstddef>

namespace dtplan {

template <class D>
concept Discretiser = requires(const D& d, const typename D::point_type& p, std::size_t i) {
  typename D::point_type;
  { d.size() } -> std::convertible_to<std::size_t>;
  { d.contains(p) } -> std::convertible_to<bool>;
  { d.index(p) } -> std::convertible_to<std::size_t>;
  { d.representative(i) } -> std::convertible_to<typename D::point_type>;
};

}  // namespace dtplan
