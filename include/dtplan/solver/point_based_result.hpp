#pragma once
/// \file
/// `point_based_result`: what the offline POMDP solvers (SARSOP, PBVI, Perseus) return.
#include <dtplan/core/solver_status.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>

#include <cstddef>
#include <limits>

namespace dtplan {

/// The policy and the bounds at the start belief b0 when the solver stopped.
/// `lower` is the value at b0 of the executable policy the alpha vectors stand for
/// (so lower ≤ V*(b0)); `upper` ≥ V*(b0) (infinite when the solver keeps no upper bound).
struct point_based_result {
  alpha_vector_policy policy;
  real lower = -std::numeric_limits<real>::infinity();
  real upper = std::numeric_limits<real>::infinity();
  solver_status status = solver_status::iteration_limit;
  double time_s = 0.0;         ///< wall-clock seconds of the solve, initial bounds included
  std::size_t iterations = 0;  ///< SARSOP: trials; PBVI/Perseus: backup sweeps
  std::size_t backups = 0;     ///< lower-bound backups (one per belief and sweep or trial step)
  std::size_t beliefs = 0;     ///< beliefs sampled (tree nodes expanded, or the PBVI set)
  std::size_t upper_points = 0;  ///< points of the sawtooth upper bound
  std::size_t slices = 1;        ///< SARSOP: the slices its vectors were kept on (1: over every state)

  [[nodiscard]] real gap() const noexcept { return upper - lower; }
};

}  // namespace dtplan
