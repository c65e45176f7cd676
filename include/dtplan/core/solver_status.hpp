#pragma once
/// \file
/// Why a solver stopped (OMPL's PlannerStatus, for planners over MDPs and POMDPs).
#include <string_view>

namespace dtplan {

enum class solver_status {
  converged,        ///< the solver's own guarantee holds (e.g. ‖V − V*‖∞ ≤ ε)
  gap_reached,      ///< an anytime solver's bound gap fell below the requested precision
  iteration_limit,  ///< stopped at the iteration limit; the result carries the bounds reached
  time_limit,       ///< stopped at the time limit; the result carries the bounds reached
  diverged,         ///< values grew without bound or became non-finite
  infeasible,       ///< the problem as posed has no solution (e.g. a constraint no policy meets)
  interrupted,      ///< stopped on request (`stop_criteria::cancel`, e.g. Ctrl-C); the result carries the bounds reached
};

[[nodiscard]] constexpr std::string_view to_string(solver_status s) noexcept {
  switch (s) {
    case solver_status::converged: return "converged";
    case solver_status::gap_reached: return "gap_reached";
    case solver_status::iteration_limit: return "iteration_limit";
    case solver_status::time_limit: return "time_limit";
    case solver_status::diverged: return "diverged";
    case solver_status::infeasible: return "infeasible";
    case solver_status::interrupted: return "interrupted";
  }
  return "unknown";
}

/// True for the statuses whose result carries the solver's guarantee.
[[nodiscard]] constexpr bool succeeded(solver_status s) noexcept {
  return s == solver_status::converged || s == solver_status::gap_reached;
}

}  // namespace dtplan
