#pragma once
/// \file
/// Progress reports of long-running algorithms. A solver calls the callback at
/// a configurable interval; the CLI turns the reports into progress lines.
#include <dtplan/fwd.hpp>

#include <cstddef>
#include <functional>
#include <limits>
#include <string_view>

namespace dtplan {

/// A snapshot of a running algorithm. Fields a solver has no use for keep their defaults (NaN).
struct progress_report {
  std::string_view stage;        ///< "value_iteration", "sarsop", "materialise", ...
  std::size_t iteration = 0;     ///< sweeps, trials, states generated: the stage's unit of work
  double elapsed_s = 0.0;
  real residual = std::numeric_limits<real>::quiet_NaN();  ///< Bellman residual or the like
  real lower = std::numeric_limits<real>::quiet_NaN();     ///< lower bound on the value
  real upper = std::numeric_limits<real>::quiet_NaN();     ///< upper bound on the value
  std::size_t size = 0;          ///< e.g. number of alpha vectors or of states generated
  std::size_t backups = 0;       ///< a second unit of work: backups of a point-based POMDP solver
  std::size_t points = 0;        ///< a second size: beliefs sampled, or upper-bound points
};

/// Called with each report; an empty function means no reporting.
using progress_callback = std::function<void(const progress_report&)>;

}  // namespace dtplan
