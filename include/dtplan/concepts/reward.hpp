#pragma once
/// \file
/// `Reward<R, State, Action>`: a reward term r(s, a, s′).
///
/// Required, for `const R& r`, `const State& s, s2`, `const Action& a`:
/// - `r(s, a, s2)` → `real`.
/// Terms compose by `weighted_sum` (reward/) with the paper's weight vector w.
#include <dtplan/fwd.hpp>

#include <concepts>

namespace dtplan {

template <class R, class State, class Action>
concept Reward = requires(const R& r, const State& s, const Action& a, const State& s2) {
  { r(s, a, s2) } -> std::convertible_to<real>;
};

}  // namespace dtplan
