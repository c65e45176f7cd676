#pragma once
/// \file
/// `HumanModel<H>`: the human arm a task must keep clear of, and `no_human`.
#include <dtplan/space/box.hpp>

#include <concepts>
#include <limits>

namespace dtplan {

/// Required, for `const H& h`, `point<3> p, ball`, `real progress ∈ [0, 1]`:
/// - `h.enabled()` → whether the arm is considered at all;
/// - `h.distance(p, ball, progress)` → the smallest distance from point p (the robot hand) to
///   the arm when the object is at `ball`, `progress` of the way along its trajectory;
/// - `h.radius()` → the arm radius r_h; the robot is unsafe when the distance is ≤ r_h.
template <class H>
concept HumanModel = requires(const H& h, const point<3>& p, const point<3>& ball, real progress) {
  { h.enabled() } -> std::convertible_to<bool>;
  { h.distance(p, ball, progress) } -> std::convertible_to<real>;
  { h.radius() } -> std::convertible_to<real>;
};

/// No human arm: nothing is ever unsafe. Models `HumanModel`.
struct no_human {
  [[nodiscard]] static constexpr bool enabled() noexcept { return false; }
  [[nodiscard]] static real distance(const point<3>&, const point<3>&, real) noexcept {
    return std::numeric_limits<real>::infinity();
  }
  [[nodiscard]] static constexpr real radius() noexcept { return 0.0; }
};

}  // namespace dtplan
