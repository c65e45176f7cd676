#pragma once
/// \file
/// Internal: the states 0 … n−1 as a list a sweep or a backup indexes (`size()`, `operator[]`), beside the
/// member lists of components and slices, which are vectors of states. Not a std::ranges view: clang 14
/// cannot check libstdc++ 12's range concepts on `std::views::iota`.
#include <dtplan/fwd.hpp>

#include <cstddef>

namespace dtplan::detail {

struct all_states {
  std::size_t n;
  [[nodiscard]] std::size_t size() const noexcept { return n; }
  [[nodiscard]] state_index operator[](std::size_t i) const noexcept { return static_cast<state_index>(i); }
};

}  // namespace dtplan::detail
