#pragma once
/// \file
/// `Controller<C>`: how the agent executes an action.
///
/// Required, for `const C& c`, `typename C::state_type s`, `typename C::action_type a`:
/// - `c.apply(s, a)` → a `Distribution` over next agent-state indices (deterministic
///   controllers return a one-point distribution).
#include <dtplan/concepts/distribution.hpp>

namespace dtplan {

template <class C>
concept Controller = requires(const C& c, const typename C::state_type& s, const typename C::action_type& a) {
  typename C::state_type;
  typename C::action_type;
  { c.apply(s, a) } -> Distribution;
};

}  // namespace dtplan
