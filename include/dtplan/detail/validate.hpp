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

}  // namespace dtplan::detail
