#pragma once
/// \file
/// `gaussian_neighbours` and `no_noise`: how the object strays from its nominal trajectory.
#include <dtplan/concepts/trajectory.hpp>
#include <dtplan/core/error.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

namespace dtplan {

/// The paper's noise model, in two forms.
///
/// - For the discretised model, `offsets()`: a distribution over `neighbours` consecutive
///   sample offsets o = round(μ) − h, ..., round(μ) + h (h = neighbours / 2, `neighbours` odd),
///   with weights ∝ exp(−(o − μ)² / 2σ²), normalised. μ and σ are in discretisation steps
///   (samples of the trajectory); μ ≠ 0 is a shifted trajectory. σ = 0 is the point mass on
///   round(μ). The model truncates offsets that leave the trajectory and renormalises.
/// - For simulation, `sample(rng)`: one coordinate's displacement in metres, Gaussian with mean
///   μ·metres_per_step and standard deviation σ·metres_per_step (draw it once per coordinate).
///
/// Complexity: O(neighbours) per `offsets()` call. Models `Noise`.
struct gaussian_neighbours {
  real mu = 0.0;                 ///< mean, in discretisation steps
  real sigma = 1.0;              ///< standard deviation, in discretisation steps (>= 0)
  std::size_t neighbours = 5;    ///< number of neighbouring samples (odd, >= 1)
  real metres_per_step = 0.02;   ///< one discretisation step in metres, for `sample`

  /// Throws `error` when σ < 0, μ is not finite or the neighbour count is even or zero.
  void validate() const {
    if (!(sigma >= 0.0) || !std::isfinite(sigma))
      throw error({.message = "noise sigma is negative", .expected = "sigma >= 0", .found = std::to_string(sigma)});
    if (!std::isfinite(mu)) throw error("noise mu must be finite");
    if (neighbours == 0 || neighbours % 2 == 0)
      throw error({.message = "noise neighbour count must be odd", .expected = "1, 3, 5, ...",
                   .found = std::to_string(neighbours), .hint = "the neighbours are centred on round(mu)"});
    if (!(metres_per_step >= 0.0)) throw error("noise metres_per_step must be >= 0");
  }

  [[nodiscard]] std::vector<offset_weight> offsets() const {
    const int centre = static_cast<int>(std::lround(mu));
    if (sigma == 0.0) return {offset_weight{centre, 1.0}};
    const int h = static_cast<int>(neighbours / 2);
    std::vector<offset_weight> out;
    out.reserve(neighbours);
    real total = 0.0;
    for (int o = centre - h; o <= centre + h; ++o) {
      const real z = (static_cast<real>(o) - mu) / sigma;
      const real w = std::exp(-0.5 * z * z);
      out.push_back({o, w});
      total += w;
    }
    for (auto& e : out) e.probability /= total;
    return out;
  }

  template <class Rng>
  [[nodiscard]] real sample(Rng& rng) const {
    if (sigma == 0.0) return mu * metres_per_step;
    std::normal_distribution<real> n(mu * metres_per_step, sigma * metres_per_step);
    return n(rng);
  }
};

/// No noise: the object follows its trajectory exactly. Models `Noise`.
struct no_noise {
  [[nodiscard]] std::array<offset_weight, 1> offsets() const noexcept { return {offset_weight{0, 1.0}}; }
  template <class Rng>
  [[nodiscard]] real sample(Rng&) const noexcept {
    return 0.0;
  }
  void validate() const noexcept {}
};

}  // namespace dtplan
