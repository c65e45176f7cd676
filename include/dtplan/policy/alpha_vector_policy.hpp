#pragma once
/// \file
/// Alpha-vector value functions and the policy they induce:
/// V(b) = max_α α·b, action(b) = the action tag of the maximising α.
///
/// For a MOMDP (a POMDP with fully observed state variables, as APPL writes them),
/// each vector also carries the observed-state value it applies to;
/// `observed_state = no_observed_state` means it applies everywhere. A policy the solver computed
/// over `state_slices` keeps each vector on its slice (see the second constructor).
#include <dtplan/concepts/distribution.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/state_slices.hpp>

#include <cstddef>
#include <limits>
#include <memory>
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

  /// A policy over a flat model whose vectors may each hold values on one slice only
  /// (`observed_state` = the slice, `values` over its members), as the SARSOP-like solver keeps them
  /// on a model with mixed observability. Off its slice such a vector is worth `off_slice_value`, a
  /// lower bound on the value of any plan from any state (e.g. min R / (1 − γ)), so α·b stays a
  /// lower bound at beliefs that span slices. Throws when a vector's length is not its slice's size.
  alpha_vector_policy(std::vector<alpha_vector> vectors, std::shared_ptr<const state_slices> slices, real off_slice_value)
      : vectors_(std::move(vectors)), slices_(std::move(slices)), off_slice_(off_slice_value) {
    if (vectors_.empty()) throw error("an alpha-vector policy needs at least one vector");
    if (!slices_) throw error("an alpha-vector policy over slices needs the slices");
    for (std::size_t k = 0; k < vectors_.size(); ++k) {
      const auto c = vectors_[k].observed_state;
      if (c != no_observed_state && c >= slices_->num_slices())
        throw error({.message = "alpha vector " + std::to_string(k) + " names slice " + std::to_string(c),
                     .expected = "a slice below " + std::to_string(slices_->num_slices())});
      const std::size_t want = c == no_observed_state ? slices_->num_states() : slices_->members[c].size();
      if (vectors_[k].values.size() != want)
        throw error({.message = "alpha vector " + std::to_string(k) + " has the wrong length",
                     .expected = std::to_string(want), .found = std::to_string(vectors_[k].values.size())});
    }
  }

  [[nodiscard]] const std::vector<alpha_vector>& vectors() const noexcept { return vectors_; }
  [[nodiscard]] std::size_t size() const noexcept { return vectors_.size(); }
  /// The states a belief ranges over (the flat model's, for a policy over slices).
  [[nodiscard]] std::size_t num_states() const noexcept {
    if (slices_) return slices_->num_states();
    return vectors_.empty() ? 0 : vectors_[0].values.size();
  }
  /// The slices of a policy over slices (null otherwise).
  [[nodiscard]] const std::shared_ptr<const state_slices>& slices() const noexcept { return slices_; }
  [[nodiscard]] real off_slice_value() const noexcept { return off_slice_; }

  /// α_k·b; for a vector over a slice, states off the slice count `off_slice_value()`.
  template <Distribution B>
  [[nodiscard]] real value_of(std::size_t k, const B& b) const {
    const auto& alpha = vectors_[k];
    if (!slices_ || alpha.observed_state == no_observed_state) return alpha.dot(b);
    real v = 0.0;
    for (auto [s, p] : b)
      v += p * (slices_->slice_of[s] == alpha.observed_state ? alpha.values[slices_->local_of[s]] : off_slice_);
    return v;
  }

  /// Index of the vector maximising α·b (the first on ties). For an APPL MOMDP policy (no slices,
  /// b over the hidden states), among those for `observed_state` and those that apply everywhere;
  /// for a policy over slices, b is over the flat states and `observed_state` is not used.
  template <Distribution B>
  [[nodiscard]] std::size_t best(const B& b, std::uint32_t observed_state = no_observed_state) const {
    std::size_t arg = 0;
    real best_value = -std::numeric_limits<real>::infinity();
    if (slices_) {
      const auto c = slices_->slice_of_support(b);
      for (std::size_t k = 0; k < vectors_.size(); ++k) {
        const auto own = vectors_[k].observed_state;
        if (c != no_slice && own != no_observed_state && own != c) continue;  // worth off_slice_value only
        const real v = value_of(k, b);
        if (v > best_value) best_value = v, arg = k;
      }
      return arg;
    }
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
  std::shared_ptr<const state_slices> slices_;
  real off_slice_ = -std::numeric_limits<real>::infinity();
};

/// max_α α·b.
template <Distribution B>
[[nodiscard]] real value(const alpha_vector_policy& p, const B& b) {
  return p.value_of(p.best(b), b);
}

/// The action tag of the maximising vector.
template <Distribution B>
[[nodiscard]] action_index action(const alpha_vector_policy& p, const B& b) {
  return p.vectors()[p.best(b)].action;
}

}  // namespace dtplan
