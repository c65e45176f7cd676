#pragma once
/// \file
/// `engine::repeated_multiply(system, x, settings)`: x ← b + A·x, k times, the one engine of every
/// bounded operator (X, U<=k / F<=k / G<=k, C<=k, I=k; as Storm's `Multiplier::repeatedMultiply` with b
/// or without). Exact in floating point: k products, no tolerance, so the status stays `exact`.
#include <dtplan/fwd.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dtplan::engine {

struct step_settings {
  std::uint64_t steps = 0;
  bool clamp_to_one = false;        ///< min(·, 1) after every product (probabilities over the whole chain)
  bool stop_at_fixed_point = false;  ///< stop early when a product changes nothing (exact comparison)
};

/// `x` holds the start vector (one value per row) and receives the result; returns the products made.
inline std::size_t repeated_multiply(const fixpoint_system& m, std::vector<real>& x, const step_settings& settings) {
  std::vector<real> y(m.size());
  std::size_t made = 0;
  for (std::uint64_t step = 0; step < settings.steps; ++step) {
    for (std::size_t i = 0; i < m.size(); ++i) {
      real sum = m.b[i];
      for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) sum += m.values[e] * x[m.columns[e]];
      y[i] = settings.clamp_to_one ? std::min(sum, real{1}) : sum;
    }
    x.swap(y);
    ++made;
    if (settings.stop_at_fixed_point && x == y) break;
  }
  return made;
}

}  // namespace dtplan::engine
