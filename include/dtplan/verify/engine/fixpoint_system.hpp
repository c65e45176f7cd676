#pragma once
/// \file
/// What the checker's numerical engines take and return: the equation system x = A·x + b on the states
/// the graph precomputation left undecided, and sound lower / upper bounds on its solution.
///
/// The PCTL semantics (check.hpp) builds a `fixpoint_system` after prob0 / prob1, hands it to one engine
/// through one switch, and scatters the bounds back to the chain's states. An engine sees no formula,
/// label or reward structure, so a new one (a GPU or distributed solve) is a new file here and one case
/// in that switch, and the semantics does not change.
#include <dtplan/fwd.hpp>

#include <cstddef>
#include <vector>

namespace dtplan {

/// How a check, or a part of it, was solved; the worst part names the whole.
enum class check_status {
  exact,            ///< graph precomputation, acyclic solving or bounded operators only
  converged,        ///< iterative or LU parts met the precision, proved by the bounds
  iteration_limit,  ///< stopped by max_iterations: the bounds are still sound but wider than asked
};

[[nodiscard]] inline const char* to_string(check_status s) {
  switch (s) {
    case check_status::exact: return "exact";
    case check_status::converged: return "converged";
    case check_status::iteration_limit: return "iteration_limit";
  }
  return "";
}

/// The worse of two statuses (the order of the enumerators).
[[nodiscard]] inline check_status worse(check_status a, check_status b) {
  return static_cast<int>(b) > static_cast<int>(a) ? b : a;
}

namespace engine {

/// x = A·x + b on a subset of a chain's states, renumbered 0..size−1 (CSR rows of A, columns local).
/// The rows are grouped into `components`: row ranges [components[c], components[c + 1]) such that
/// every entry of A leaves a range only for an earlier one (strongly connected components, sinks first).
/// An engine that ignores the order sees one system; one that uses it solves the ranges in turn.
struct fixpoint_system {
  std::vector<state_index> global;      ///< row i is the chain's state global[i]
  std::vector<std::size_t> offsets{0};  ///< row i's entries are [offsets[i], offsets[i + 1])
  std::vector<state_index> columns;     ///< local column of each entry
  std::vector<real> values;             ///< A's entries
  std::vector<real> b;                  ///< constant part of each row
  std::vector<std::size_t> components{0};

  [[nodiscard]] std::size_t size() const { return global.size(); }
};

/// What is solved: a probability (the solution lies in [0, 1]) or an expected reward (b ≥ 0, solution ≥ 0,
/// no a-priori upper bound).
enum class quantity_kind { probability, reward };

struct engine_settings {
  real precision = 1e-6;  ///< the engine stops when upper − lower ≤ 2·precision at every row
  std::size_t max_iterations = 10'000'000;  ///< per component
  quantity_kind kind = quantity_kind::probability;
};

/// Sound bounds per row (local indices): lo[i] ≤ x*[i] ≤ hi[i], however the engine stopped.
struct interval_solution {
  std::vector<real> lo, hi;
  check_status status = check_status::exact;
  std::size_t iterations = 0;  ///< sweeps, matrix–vector products or factorisations
};

}  // namespace engine
}  // namespace dtplan
