#pragma once
/// \file
/// `Trajectory<T>` and `Noise<N>`: how the object (the ball) moves.
///
/// `Trajectory<T>`, for `const T& t`, `std::size_t k < t.num_samples()`:
/// - `t.num_samples()` → number of control steps sampled along the path;
/// - `t.position(k)` → the nominal position at step k (`typename T::point_type`).
///
/// `Noise<N>`, for `const N& n` and a `std::mt19937_64& rng`:
/// - `n.offsets()` → a range of `offset_weight {offset, probability}`: the discrete
///   distribution over neighbouring samples (offsets in discretisation steps) used by the model;
/// - `n.sample(rng)` → one continuous displacement (metres) used by the simulator.
#include <dtplan/fwd.hpp>

#include <concepts>
#include <cstddef>
#include <random>
#include <ranges>

namespace dtplan {

/// One entry of a noise model's discrete distribution: `offset` steps away, with `probability`.
struct offset_weight {
  int offset;
  real probability;
  friend bool operator==(const offset_weight&, const offset_weight&) = default;
};

template <class T>
concept Trajectory = requires(const T& t, std::size_t k) {
  typename T::point_type;
  { t.num_samples() } -> std::convertible_to<std::size_t>;
  { t.position(k) } -> std::convertible_to<typename T::point_type>;
};

template <class N>
concept Noise = requires(const N& n, std::mt19937_64& rng) {
  { n.offsets() } -> std::ranges::range;
  requires std::convertible_to<std::ranges::range_value_t<decltype(n.offsets())>, offset_weight>;
  { n.sample(rng) } -> std::convertible_to<real>;
};

}  // namespace dtplan
