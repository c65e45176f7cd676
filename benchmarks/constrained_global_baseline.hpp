#pragma once
// The plain method of constrained synthesis, kept as the baseline the library's method is measured
// against (bm_constrained_catch in synthesis.cpp) and checked against (tests/synthesis/constrained.cpp):
// the same Lagrangian search, with every relaxed solve one Gauss–Seidel pass over all safe states and
// every evaluation one sparse LU of I − γP_π over them, i.e. the MDP's components replaced by one block.
// It differs from the plain method before issue 19 only in that it warm-starts the relaxed solves too.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/verify/constrained.hpp>

namespace dtplan::baseline {

/// `solve_constrained` without the decomposition into strongly connected components.
template <Mdp M>
[[nodiscard]] constrained_result solve_constrained_global(const M& m, const state_set& unsafe,
                                                          const constrained_options& o = {}) {
  (void)detail::constrained_discount(m, unsafe, o);  // before `single_block` reads `unsafe`
  return detail::solve_constrained_over(m, unsafe, o, detail::mdp_components::single_block(unsafe));
}

}  // namespace dtplan::baseline
