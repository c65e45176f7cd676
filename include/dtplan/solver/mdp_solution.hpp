#pragma once
/// \file
/// `mdp_solution`: what every MDP solver of dtplan returns.
#include <dtplan/core/solver_status.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace dtplan {

/// The result of `solve(value_iteration{...}, m)`, `solve(policy_iteration{...}, m)`, ...
///
/// When `status` is `converged`, `‖values − V*‖∞ ≤ bound ≤ epsilon` holds (for discounted
/// models a proven bound; see each solver for its rule) and `policy` is greedy with
/// respect to the values it was computed from; the solver's documentation states how
/// far from optimal that policy is guaranteed to be.
struct mdp_solution {
  deterministic_policy policy;  ///< one action per state
  std::vector<real> values;     ///< V(s), the estimate of V*(s)
  /// ‖V_k − V_{k−1}‖∞ of the last Bellman sweep (for policy iteration: of the last improvement step).
  real residual = std::numeric_limits<real>::infinity();
  /// Guaranteed ‖values − V*‖∞ (infinity when the solver could not certify one).
  real bound = std::numeric_limits<real>::infinity();
  std::size_t iterations = 0;  ///< Bellman sweeps over the model (policy iteration: improvement steps)
  solver_status status = solver_status::iteration_limit;
  double time_s = 0.0;  ///< wall-clock time of the solve

  /// Fills in what every solver ends with: the policy, the values, the status and the time.
  void finish(deterministic_policy final_policy, std::vector<real>&& final_values, solver_status final_status,
              double seconds) {
    policy = std::move(final_policy);
    values = std::move(final_values);
    status = final_status;
    time_s = seconds;
  }
};

}  // namespace dtplan
