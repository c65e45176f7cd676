#pragma once
/// \file
/// Internal: the checks that builders apply as entries arrive.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <string>

namespace dtplan::detail {

inline std::string number(real x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

inline void require_index(std::size_t value, std::size_t bound, const char* what) {
  if (value >= bound)
    throw error({.message = std::string(what) + " index out of range",
                 .expected = "an index below " + std::to_string(bound), .found = std::to_string(value)});
}

inline void require_probability(real p, const std::string& where) {
  if (!(p >= 0.0 && p <= 1.0))
    throw error({.message = "invalid probability for " + where, .expected = "a value in [0, 1]", .found = number(p)});
}

inline void require_finite(real x, const std::string& where) {
  if (!std::isfinite(x))
    throw error({.message = "non-finite value for " + where, .expected = "a finite number", .found = number(x)});
}

inline void require_discount(real g) {
  if (!(g > 0.0 && g <= 1.0))
    throw error({.message = "invalid discount", .expected = "a value in (0, 1]", .found = number(g)});
}

inline void require_row_sum(real sum, real tolerance, const std::string& row) {
  if (!(std::abs(sum - 1.0) <= tolerance))
    throw error({.message = "probabilities of " + row + " do not sum to one",
                 .expected = "1 within " + number(tolerance), .found = number(sum)});
}

/// A start distribution over `num_states` states: indices in range, probabilities in [0, 1], summing to one.
template <class Distribution>
void require_start_distribution(const Distribution& d, std::size_t num_states, real tolerance) {
  for (auto [s, p] : d) {
    require_index(s, num_states, "initial-state");
    require_probability(p, "the start probability of state " + std::to_string(s));
  }
  require_row_sum(d.sum(), tolerance, "the start distribution");
}

/// Every CSR row r in [0, rows) sums to one within `tolerance`; `row_name(r)` names a row that does not.
template <class Offsets, class Values, class RowName>
void require_rows_sum_to_one(const Offsets& offsets, const Values& values, std::size_t rows, real tolerance,
                             RowName row_name) {
  for (std::size_t r = 0; r < rows; ++r) {
    real sum = 0.0;
    for (auto k = offsets[r]; k < offsets[r + 1]; ++k) sum += values[k];
    if (!(std::abs(sum - 1.0) <= tolerance)) require_row_sum(sum, tolerance, row_name(r));
  }
}

/// CSR row offsets never decrease (`what` names the arrays in the message).
template <class Offsets>
void require_nondecreasing_offsets(const Offsets& offsets, std::size_t rows, const char* what) {
  for (std::size_t r = 0; r < rows; ++r)
    if (offsets[r] > offsets[r + 1]) throw error(std::string(what) + " decrease at row " + std::to_string(r));
}

}  // namespace dtplan::detail
