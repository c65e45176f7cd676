#pragma once
/// \file
/// `line_trajectory`: the paper's straight line (x + a)/b = t, y = c, z = d, travelled at a
/// constant velocity per control step.
#include <dtplan/core/error.hpp>
#include <dtplan/space/box.hpp>

#include <cmath>
#include <cstddef>
#include <string>

namespace dtplan {

/// The object moves from `start` by `velocity` (metres per control step, along the unit
/// `direction`) at every control step; `samples` control steps are sampled, k = 0..samples-1:
/// position(k) = start + k · velocity · direction. With the paper's direction (1, 0, 0) this is
/// x = x̂ + V_x·k with y and z constant. A velocity of 0 is a static object.
///
/// `bump_sigma` > 0 adds the authors' deterministic bump (their `getNoisyPoses`): sample k moves
/// by φ_σ(k − (K − 1)/2) · `bump`, with φ_σ the density of N(0, σ²); with the authors' σ = 1 and
/// `bump` = (0, 0, 0.01) that is at most 0.40 cm along z, at the middle sample.
///
/// Complexity: O(1) per position. Models `Trajectory`.
struct line_trajectory {
  using point_type = point<3>;

  point<3> start{-0.10, 0.53, 0.35};  ///< position at control step 0 (the paper's Δ0)
  point<3> direction{1.0, 0.0, 0.0};  ///< unit direction of travel
  real velocity = 0.02;               ///< metres per control step (V_x)
  std::size_t samples = 9;            ///< control steps sampled
  real bump_sigma = 0.0;              ///< σ of the deterministic bump, in samples (0: none)
  point<3> bump{0.0, 0.0, 0.0};       ///< the bump's direction times metres per unit of density

  [[nodiscard]] std::size_t num_samples() const noexcept { return samples; }

  [[nodiscard]] point<3> position(std::size_t k) const noexcept {
    point<3> p = start;
    for (std::size_t i = 0; i < 3; ++i) p[i] += static_cast<real>(k) * velocity * direction[i];
    if (bump_sigma > 0.0) {
      const real z = (static_cast<real>(k) - 0.5 * static_cast<real>(samples - 1)) / bump_sigma;
      const real density = std::exp(-0.5 * z * z) / (bump_sigma * std::sqrt(2.0 * 3.14159265358979323846));
      for (std::size_t i = 0; i < 3; ++i) p[i] += density * bump[i];
    }
    return p;
  }

  /// Throws `error` unless there is at least one sample, the direction is a unit vector and
  /// every value is finite.
  void validate() const {
    if (samples == 0)
      throw error({.message = "a line trajectory needs samples", .expected = "at least 1", .found = "0"});
    real n2 = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!std::isfinite(start[i]) || !std::isfinite(direction[i]))
        throw error("line trajectory: start and direction must be finite");
      n2 += direction[i] * direction[i];
    }
    if (std::abs(n2 - 1.0) > 1e-9)
      throw error({.message = "line trajectory direction is not a unit vector", .expected = "|direction| = 1",
                   .found = std::to_string(std::sqrt(n2)), .hint = "divide the direction by its length"});
    if (!std::isfinite(velocity)) throw error("line trajectory: the velocity must be finite");
    if (!(bump_sigma >= 0.0) || !std::isfinite(bump_sigma))
      throw error({.message = "line trajectory: the bump's sigma is negative", .expected = "sigma >= 0",
                   .found = std::to_string(bump_sigma)});
  }
};

}  // namespace dtplan
