#pragma once
/// \file
/// `solve(comm, value_iteration{...}, local_mdp)`: Jacobi value iteration over the ranks, with the stopping
/// rule and the bound of the single-process solver (solver/value_iteration.hpp, McQueen's bounds).
///
/// Each sweep: the halo exchange brings the off-rank successor values of the last sweep (values of
/// V_k); every rank backs up its own states with the house `bellman_operator` (V_{k+1} = L V_k on its
/// block), the states whose rows read no halo entry while the messages travel, the others after; one MPI_Allreduce (MAX) of five numbers (−d_min, d_max, a NaN flag and the ranks' time-limit and
/// cancel votes) gives every rank the same d_min, d_max of d = V_{k+1} − V_k over all states. The proof in
/// value_iteration.hpp needs only these two numbers: V* ∈ [V_{k+1} + γ/(1−γ)·d_min, V_{k+1} + γ/(1−γ)·d_max],
/// so the rule "stop when the half width γ/(1−γ)(d_max − d_min)/2 ≤ ε, return the midpoint" and `bound`
/// are the single-process ones; a Jacobi sweep does the same arithmetic in the same order whatever the
/// partition, so the values, iterations and bound equal a single-process Jacobi solve bit for bit.
///
/// Discounted models only (0 < γ < 1). The undiscounted certificate of the single-process solver (exact
/// policy evaluation by sparse LU) is not distributed: γ = 1 is an error that says so. Gauss–Seidel
/// sweeps are sequential by nature and are not offered either.
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/distributed/communicator.hpp>
#include <dtplan/distributed/halo.hpp>
#include <dtplan/distributed/local_model.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <limits>
#include <optional>
#include <vector>

namespace dtplan::distributed {

/// What `solve` returns on every rank: the owned block of the values and the policy, and the global
/// figures (equal on all ranks).
struct mdp_block_solution {
  std::vector<real> values;           ///< V on the owned states (the midpoint, as single-process)
  std::vector<action_index> actions;  ///< greedy action of the last sweep, owned states
  real residual = std::numeric_limits<real>::infinity();
  real bound = std::numeric_limits<real>::infinity();  ///< ‖values − V*‖∞ over all states (when converged ≤ ε)
  std::size_t iterations = 0;
  solver_status status = solver_status::iteration_limit;
  double time_s = 0.0;
  double comm_s = 0.0;             ///< this rank's seconds in halo exchanges and reductions
  double compute_cpu_s = 0.0;      ///< this rank's CPU seconds in its sweeps (its own work, whatever the machine's load)
  std::uint64_t halo_values = 0;   ///< values received per sweep, summed over the ranks
};

/// Σ_s b0(s)·V(s) over the model's start distribution, summed in the distribution's order (as
/// `start_value` does), from the owned blocks of V. Collective; the same on every rank.
[[nodiscard]] inline real start_value(const communicator& comm, const block_partition& p, const sparse_distribution& initial,
                                      std::span<const real> block) {
  const int me = comm.rank();
  std::vector<real> picked;
  for (auto [s, prob] : initial)
    picked.push_back(s >= p.begin(me) && s < p.end(me) ? block[s - p.begin(me)] : 0.0);
  comm.allreduce(std::span<real>(picked), MPI_SUM);  // one non-zero term each: exact
  real acc = 0.0;
  std::size_t k = 0;
  for (auto [s, prob] : initial) acc += prob * picked[k++];
  return acc;
}

namespace detail {
struct sweep_stats {
  real d_min = std::numeric_limits<real>::infinity();
  real d_max = -std::numeric_limits<real>::infinity();
  bool nan = false;
};

/// The Jacobi backups of `states`: next = L(current) there, the greedy actions, and d = next − current
/// folded into `st` (the arithmetic of dtplan::detail::jacobi_sweep, state by state).
inline void sweep(const bellman_operator<local_mdp>& op, std::span<const state_index> states, const real* current,
                  real* next, action_index* actions, sweep_stats& st) {
  for (const state_index s : states) {
    const backup_result b = op.backup(s, current);
    next[s] = b.value;
    actions[s] = b.action;
    const real d = b.value - current[s];
    st.d_min = std::min(st.d_min, d);
    st.d_max = std::max(st.d_max, d);
    st.nan = st.nan || std::isnan(d);
  }
}
}  // namespace detail

/// CPU seconds of the calling thread (CLOCK_THREAD_CPUTIME_ID).
[[nodiscard]] inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Jacobi value iteration on the ranks of `comm`; `m` is this rank's block. Collective. `cfg.order` must
/// be Jacobi and the discount below 1; `cfg.initial_values`, when given, is the owned block of V₀.
/// `cfg.progress`, when set, is called on every rank after every sweep with the residual and the bounds on the
/// start's value (a reduction over the ranks computes them: set it on all ranks or on none; print on one).
[[nodiscard]] inline mdp_block_solution solve(const communicator& comm, const value_iteration& cfg, const local_mdp& m) {
  const stopwatch clock;
  const double comm_start = comm.comm_seconds();
  dtplan::detail::check_epsilon(cfg.epsilon);
  const real g = dtplan::detail::checked_discount(cfg.discount, m.discount());
  if (cfg.order != sweep_order::jacobi)
    throw error({.message = "the distributed value iteration sweeps Jacobi only",
                 .hint = "Gauss–Seidel is sequential; use --algorithm vi, or one process"});
  if (g >= 1.0)
    throw error({.message = "the distributed value iteration needs a discount below 1",
                 .found = "discount " + std::to_string(g),
                 .hint = "undiscounted models are certified by the single-process solver: run without mpirun"});
  const std::size_t n = m.num_states(), ext = n + m.halo().size();
  if (!cfg.initial_values.empty() && cfg.initial_values.size() != n)
    throw error({.message = "initial values do not fit the block", .expected = std::to_string(n) + " values",
                 .found = std::to_string(cfg.initial_values.size())});
  const bellman_operator<local_mdp> op(m, g);
  const stop_criteria stop = cfg.stop | iteration_limit{cfg.max_iterations};
  const real c = g / (1.0 - g);

  mdp_block_solution out;
  out.halo_values = comm.sum(m.halo().size());
  std::vector<real> values(ext, 0.0), next(ext, 0.0);
  std::copy(cfg.initial_values.begin(), cfg.initial_values.end(), values.begin());
  std::vector<action_index> actions(n, 0);
  std::optional<solver_status> status;
  real shift = 0.0;
  while (!status) {
    m.halo().start(comm, std::span<real>(values));
    double cpu = thread_cpu_seconds();
    detail::sweep_stats st;
    detail::sweep(op, m.interior(), values.data(), next.data(), actions.data(), st);
    out.compute_cpu_s += thread_cpu_seconds() - cpu;
    m.halo().finish(comm);
    cpu = thread_cpu_seconds();
    detail::sweep(op, m.boundary(), values.data(), next.data(), actions.data(), st);
    out.compute_cpu_s += thread_cpu_seconds() - cpu;
    values.swap(next);
    ++out.iterations;
    const bool nan = st.nan;
    // One reduction: −d_min and d_max (infinite on an empty block, neutral for MAX), the NaN flag, and the
    // votes of the limits that differ by rank (each rank's own clock, the cancel flag).
    std::array<real, 5> r{nan ? 0.0 : -st.d_min, nan ? 0.0 : st.d_max, nan ? 1.0 : 0.0,
                          clock.seconds() >= stop.seconds ? 1.0 : 0.0,
                          stop.cancel && stop.cancel->load(std::memory_order_relaxed) ? 1.0 : 0.0};
    comm.allreduce(std::span<real>(r), MPI_MAX);
    real d_min = -r[0], d_max = r[1];
    if (m.global_states() == 0) d_min = d_max = 0.0;
    if (r[2] != 0.0 || !std::isfinite(d_min) || !std::isfinite(d_max)) {
      status = solver_status::diverged;
      out.residual = std::numeric_limits<real>::infinity();
      out.bound = std::numeric_limits<real>::infinity();
      break;
    }
    out.residual = std::max(std::abs(d_min), std::abs(d_max));
    const real lo = c * d_min, hi = c * d_max;
    const real half_width = 0.5 * (hi - lo);
    shift = 0.5 * (hi + lo);
    out.bound = half_width;
    if (half_width <= cfg.epsilon) status = solver_status::converged;
    // The order of stop_criteria::reached: gap, cancel, iterations, time.
    if (!status && stop.gap > 0.0 && half_width <= stop.gap) status = solver_status::gap_reached;
    if (!status && r[4] != 0.0) status = solver_status::interrupted;
    if (!status && out.iterations >= stop.iterations) status = solver_status::iteration_limit;
    if (!status && r[3] != 0.0) status = solver_status::time_limit;
    if (cfg.progress) {
      progress_report report{.stage = "value_iteration", .iteration = out.iterations, .elapsed_s = clock.seconds(),
                             .residual = out.residual};
      // Σ b0(s)(V_{k+1}(s) + shift) ± half_width: the start's value lies in between (McQueen's bounds).
      report.lower = start_value(comm, m.partition(), m.global_initial(), std::span<const real>(values.data(), n)) + shift - half_width;
      report.upper = report.lower + 2.0 * half_width;
      cfg.progress(report);
    }
  }
  values.resize(n);
  if (*status != solver_status::diverged)
    for (real& v : values) v += shift;
  out.values = std::move(values);
  out.actions = std::move(actions);
  out.status = *status;
  out.time_s = clock.seconds();
  out.comm_s = comm.comm_seconds() - comm_start;
  return out;
}

}  // namespace dtplan::distributed
