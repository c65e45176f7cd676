#pragma once
/// \file
/// Norms for distances between the robot and the object: `l1` and `l2`.
#include <dtplan/space/box.hpp>

#include <cmath>
#include <cstddef>

namespace dtplan {

/// The L1 (Manhattan) norm of a − b.
struct l1 {
  static constexpr const char* name = "l1";
  template <std::size_t N>
  [[nodiscard]] static real distance(const point<N>& a, const point<N>& b) noexcept {
    real s = 0.0;
    for (std::size_t i = 0; i < N; ++i) s += std::abs(a[i] - b[i]);
    return s;
  }
};

/// The L2 (Euclidean) norm of a − b.
struct l2 {
  static constexpr const char* name = "l2";
  template <std::size_t N>
  [[nodiscard]] static real distance(const point<N>& a, const point<N>& b) noexcept {
    real s = 0.0;
    for (std::size_t i = 0; i < N; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
  }
};

}  // namespace dtplan
