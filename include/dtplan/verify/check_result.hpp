#pragma once
/// \file
/// What `check` (check.hpp) and the distributed checker (distributed/check.hpp) take and return:
/// `verify_options`, `reward_structure`, `check_result`.
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace dtplan {

/// How the unbounded operators are solved: which engine (verify/engine/) gets the equation systems.
enum class solution_method {
  interval_iteration,  ///< topological, exact on trivial components, sound iteration elsewhere (default)
  sparse_lu,           ///< Eigen SparseLU on the maybe states, with a certified error bound (small models)
};

/// How interval iteration stores the matrix it sweeps. `float_precision`: a copy with `float` entries rounded
/// down and 32-bit offsets (8 bytes per non-zero instead of 12), whose rounding is folded into the bounds,
/// so they hold for the chain as read (engine/compact_interval_iteration.hpp); when that rounding keeps the
/// bounds from closing to the precision, the status is `iteration_limit`. Probability systems only:
/// expected rewards are solved in `double` either way.
enum class storage_precision {
  double_precision,  ///< the chain's own `double` probabilities (default)
  float_precision,   ///< a compact copy for the sweeps (bandwidth-bound chains)
};

[[nodiscard]] inline const char* to_string(storage_precision s) {
  return s == storage_precision::float_precision ? "float" : "double";
}

/// One reward structure: per-state rewards and, optionally, per-transition rewards
/// aligned with the chain's CSR non-zeros (a `TabularDtmc` is then required).
struct reward_structure {
  std::string name;
  std::vector<real> state_rewards;       ///< empty: zero
  std::vector<real> transition_rewards;  ///< empty: zero
};

struct verify_options {
  real precision = 1e-6;                 ///< bound on |reported − exact| at every state (absolute)
  solution_method method = solution_method::interval_iteration;
  std::size_t max_iterations = 10'000'000;  ///< per component; reaching it sets status iteration_limit
  /// The matrix interval iteration sweeps (not with `sparse_lu`, which is refused with `float_precision`).
  storage_precision storage = storage_precision::double_precision;
  /// A bound p of `P~p` / `R~r` inside a state's [lower, upper] (undecided): the quantity is solved
  /// again with the precision divided by 1000, down to `min_precision`; states still undecided then
  /// are reported (`check_result::undecided`). Set equal to `precision` to turn refinement off.
  real min_precision = 1e-15;
  /// Reward structures for `R{"name"}` / `R{i}` / `R` (the first). Empty: the chain's own state rewards
  /// (and its transition rewards when it has them), whatever the name.
  std::span<const reward_structure> rewards = {};
};

struct check_result {
  bool is_query = false;           ///< P=? / R=?: `value` is the answer; otherwise `holds` is
  std::vector<real> values;        ///< per state: the midpoint of [lower, upper] (1/0 for Boolean formulas)
  std::vector<real> lower, upper;  ///< per state: sound bounds on the exact value
  state_set satisfied;             ///< per state: the formula holds (Boolean formulas; for a query, empty)
  real value = 0.0;                ///< at the initial distribution
  real error_bound = 0.0;          ///< |value − exact| ≤ error_bound at the initial distribution
  bool holds = false;              ///< the formula holds in every initial state
  std::size_t undecided_states = 0;  ///< states where a bound p lies within [lower, upper] after refinement (decided by the midpoint)
  /// The formula's truth in some initial state is not proved: a bound lies within the error bound there
  /// even at `min_precision` (`holds` is then the midpoint's answer). Queries: always false.
  bool undecided = false;
  real precision = 0.0;            ///< the precision finally used (tighter than asked after refinement)
  check_status status = check_status::exact;
  std::size_t iterations = 0;      ///< sweeps or matrix–vector products, in all
  std::size_t num_states = 0;
  double time_s = 0.0;             ///< wall time of the check
};

}  // namespace dtplan
