#pragma once
// The contract between `dtplan solve` (cmd_solve.cpp, MDP solvers) and the POMDP
// solvers (solve_pomdp.cpp). cmd_solve parses every flag of the subcommand into a
// `solve_request`; when the model is a POMDP and --mdp is not given, it hands the
// request to `pomdp_solve_hook()` and returns its exit status (0 ok, 2 bad input).
// When no hook is set, cmd_solve fails with exit status 2 "POMDP algorithms are not available".
//
// Set the hook at static-initialisation time from your own translation unit:
//
//   static const bool hooked = (dtplan::cli::pomdp_solve_hook() = [](const dtplan::cli::solve_request& r) {
//     ...; return 0;
//   }, true);
//
// Fields are only ever added to this struct, never removed or changed in meaning.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace dtplan::cli {

struct solve_request {
  std::string model_path;             ///< MODEL: a .mdp or .pomdp file
  bool mdp = false;                   ///< --mdp: solve as an MDP (observations of a .pomdp ignored)
  std::string algorithm;              ///< --algorithm; empty: the default of the solver family (vi, sarsop)
  std::optional<double> epsilon;      ///< --epsilon E: MDP value error bound ‖V − V*‖∞ ≤ E
  std::optional<double> precision;    ///< --precision P: POMDP bound gap at the start belief
  std::optional<double> discount;     ///< --discount G: overrides the model's discount
  std::optional<double> timeout_s;    ///< --timeout S: wall-clock limit in seconds
  std::string values_path;            ///< --values OUT.csv; empty: not written
  std::string policy_path;            ///< --policy OUT; empty: not written
  bool json = false;                  ///< --json: one JSON summary on stdout instead of text
  bool progress = false;              ///< --progress: progress lines on stderr
  std::optional<std::size_t> horizon; ///< --horizon H: POMDP, solve the H-step problem (sarsop, pbvi)
  std::string mixed_observability;    ///< --mixed-observability auto|off (sarsop); empty: auto
  bool cpu_time = false;              ///< --cpu-time: sarsop's --timeout and time_s in process CPU time (as pomdpsol's)
  std::string storage;                ///< --storage double|float (vi): sweep the model or its float copy; empty: double
};

/// The POMDP solver entry point; empty until solve_pomdp.cpp sets it.
inline std::function<int(const solve_request&)>& pomdp_solve_hook() {
  static std::function<int(const solve_request&)> hook;
  return hook;
}

}  // namespace dtplan::cli
