#pragma once
/// \file
/// `unsafe_penalty`: the paper's R_u = −c_u on unsafe termination.
#include <dtplan/fwd.hpp>

namespace dtplan {

/// r(s, a, s′) = −c_u when s′ is unsafe: the smallest robot–human arm distance is at most the
/// arm radius (d_rh ≤ r_h, computed by the task's human model); 0 otherwise.
///
/// Requires of the state: `bool unsafe`. Models `Reward`.
struct unsafe_penalty {
  real cost = 50.0;  ///< c_u (the penalty is −c_u)

  template <class State, class Action>
    requires requires(const State& x) { static_cast<bool>(x.unsafe); }
  [[nodiscard]] real operator()(const State&, const Action&, const State& next) const noexcept {
    return next.unsafe ? -cost : 0.0;
  }
};

}  // namespace dtplan
