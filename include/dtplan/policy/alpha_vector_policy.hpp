#pragma once
/// \file
/// Alpha-vector value functions and the policy they induce:
/// V(b) = max_α α·b, action(b) = the action tag of the maximising α.
///
/// For a MOMDP (a POMDP with fully observed state variables, as APPL writes them),
/// each vector also carries the observed-state value it applies to;
/// `observed_state = no_observed_state` means it applies everywhere.
#include <dtplan/concepts/distribution.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

inline constexpr std::uint32_t no_observed_state = std::numeric_limits<std::uint32_t>::max();

struct alpha_vector {
  action_index action = 0;
  std::vector<real> values;                    ///< one value per (hidden) state
  std::uint32_t observed_state = no_observed_state;

  /// α·b for a sparse belief b.
  template <Distribution B>
  [[nodiscard]] real dot(const B& b) const {
    real v = 0.0;
    for (auto [s, p] : b) v += values[s] * p;
    return v;
  }
};

class alpha_vector_policy {
 public:
  alpha_vector_policy() = default;
  /// Throws when the set is empty or the vectors differ in length.
  explicit alpha_vector_policy(std::vector<alpha_vector> vectors) : vectors_(std::move(vectors)) {
    if (vectors_.empty()) throw error("an alpha-vector policy needs at least one vector");
    for (std::size_t k = 1; k < vectors_.size(); ++k)
      if (vectors_[k].values.size() != vectors_[0].values.size())
        throw error({.message = "alpha vector " + std::to_string(k) + " has the wrong length",
                     .expected = std::to_string(vectors_[0].values.size()),
                     .found = std::to_string(vectors_[k].values.size())});
  }

  [[nodiscard]] const std::vector<alpha_vector>& vectors() const noexcept { return vectors_; }
  [[nodiscard]] std::size_t size() const noexcept { return vectors_.size(); }
  [[nodiscard]] std::size_t num_states() const noexcept { return vectors_.empty() ? 0 : vectors_[0].values.size(); }

  /// Index of the vector maximising α·b (the first on ties); for a MOMDP, among those
  /// for `observed_state` and those that apply everywhere.
  template <Distribution B>
  [[nodiscard]] std::size_t best(const B& b, std::uint32_t observed_state = no_observed_state) const {
    std::size_t arg = 0;
    real best_value = -std::numeric_limits<real>::infinity();
    for (std::size_t k = 0; k < vectors_.size(); ++k) {
      const auto& alpha = vectors_[k];
      if (alpha.observed_state != no_observed_state && alpha.observed_state != observed_state) continue;
      const real v = alpha.dot(b);
      if (v > best_value) best_value = v, arg = k;
    }
    return arg;
  }

 private:
  std::vector<alpha_vector> vectors_;
};

/// max_α α·b.
template <Distribution B>
[[nodiscard]] real value(const alpha_vector_policy& p, const B& b) {
  return p.vectors()[p.best(b)].dot(b);
}

/// The action tag of the maximising vector.
template <Distribution B>
[[nodiscard]] action_index action(const alpha_vector_policy& p, const B& b) {
  return p.vectors()[p.best(b)].action;
}

}  // namespace dtplan
