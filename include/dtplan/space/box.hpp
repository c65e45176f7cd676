#pragma once
/// \file
/// Axis-aligned boxes in R^N: the continuous spaces that discretisers cover.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>

namespace dtplan {

template <std::size_t N>
using point = std::array<real, N>;

/// The closed box [lower, upper] in R^N.
template <std::size_t N>
struct box {
  point<N> lower{};
  point<N> upper{};

  static constexpr std::size_t dimension = N;

  /// Throws unless lower ≤ upper on every axis and both are finite.
  void validate() const {
    for (std::size_t k = 0; k < N; ++k)
      if (!(std::isfinite(lower[k]) && std::isfinite(upper[k]) && lower[k] <= upper[k]))
        throw error({.message = "invalid box on axis " + std::to_string(k),
                     .expected = "finite bounds with lower <= upper",
                     .found = "[" + std::to_string(lower[k]) + ", " + std::to_string(upper[k]) + "]"});
  }

  [[nodiscard]] bool contains(const point<N>& x, real tolerance = 0.0) const {
    for (std::size_t k = 0; k < N; ++k)
      if (!(x[k] >= lower[k] - tolerance && x[k] <= upper[k] + tolerance)) return false;
    return true;
  }

  [[nodiscard]] point<N> clamp(point<N> x) const {
    for (std::size_t k = 0; k < N; ++k) x[k] = x[k] < lower[k] ? lower[k] : (x[k] > upper[k] ? upper[k] : x[k]);
    return x;
  }

  [[nodiscard]] point<N> extent() const {
    point<N> e{};
    for (std::size_t k = 0; k < N; ++k) e[k] = upper[k] - lower[k];
    return e;
  }
};

}  // namespace dtplan
