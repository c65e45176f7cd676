#pragma once
/// \file
/// Monte-Carlo statistics of simulated episodes: rates with Wilson 95% intervals, steps to
/// catch (mean with a normal 95% interval of the mean, median, 2.5/97.5 percentiles), and
/// the comparison of a model-checked probability with a simulated frequency.
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace dtplan {

/// A closed interval [lower, upper].
struct interval {
  real lower = std::numeric_limits<real>::quiet_NaN();
  real upper = std::numeric_limits<real>::quiet_NaN();
  [[nodiscard]] bool contains(real x) const noexcept { return x >= lower && x <= upper; }
};

/// The Wilson score interval of a binomial proportion k/n at z (1.96: 95%). n = 0 gives [0, 1].
[[nodiscard]] inline interval wilson_interval(std::size_t k, std::size_t n, real z = 1.96) {
  if (n == 0) return {0.0, 1.0};
  const real nn = static_cast<real>(n), p = static_cast<real>(k) / nn, z2 = z * z;
  const real centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const real half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max<real>(0.0, centre - half), std::min<real>(1.0, centre + half)};
}

/// The q-quantile (q ∈ [0, 1]) of `values` by linear interpolation between order statistics
/// (type 7, as numpy's default). NaN for an empty sample.
[[nodiscard]] inline real quantile(std::vector<real> values, real q) {
  if (values.empty()) return std::numeric_limits<real>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const real h = (static_cast<real>(values.size()) - 1) * std::clamp<real>(q, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<real>(lo)) * (values[hi] - values[lo]);
}

/// Summary of a sample of step counts.
struct step_statistics {
  std::size_t count = 0;
  real mean = std::numeric_limits<real>::quiet_NaN();
  real median = std::numeric_limits<real>::quiet_NaN();
  real stddev = std::numeric_limits<real>::quiet_NaN();  ///< sample standard deviation (n − 1)
  interval mean_interval{};  ///< mean ± 1.96 · stddev / √n
  interval range_95{};       ///< 2.5% and 97.5% quantiles
};

[[nodiscard]] inline step_statistics summarise_steps(const std::vector<real>& steps) {
  step_statistics s;
  s.count = steps.size();
  if (steps.empty()) return s;
  real sum = 0.0;
  for (real x : steps) sum += x;
  s.mean = sum / static_cast<real>(steps.size());
  real ss = 0.0;
  for (real x : steps) ss += (x - s.mean) * (x - s.mean);
  s.stddev = steps.size() > 1 ? std::sqrt(ss / static_cast<real>(steps.size() - 1)) : 0.0;
  const real half = 1.96 * s.stddev / std::sqrt(static_cast<real>(steps.size()));
  s.mean_interval = {s.mean - half, s.mean + half};
  s.median = quantile(steps, 0.5);
  s.range_95 = {quantile(steps, 0.025), quantile(steps, 0.975)};
  return s;
}

/// A model-checked probability beside the simulated frequency of the same event.
struct model_gap {
  real model = 0.0;          ///< e.g. P=? [ F "unsafe" ] of the induced DTMC
  real simulated = 0.0;      ///< k / n
  interval simulated_95{};   ///< Wilson 95%
  bool agrees = true;        ///< the model's value lies in the simulated interval
  std::string note;          ///< empty when they agree; else what the disagreement means
};

/// Compares `model` with k events in n episodes. Disagreement beyond the interval is the
/// model–reality gap the paper warns of (its section 6): the note says which way it goes.
[[nodiscard]] inline model_gap compare_with_model(real model, std::size_t k, std::size_t n) {
  model_gap g;
  g.model = model;
  g.simulated = n ? static_cast<real>(k) / static_cast<real>(n) : 0.0;
  g.simulated_95 = wilson_interval(k, n);
  g.agrees = g.simulated_95.contains(model);
  if (!g.agrees)
    g.note = g.simulated > model
                 ? "the simulation collides more often than the model predicts: the discrete model misses what the "
                   "continuous scene does (noise off the trajectory, the arm's links, the reached positions)"
                 : "the simulation collides less often than the model predicts: the model's noise over trajectory "
                   "samples is more pessimistic than the continuous noise";
  return g;
}

}  // namespace dtplan
