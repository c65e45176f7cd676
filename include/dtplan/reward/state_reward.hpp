#pragma once
/// \file
/// `state_reward<Norm>`: a reward earned for being in a state, the scheme of the authors' domain
/// files (their `computeReward`).

#include <dtplan/fwd.hpp>

#include <cstdio>
#include <cstdlib>

namespace dtplan {

/// r(s, a, s′) = r(s): −d(s)/scale in a plain state, −d(s)/scale − c_u in an unsafe one (which
/// comes first: an unsafe state within reach of the object earns the penalty), +c_g in a catch;
/// d is the hand–grasp-point distance in `Norm`. With `scale` = 0.01 m it is the authors'
/// reward in centimetres (−d, −d − 50, +500). Paired with `repeat_state_reward`, an absorbing
/// state keeps earning it.
///
/// Requires of the state: `hand`, `target`, `bool unsafe`, `bool goal`. Models `Reward`.
template <class Norm>
struct state_reward {
  real scale = 1.0;    ///< metres that count as distance 1 (> 0)
  real unsafe = 50.0;  ///< c_u
  real goal = 500.0;   ///< c_g
  int digits = 0;      ///< > 0: the reward rounded to this many significant digits, as a text file at that precision holds it

  template <class State, class Action>
    requires requires(const State& x) {
      Norm::distance(x.hand, x.target);
      static_cast<bool>(x.unsafe);
      static_cast<bool>(x.goal);
    }
  [[nodiscard]] real operator()(const State& s, const Action&, const State&) const noexcept {
    const real d = Norm::distance(s.hand, s.target) / scale;
    return rounded(s.unsafe ? -d - unsafe : s.goal ? goal : -d);
  }

 private:
  [[nodiscard]] real rounded(real r) const noexcept {
    if (digits <= 0 || r == 0.0) return r;
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, r);
    return std::strtod(buffer, nullptr);
  }
};

}  // namespace dtplan
