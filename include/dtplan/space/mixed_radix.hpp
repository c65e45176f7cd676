#pragma once
/// \file
/// Mixed-radix indexing: a tuple of digits (d0, ..., dN-1) with d_k < radix_k maps
/// to one index, the first digit varying fastest. Combined state spaces
/// (hand cell × grasp × ball sample) are products indexed this way.
#include <dtplan/core/error.hpp>

#include <array>
#include <cstddef>
#include <limits>
#include <string>

namespace dtplan {

template <std::size_t N>
class mixed_radix {
 public:
  using digits_type = std::array<std::size_t, N>;

  mixed_radix() = default;
  /// Throws when a radix is zero or the product overflows std::size_t.
  explicit mixed_radix(const digits_type& radices) : radices_(radices) {
    size_ = 1;
    for (std::size_t k = 0; k < N; ++k) {
      if (radices_[k] == 0)
        throw error({.message = "mixed-radix axis " + std::to_string(k) + " is empty", .expected = "a radix >= 1",
                     .found = "0"});
      if (size_ > std::numeric_limits<std::size_t>::max() / radices_[k])
        throw error("mixed-radix product overflows std::size_t");
      strides_[k] = size_;
      size_ *= radices_[k];
    }
  }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] const digits_type& radices() const noexcept { return radices_; }
  [[nodiscard]] std::size_t stride(std::size_t axis) const { return strides_[axis]; }

  /// Precondition: d[k] < radix k for every k (checked by assert).
  [[nodiscard]] std::size_t index(const digits_type& d) const {
    std::size_t i = 0;
    for (std::size_t k = 0; k < N; ++k) i += d[k] * strides_[k];
    return i;
  }

  [[nodiscard]] digits_type digits(std::size_t i) const {
    digits_type d{};
    for (std::size_t k = 0; k < N; ++k) {
      d[k] = i % radices_[k];
      i /= radices_[k];
    }
    return d;
  }

 private:
  digits_type radices_{};
  digits_type strides_{};
  std::size_t size_ = 0;
};

}  // namespace dtplan
