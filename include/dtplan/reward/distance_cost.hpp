#pragma once
/// \file
/// `distance_cost<Norm>`: the paper's R_s = −d, the normalised hand–object distance.
#include <dtplan/reward/norm.hpp>

namespace dtplan {

/// r(s, a, s′) = −‖s′.hand − s′.target‖ / scale, the distance in `Norm` (l1 or l2) from the
/// hand to the grasp point of the object after the step, divided by `scale` so that it lies
/// in [0, 1] over the workspace (the task sets `scale` to the workspace diagonal by default).
///
/// Requires of the state: `hand` and `target`, both `point<3>`. Models `Reward`.
template <class Norm>
struct distance_cost {
  real scale = 1.0;  ///< metres that count as distance 1 (> 0)

  template <class State, class Action>
    requires requires(const State& x) { Norm::distance(x.hand, x.target); }
  [[nodiscard]] real operator()(const State&, const Action&, const State& next) const noexcept {
    return -Norm::distance(next.hand, next.target) / scale;
  }
};

}  // namespace dtplan
