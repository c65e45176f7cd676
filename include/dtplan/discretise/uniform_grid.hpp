#pragma once
/// \file
/// `uniform_grid<N>`: a box sampled at a fixed step per axis, ends included.
///
/// Axis k has round((upper − lower) / step) + 1 points lower + j·step, the
/// convention of the paper's system (a 2 cm grid over [−0.13, 0.13] has 14 points).
/// The extent must be a whole number of steps (within 1e-9 of a step): otherwise
/// the last cell would be cut short and "nearest representative" would not hold.
/// Cells are indexed in mixed radix, axis 0 fastest.
#include <dtplan/core/error.hpp>
#include <dtplan/space/box.hpp>
#include <dtplan/space/mixed_radix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace dtplan {

template <std::size_t N>
class uniform_grid {
 public:
  using point_type = point<N>;
  using cell_type = std::array<std::size_t, N>;

  /// The most cells a grid indexes (2^40): beyond it no model over it fits in memory.
  static constexpr std::size_t max_cells = std::size_t{1} << 40;

  uniform_grid() = default;

  /// Throws when the box is invalid, a step is not positive, or an extent is not a whole number of steps.
  uniform_grid(const box<N>& region, const point<N>& step) : region_(region), step_(step) {
    region_.validate();
    cell_type counts{};
    for (std::size_t k = 0; k < N; ++k) {
      if (!(step_[k] > 0.0) || !std::isfinite(step_[k]))
        throw error({.message = "grid step on axis " + std::to_string(k) + " is not positive",
                     .expected = "a step > 0", .found = std::to_string(step_[k])});
      const real steps = (region_.upper[k] - region_.lower[k]) / step_[k];
      const real whole = std::round(steps);
      if (std::abs(steps - whole) > 1e-9 * std::max<real>(1.0, whole))
        throw error({.message = "grid extent on axis " + std::to_string(k) + " is not a whole number of steps",
                     .expected = "(upper - lower) / step an integer",
                     .found = std::to_string(steps),
                     .hint = "adjust the bounds or the step so that the grid ends on the upper bound"});
      if (!(whole < max_cells))
        throw error({.message = "grid on axis " + std::to_string(k) + " has too many cells",
                     .expected = "at most " + std::to_string(max_cells) + " cells per axis",
                     .found = std::to_string(steps + 1.0), .hint = "use a coarser step"});
      counts[k] = static_cast<std::size_t>(whole) + 1;
    }
    std::size_t total = 1;  // checked before anything indexes the product
    for (std::size_t k = 0; k < N; ++k) {
      if (counts[k] > max_cells / total)
        throw error({.message = "the grid has too many cells", .expected = "at most " + std::to_string(max_cells) + " cells",
                     .found = "more (the product of the axes' counts)", .hint = "use coarser steps"});
      total *= counts[k];
    }
    radix_ = mixed_radix<N>(counts);
  }

  [[nodiscard]] std::size_t size() const noexcept { return radix_.size(); }
  [[nodiscard]] const box<N>& region() const noexcept { return region_; }
  [[nodiscard]] const point<N>& step() const noexcept { return step_; }
  [[nodiscard]] std::size_t count(std::size_t axis) const { return radix_.radices()[axis]; }
  [[nodiscard]] const mixed_radix<N>& radix() const noexcept { return radix_; }

  /// Inside the box, with a tolerance of 1e-9 of a step for rounding in the caller's arithmetic.
  [[nodiscard]] bool contains(const point<N>& x) const {
    for (std::size_t k = 0; k < N; ++k) {
      const real tol = 1e-9 * step_[k];
      if (!(x[k] >= region_.lower[k] - tol && x[k] <= region_.upper[k] + tol)) return false;
    }
    return true;
  }

  /// The per-axis cell of x; throws when x is outside the box.
  [[nodiscard]] cell_type cell(const point<N>& x) const {
    if (!contains(x)) throw out_of_box(x);
    cell_type c{};
    for (std::size_t k = 0; k < N; ++k) {
      const auto j = static_cast<long long>(std::llround((x[k] - region_.lower[k]) / step_[k]));
      c[k] = static_cast<std::size_t>(std::clamp<long long>(j, 0, static_cast<long long>(count(k)) - 1));
    }
    return c;
  }

  [[nodiscard]] std::size_t index(const point<N>& x) const { return radix_.index(cell(x)); }
  [[nodiscard]] std::size_t index_of(const cell_type& c) const { return radix_.index(c); }
  [[nodiscard]] cell_type cell_of(std::size_t i) const { return radix_.digits(i); }

  [[nodiscard]] point<N> representative(std::size_t i) const {
    const cell_type c = radix_.digits(i);
    point<N> x{};
    for (std::size_t k = 0; k < N; ++k) x[k] = region_.lower[k] + static_cast<real>(c[k]) * step_[k];
    return x;
  }

  /// The cell `delta` steps away from i on `axis`, or nothing when that leaves the grid.
  [[nodiscard]] std::optional<std::size_t> neighbour(std::size_t i, std::size_t axis, long long delta) const {
    cell_type c = radix_.digits(i);
    const long long j = static_cast<long long>(c[axis]) + delta;
    if (j < 0 || j >= static_cast<long long>(count(axis))) return std::nullopt;
    c[axis] = static_cast<std::size_t>(j);
    return radix_.index(c);
  }

  /// The axis-adjacent cells of i (up to 2N), in order axis 0 −, axis 0 +, axis 1 −, ...
  [[nodiscard]] std::vector<std::size_t> neighbours(std::size_t i) const {
    std::vector<std::size_t> out;
    out.reserve(2 * N);
    for (std::size_t k = 0; k < N; ++k)
      for (long long d : {-1LL, 1LL})
        if (auto j = neighbour(i, k, d)) out.push_back(*j);
    return out;
  }

 private:
  [[nodiscard]] error out_of_box(const point<N>& x) const {
    std::string found = "(";
    for (std::size_t k = 0; k < N; ++k) found += (k ? ", " : "") + std::to_string(x[k]);
    std::string expected = "a point in [";
    for (std::size_t k = 0; k < N; ++k)
      expected += (k ? "] x [" : "") + std::to_string(region_.lower[k]) + ", " + std::to_string(region_.upper[k]);
    return error({.message = "point outside the grid", .expected = expected + "]", .found = found + ")"});
  }

  box<N> region_{};
  point<N> step_{};
  mixed_radix<N> radix_{};
};

}  // namespace dtplan
