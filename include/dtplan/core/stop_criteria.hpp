#pragma once
/// \file
/// Stop criteria that compose: `time_limit{5.0} | iteration_limit{1000} | gap_limit{1e-3}`.
///
/// A solver asks `criteria.reached(iterations, elapsed, gap)` after each step and
/// stops on the first criterion met. Composing keeps the tightest of each kind.
#include <dtplan/core/solver_status.hpp>
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <limits>
#include <optional>

namespace dtplan {

struct time_limit {
  double seconds;
};
struct iteration_limit {
  std::size_t iterations;
};
struct gap_limit {
  real gap;
};

/// The conjunction of limits; default-constructed, it never stops a solver.
struct stop_criteria {
  double seconds = std::numeric_limits<double>::infinity();
  std::size_t iterations = std::numeric_limits<std::size_t>::max();
  real gap = 0.0;  ///< stop once the bound gap is at most this (0: only the solver's own rule)
  /// Stop once this flag is set (by another thread or a signal handler: an atomic store is
  /// async-signal-safe); null: never. The solver ends with `interrupted` and the bounds it has.
  const std::atomic<bool>* cancel = nullptr;

  stop_criteria() = default;
  stop_criteria(time_limit t) : seconds(t.seconds) {}            // NOLINT: implicit by design
  stop_criteria(iteration_limit i) : iterations(i.iterations) {}  // NOLINT
  stop_criteria(gap_limit g) : gap(g.gap) {}                       // NOLINT

  /// Which limit, if any, is reached. The gap is checked first: a solver that
  /// reaches its precision on its last allowed iteration has succeeded.
  [[nodiscard]] std::optional<solver_status> reached(std::size_t done_iterations, double elapsed_seconds,
                                                     real current_gap = std::numeric_limits<real>::infinity()) const {
    if (gap > 0.0 && current_gap <= gap) return solver_status::gap_reached;
    if (cancel && cancel->load(std::memory_order_relaxed)) return solver_status::interrupted;
    if (done_iterations >= iterations) return solver_status::iteration_limit;
    if (elapsed_seconds >= seconds) return solver_status::time_limit;
    return std::nullopt;
  }

  friend stop_criteria operator|(stop_criteria a, stop_criteria b) {
    a.seconds = std::min(a.seconds, b.seconds);
    a.iterations = std::min(a.iterations, b.iterations);
    a.gap = std::max(a.gap, b.gap);
    if (!a.cancel) a.cancel = b.cancel;
    return a;
  }
};

inline stop_criteria operator|(time_limit a, stop_criteria b) { return stop_criteria{a} | b; }
inline stop_criteria operator|(iteration_limit a, stop_criteria b) { return stop_criteria{a} | b; }
inline stop_criteria operator|(gap_limit a, stop_criteria b) { return stop_criteria{a} | b; }

/// Wall-clock time since construction, in seconds.
class stopwatch {
 public:
  stopwatch() : start_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace dtplan
