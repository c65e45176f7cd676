#pragma once
/// \file
/// `PolicyFor<P, X>`: a policy that picks an action for an x (a state index or a belief).
///
/// Required, for `const P& p`, `const X& x`: `action(p, x)` → `action_index`,
/// found by argument-dependent lookup (POMDPs.jl's `action(policy, belief)`).
#include <dtplan/fwd.hpp>

#include <concepts>

namespace dtplan {

template <class P, class X>
concept PolicyFor = requires(const P& p, const X& x) {
  { action(p, x) } -> std::convertible_to<action_index>;
};

}  // namespace dtplan
