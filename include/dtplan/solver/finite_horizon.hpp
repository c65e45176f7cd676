#pragma once
/// \file
/// `solve(finite_horizon{.horizon = H}, m)`: backward induction over H decision steps, exact
/// (no stopping rule: H backups per state), returning a time-indexed policy.
///
/// V_H = terminal values (zero by default); V_t(s) = max_a [R(s,a) + γ Σ_s' T(s'|s,a) V_{t+1}(s')] for
/// t = H−1 … 0; the decision rule at time t is the argmax (lowest action on ties). γ = 1 is allowed.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// Finite-horizon backward induction.
struct finite_horizon {
  std::size_t horizon = 1;                  ///< H, the number of decisions
  std::optional<real> discount{};           ///< overrides `m.discount()` when set
  std::span<const real> terminal_values{};  ///< V_H (empty: zero)
};

/// A time-indexed policy and the values at time 0.
struct finite_horizon_solution {
  std::vector<deterministic_policy> policy;  ///< policy[t][s]: the action at time t (H − t steps to go)
  std::vector<real> values;                  ///< V_0(s): the optimal H-step value
  std::size_t iterations = 0;                ///< backward steps done (= H)
  solver_status status = solver_status::converged;  ///< `converged` (exact) or `diverged` (non-finite values)
  double time_s = 0.0;
};

/// The action of a time-indexed policy at time t in state s; t ≥ H repeats the last decision rule.
[[nodiscard]] inline action_index action(const finite_horizon_solution& p, std::size_t t, state_index s) {
  return p.policy[t < p.policy.size() ? t : p.policy.size() - 1][s];
}

/// Backward induction. O(H · nnz) time; memory H actions per state plus two value vectors.
template <Mdp M>
[[nodiscard]] finite_horizon_solution solve(const finite_horizon& cfg, const M& m) {
  const stopwatch clock;
  const real g = detail::checked_discount(cfg.discount, static_cast<real>(m.discount()));
  if (cfg.horizon == 0) throw error({.message = "finite horizon: the horizon must be at least 1", .found = "0"});
  const std::size_t n = m.num_states();
  const bellman_operator<M> op(m, g);
  std::vector<real> next = detail::initial_vector(m, cfg.terminal_values);
  std::vector<real> current(n);
  finite_horizon_solution out;
  out.policy.resize(cfg.horizon);
  for (std::size_t step = cfg.horizon; step-- > 0;) {
    std::vector<action_index> rule(n);
    for (state_index s = 0; s < n; ++s) {
      const backup_result b = op.backup(s, next.data());
      current[s] = b.value;
      rule[s] = b.action;
      if (!std::isfinite(b.value)) out.status = solver_status::diverged;
    }
    out.policy[step] = deterministic_policy(std::move(rule));
    current.swap(next);
    ++out.iterations;
  }
  out.values = std::move(next);
  out.time_s = clock.seconds();
  return out;
}

}  // namespace dtplan
