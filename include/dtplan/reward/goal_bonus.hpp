#pragma once
/// \file
/// `goal_bonus`: the paper's R_g = +c_g on a catch.
#include <dtplan/fwd.hpp>

namespace dtplan {

/// r(s, a, s′) = c_g when s′ is a catch (grasp on with the object within the catch distance);
/// 0 otherwise.
///
/// Requires of the state: `bool goal`. Models `Reward`.
struct goal_bonus {
  real bonus = 500.0;  ///< c_g

  template <class State, class Action>
    requires requires(const State& x) { static_cast<bool>(x.goal); }
  [[nodiscard]] real operator()(const State&, const Action&, const State& next) const noexcept {
    return next.goal ? bonus : 0.0;
  }
};

}  // namespace dtplan
