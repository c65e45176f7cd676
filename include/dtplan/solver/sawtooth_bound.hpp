#pragma once
/// \file
/// `sawtooth_bound`: the point-set upper bound of HSVI and SARSOP.
///
/// With corner values v_c(s) (an upper bound on V* at each corner of the simplex, e.g.
/// from FIB) and points {(b_i, v_i)} with v_i ≥ V*(b_i), by the convexity of V*:
///   U(b) = min( v_c·b , min_i [ v_c·b + (v_i − v_c·b_i) · min_{s: b_i(s) > 0} b(s)/b_i(s) ] ).
/// The interpolation needs no LP. An optional Q table (FIB's) adds min(·, max_a Q_a·b),
/// which is an upper bound too and tighter than v_c·b away from the corners.
///
/// Points can be kept in groups (`set_groups`): a point only tightens U at beliefs whose support
/// holds its own, so a solver whose beliefs each lie in one slice of the states (mixed
/// observability, `state_slices`) files each point under its slice and asks a belief's own group.
#include <dtplan/concepts/distribution.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace dtplan {

class sawtooth_bound {
 public:
  sawtooth_bound() = default;
  /// \param corner_values v_c(s) ≥ V*(e_s) for every state s.
  /// \param informed optionally a Q table with max_a Q_a·b ≥ V*(b) (FIB or QMDP).
  explicit sawtooth_bound(std::vector<real> corner_values, std::optional<q_bound> informed = std::nullopt)
      : corner_(std::move(corner_values)), informed_(std::move(informed)), dense_(corner_.size(), 0.0) {}

  /// v_c·b.
  template <Distribution B>
  [[nodiscard]] real corner_value(const B& b) const {
    real v = 0.0;
    for (auto [s, p] : b) v += p * corner_[s];
    return v;
  }

  /// U(b). Complexity: O(nnz(b) + Σ_i nnz(b_i)), cut short at the first state a point has
  /// and b lacks. Uses a scratch vector: not thread-safe.
  template <Distribution B>
  [[nodiscard]] real value(const B& b, std::size_t group = 0) const {
    return value_without(b, group, nullptr);
  }

  /// min(v_c·b, max_a Q_a·b): U(b) before the points.
  template <Distribution B>
  [[nodiscard]] real base_value(const B& b) const {
    real best = corner_value(b);
    if (informed_) best = std::min(best, informed_->value(b));
    return best;
  }

  /// The minimum over points first .. num_points()−1 of their sawtooth term at b (+∞ for none).
  /// With `base_value`, this lets a caller that caches U(b) fold in only the points added since:
  /// points are only ever appended until `epoch()` changes.
  template <Distribution B>
  [[nodiscard]] real points_value(const B& b, std::size_t first, std::size_t group = 0) const {
    real best = std::numeric_limits<real>::infinity();
    const auto& points = groups_[group];
    if (first >= points.size()) return best;
    const real base = corner_value(b);
    const std::uint64_t support = scatter(b);
    for (std::size_t i = first; i < points.size(); ++i)
      if (covers(support, points[i])) best = std::min(best, term(points[i], base));
    for (auto [s, p] : b) dense_[s] = 0.0;
    return best;
  }

  /// Changes whenever points are removed or renumbered.
  [[nodiscard]] std::uint64_t epoch() const noexcept { return epoch_; }

  /// Adds (b, v) when it lowers U(b) by more than `margin`; returns whether it did.
  /// A point at a corner acts as a lowered corner value (its term is v_c·b + (v − v_c(s))·b(s)).
  /// The point keeps its own copy of b.
  template <Distribution B>
  bool add(const B& b, real v, real margin = 1e-12, std::size_t group = 0) {
    if (!(v < value(b, group) - margin)) return false;
    const real excess = v - corner_value(b);
    point pt{{}, {}, v, excess, 0};
    pt.b.reserve(b.size());
    pt.inverse.reserve(b.size());
    for (auto [s, p] : b) pt.b.add(s, p), pt.inverse.push_back(1.0 / p), pt.signature |= signature_bit(s);
    groups_[group].push_back(std::move(pt));
    ++total_;
    return true;
  }

  /// Removes points that the others (and the corners) already bound as tightly.
  /// Complexity: O(n · Σ_i nnz(b_i)). U does not rise anywhere by more than `margin`.
  void prune(real margin = 1e-12) {
    bool changed = false;
    total_ = 0;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      auto& points = groups_[g];
      std::vector<unsigned char> removed(points.size(), 0);
      for (std::size_t i = 0; i < points.size(); ++i) {
        removed[i] = 1;
        if (points[i].value < value_without(points[i].b, g, &removed) - margin) removed[i] = 0;
      }
      std::size_t out = 0;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (!removed[i]) {
          if (out != i) points[out] = std::move(points[i]);
          ++out;
        }
      changed = changed || out != points.size();
      points.resize(out);
      total_ += out;
    }
    if (changed) ++epoch_;
  }

  /// Files points under `n` groups (0 .. n−1); call before adding any.
  void set_groups(std::size_t n) {
    groups_.assign(std::max<std::size_t>(1, n), {});
    total_ = 0;
    ++epoch_;
  }
  [[nodiscard]] std::size_t num_groups() const noexcept { return groups_.size(); }
  /// Points in all groups.
  [[nodiscard]] std::size_t num_points() const noexcept { return total_; }
  /// Points in one group: what a cache of `points_value(b, first, group)` counts.
  [[nodiscard]] std::size_t num_points(std::size_t group) const noexcept { return groups_[group].size(); }
  [[nodiscard]] const std::vector<real>& corner_values() const noexcept { return corner_; }

 private:
  template <Distribution B>
  real value_without(const B& b, std::size_t group, const std::vector<unsigned char>* removed) const {
    const auto& points = groups_[group];
    const real base = corner_value(b);
    real best = base;
    if (informed_) best = std::min(best, informed_->value(b));
    if (points.empty()) return best;
    const std::uint64_t support = scatter(b);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if ((removed && (*removed)[i]) || !covers(support, points[i])) continue;
      best = std::min(best, term(points[i], base));
    }
    for (auto [s, p] : b) dense_[s] = 0.0;
    return best;
  }

  struct point {
    belief b;
    std::vector<real> inverse;  ///< 1 / b_i(s) over the support: the ratio loop multiplies
    real value;
    real excess;  ///< v_i − v_c·b_i (≤ 0 for a useful point)
    std::uint64_t signature;  ///< the support's states folded onto 64 bits (`signature_bit`)
  };

  // A point's term is finite only where b covers its support. Folding supports onto 64 bits
  // (state s to bit s mod 64) gives a test of one AND that never rejects a covering b, and rejects
  // most others without reading the point's states (exactly, with up to 64 states).
  static std::uint64_t signature_bit(state_index s) noexcept { return std::uint64_t{1} << (s & 63u); }
  static bool covers(std::uint64_t support, const point& pt) noexcept { return (pt.signature & ~support) == 0; }
  /// Scatters b into dense_ and returns its support's signature.
  template <Distribution B>
  std::uint64_t scatter(const B& b) const {
    std::uint64_t support = 0;
    for (auto [s, p] : b) dense_[s] = p, support |= signature_bit(s);
    return support;
  }

  /// v_c·b + excess_i · min_s b(s)/b_i(s), with b scattered in dense_; +∞ when the ratio is 0.
  real term(const point& pt, real base) const {
    real ratio = std::numeric_limits<real>::infinity();
    const auto idx = pt.b.indices();
    const real* inv = pt.inverse.data();
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const real x = dense_[idx[k]];
      if (x == 0.0) return std::numeric_limits<real>::infinity();
      ratio = std::min(ratio, x * inv[k]);
    }
    return base + pt.excess * ratio;
  }
  std::vector<real> corner_;
  std::optional<q_bound> informed_;
  std::vector<std::vector<point>> groups_ = std::vector<std::vector<point>>(1);
  std::size_t total_ = 0;
  mutable std::vector<real> dense_;
  std::uint64_t epoch_ = 0;
};

}  // namespace dtplan
