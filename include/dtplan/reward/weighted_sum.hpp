#pragma once
/// \file
/// `weighted_sum<Terms...>`: the paper's scalar reward R·w over reward terms.
#include <dtplan/fwd.hpp>

#include <array>
#include <cstddef>
#include <tuple>
#include <utility>

namespace dtplan {

/// r(s, a, s′) = Σ_i w_i · term_i(s, a, s′). With the paper's terms
/// `weighted_sum<distance_cost<l2>, unsafe_penalty, goal_bonus>` and w = ⟨w_s, w_u, w_g⟩.
///
/// Each term must model `Reward` for the task's state and action (checked where the task is
/// composed). Complexity: the sum of the terms' costs.
template <class... Terms>
struct weighted_sum {
  static constexpr std::size_t size = sizeof...(Terms);

  std::tuple<Terms...> terms{};
  std::array<real, sizeof...(Terms)> weights = filled(1.0);

  template <class State, class Action>
  [[nodiscard]] real operator()(const State& s, const Action& a, const State& next) const {
    return sum(s, a, next, std::index_sequence_for<Terms...>{});
  }

  /// Term i, for setting its parameters.
  template <std::size_t I>
  [[nodiscard]] auto& term() noexcept {
    return std::get<I>(terms);
  }
  template <std::size_t I>
  [[nodiscard]] const auto& term() const noexcept {
    return std::get<I>(terms);
  }

 private:
  static constexpr std::array<real, sizeof...(Terms)> filled(real v) {
    std::array<real, sizeof...(Terms)> a{};
    for (auto& x : a) x = v;
    return a;
  }
  template <class State, class Action, std::size_t... I>
  real sum(const State& s, const Action& a, const State& next, std::index_sequence<I...>) const {
    return (0.0 + ... + (weights[I] * std::get<I>(terms)(s, a, next)));
  }
};

}  // namespace dtplan
