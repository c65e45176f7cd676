#pragma once
/// \file
/// `solve(value_iteration{...}, m)`: Jacobi or Gauss–Seidel value iteration with a sound
/// stopping rule (McQueen's bounds), for any `Mdp`, fast over the CSR arrays of a `TabularMdp`.
///
/// ## The stopping rule and its proof (0 < γ < 1)
///
/// L is the Bellman operator, (LV)(s) = max_a [R(s,a) + γ Σ_s' T(s'|s,a) V(s')]. It is monotone
/// (V ≤ W ⇒ LV ≤ LW) and shifts constants by γ: L(V + c·1) = LV + γc. Let V' = LV and
/// d = V' − V, with d_min ≤ d(s) ≤ d_max. Then V' ≤ V + d_max, so L V' ≤ L(V + d_max) = V' + γ d_max,
/// and by induction Lⁿ V ≤ V' + (γ + … + γⁿ⁻¹) d_max. Lⁿ V → V* (L is a γ-contraction), hence
///     V' + γ/(1−γ)·d_min ≤ V* ≤ V' + γ/(1−γ)·d_max      (McQueen's bounds; the lower one likewise).
/// Jacobi sweeps compute V' = LV exactly, so after every sweep the solver knows an interval of width
/// w = γ/(1−γ)(d_max − d_min) around V*. It stops when w ≤ 2ε and returns the midpoint
/// V' + γ/(1−γ)(d_min + d_max)/2, whose error is at most w/2 ≤ ε: `bound` = w/2.
/// The residual rule ‖d‖∞ ≤ ε(1−γ)/(2γ) is the special case d_min = −d_max; on well-mixing models the span
/// d_max − d_min shrinks much faster than ‖d‖∞, so this rule stops far earlier.
///
/// Gauss–Seidel sweeps update V in place in state order: V' = GV, where state s takes the exact solution
/// of its own equation given the others (self-loops divided out, `bellman_operator::backup_in_place`).
/// G is monotone, has V* as its fixed point, and for c ≥ 0, V ≤ W ≤ V + c ⇒ GW ≤ GV + γc (by induction
/// along the sweep: each input of state s is raised by at most c — old values — or γc — values already
/// updated — and the state's own map raises by at most γ times its inputs' rise). The constant-shift identity
/// holds only as this inequality, so the bounds become one-sided: with d = GV − V,
///     V' + γ/(1−γ)·min(d_min, 0) ≤ V* ≤ V' + γ/(1−γ)·max(d_max, 0),
/// by the same induction. The solver uses these after Gauss–Seidel sweeps (never McQueen's two-sided form).
/// Because the span d_max − d_min of Gauss–Seidel changes often shrinks long before max(d, 0) does, the
/// solver also interleaves Jacobi sweeps (when that span predicts success, and on a sparse schedule), and
/// stops on their two-sided McQueen bounds when they are narrow enough (a sound rule for any V); when such a check
/// is far narrower than the one-sided bound, or its width contracts faster per sweep than the one-sided bound does
/// (a well-mixing model), it continues with Jacobi sweeps.
///
/// The returned policy π is the greedy action of the last sweep. With L_π V = V' (Jacobi) the same
/// argument for the fixed-policy operator L_π gives V_π ≥ V' + γ/(1−γ) d_min, the lower end of the
/// interval, so V* − V_π ≤ w ≤ 2ε: π is 2ε-optimal (Gauss–Seidel: likewise with G_π).
/// The bounds are exact in real arithmetic; floating-point rounding adds a few ulp of ‖V‖∞.
///
/// ## Undiscounted models (γ = 1)
///
/// L is no contraction, and a small residual says nothing about the error. The solver first finds the
/// absorbing states (`analyse_absorption`). When every policy reaches them with probability 1 (a
/// stochastic-shortest-path model in which all policies are proper), it sweeps until ‖d‖∞ ≤ ε·1e-3, then
/// certifies: it evaluates the greedy policy exactly (sparse LU) and improves it until no action improves
/// any state (policy iteration, which terminates at V* for such models, capped at 10,000 steps).
///
/// The error bound (any V that is 0 on the absorbing states): let d = LV − V and N̄ ≥ N_π, the expected
/// number of steps to absorption, for every policy π. For a proper π, (I − T_π)⁻¹ = Σ T_πᵏ ≥ 0 on the
/// other states and (I − T_π)(V_π − V) = L_π V − V. With π* optimal, L_π* V − V ≤ d ≤ ‖d‖∞, so
/// V* − V ≤ ‖d‖∞ N_π* ≤ ‖d‖∞ N̄; with π greedy for V, L_π V − V = d ≥ −‖d‖∞, so V* ≥ V_π ≥ V − ‖d‖∞ N̄.
/// Hence ‖V − V*‖∞ ≤ ‖N̄‖∞ ‖d‖∞ = `bound`. N̄ comes from policy iteration on the expected number of steps
/// (maximised), scaled up slightly and then checked to satisfy N̄ ≥ 1 + T_a N̄ for every action: any
/// such N̄ bounds every N_π by the same argument. d and that check are evaluated with their
/// floating-point rounding added, so `bound` holds for the values returned, rounding included, and is
/// large when |V| is: values near 1e10 carry an error of ~1e-6 whatever the solver does. When that
/// bound, or the certification's step cap, does not meet ε the status is `iteration_limit` (with the
/// bound reached), never `converged`. When some policy can avoid the absorbing states forever,
/// no certificate is possible (total reward may be unbounded, and L may have many fixed points): the solver
/// runs until a limit or an exact fixed point and returns that limit's status with `bound` = ∞. It never
/// reports `converged` without a guarantee.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/absorption.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/detail/all_states.hpp>
#include <dtplan/solver/mdp_solution.hpp>
#include <dtplan/solver/policy_evaluation.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// The order in which a value-iteration sweep updates the states.
enum class sweep_order {
  jacobi,        ///< V_{k+1} = L V_k from a copy: two-sided McQueen bounds
  gauss_seidel,  ///< in place, in state order: faster propagation, one-sided bounds
};

/// Value iteration. `solve(value_iteration{.epsilon = 1e-6}, m)`.
struct value_iteration {
  real epsilon = 1e-6;                      ///< on `converged`, ‖values − V*‖∞ ≤ epsilon
  sweep_order order = sweep_order::jacobi;  ///< Jacobi or Gauss–Seidel sweeps
  std::optional<real> discount{};           ///< overrides `m.discount()` when set
  std::size_t max_iterations = 1'000'000;   ///< sweeps
  stop_criteria stop{};                     ///< time / iteration / gap limits (gap: on `bound`)
  std::span<const real> initial_values{};   ///< V₀ (empty: zero); any vector is sound
  progress_callback progress{};             ///< called after every sweep when set
};

namespace detail {

struct sweep_stats {
  real d_min = std::numeric_limits<real>::infinity();
  real d_max = -std::numeric_limits<real>::infinity();
};

/// States below which a Jacobi sweep stays on one thread: thread start-up costs more than it saves.
inline constexpr std::size_t parallel_sweep_threshold = 50'000;

/// One Jacobi sweep over `states` (all of them, or one component's members): next[s] = (L current)(s),
/// greedy actions into `actions`. No allocation. Compiled with OpenMP (`-fopenmp`), sweeps over many
/// states split them across threads; each backup reads only `current`, so the result is identical to the
/// serial sweep.
template <Mdp M, class States>
sweep_stats jacobi_sweep(const bellman_operator<M>& op, const States& states, const real* current, real* next,
                         action_index* actions) {
  real d_min = std::numeric_limits<real>::infinity(), d_max = -std::numeric_limits<real>::infinity();
  bool nan = false;
  const auto count = static_cast<std::ptrdiff_t>(states.size());
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) reduction(min : d_min) reduction(max : d_max) reduction(|| : nan) \
    if (states.size() >= parallel_sweep_threshold)
#endif
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    const state_index s = states[static_cast<std::size_t>(i)];
    const backup_result b = op.backup(s, current);
    next[s] = b.value;
    actions[s] = b.action;
    const real d = b.value - current[s];
    d_min = std::min(d_min, d);
    d_max = std::max(d_max, d);
    nan = nan || std::isnan(d);
  }
  sweep_stats st{d_min, d_max};
  if (nan) st.d_min = st.d_max = std::numeric_limits<real>::quiet_NaN();
  return st;
}

/// One Jacobi sweep over every state.
template <Mdp M>
sweep_stats jacobi_sweep(const bellman_operator<M>& op, const real* current, real* next, action_index* actions,
                         std::size_t n) {
  return jacobi_sweep(op, all_states{n}, current, next, actions);
}

/// One Gauss–Seidel sweep in place over `states`, in their order. No allocation.
template <Mdp M, class States>
sweep_stats gauss_seidel_sweep(const bellman_operator<M>& op, const States& states, real* values,
                               action_index* actions) {
  sweep_stats st;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const state_index s = states[i];
    const backup_result b = op.backup_in_place(s, values);
    const real d = b.value - values[s];
    values[s] = b.value;
    actions[s] = b.action;
    st.d_min = std::min(st.d_min, d);
    st.d_max = std::max(st.d_max, d);
    if (std::isnan(d)) st.d_min = st.d_max = d;
  }
  return st;
}

/// One Gauss–Seidel sweep in place over every state.
template <Mdp M>
sweep_stats gauss_seidel_sweep(const bellman_operator<M>& op, real* values, action_index* actions, std::size_t n) {
  return gauss_seidel_sweep(op, all_states{n}, values, actions);
}

/// The interval around V* that a sweep's changes d give, relative to the new values (file comment):
/// [c·d_min, c·d_max] after a Jacobi sweep, [c·min(d_min, 0), c·max(d_max, 0)] after Gauss–Seidel, c = γ/(1−γ);
/// the solvers stop on `half_width` and return the values moved by `shift`, the interval's midpoint.
struct value_interval {
  real half_width;
  real shift;
};
inline value_interval mcqueen_interval(const sweep_stats& st, real c, bool two_sided) {
  const real lo = c * (two_sided ? st.d_min : std::min(st.d_min, 0.0));
  const real hi = c * (two_sided ? st.d_max : std::max(st.d_max, 0.0));
  return {0.5 * (hi - lo), 0.5 * (hi + lo)};
}

inline real checked_discount(std::optional<real> override_discount, real model_discount) {
  const real g = override_discount ? *override_discount : model_discount;
  if (!(g > 0.0 && g <= 1.0))
    throw error({.message = "invalid discount", .expected = "a discount in (0, 1]", .found = std::to_string(g)});
  return g;
}

inline void check_epsilon(real epsilon) {
  if (!(epsilon > 0.0) || !std::isfinite(epsilon))
    throw error({.message = "invalid epsilon", .expected = "a positive finite error bound",
                 .found = std::to_string(epsilon)});
}

template <Mdp M>
std::vector<real> initial_vector(const M& m, std::span<const real> initial) {
  const std::size_t n = m.num_states();
  if (initial.empty()) return std::vector<real>(n, 0.0);
  if (initial.size() != n)
    throw error({.message = "initial values do not fit the model", .expected = std::to_string(n) + " values",
                 .found = std::to_string(initial.size())});
  return {initial.begin(), initial.end()};
}

/// How `certify_by_policy_iteration` ended.
struct certification {
  std::size_t steps = 0;  ///< exact evaluations
  bool stable = false;    ///< no action improves any state; false: stopped at `max_steps`
};

/// γ = 1 with all policies proper: improves `pi` with exact evaluations until no action
/// improves any state, or `max_steps` evaluations; `values` holds the last evaluation.
template <Mdp M>
certification certify_by_policy_iteration(const M& m, const bellman_operator<M>& op, deterministic_policy& pi,
                                          std::vector<real>& values, std::size_t max_steps) {
  certification c;
  for (;;) {
    values = evaluate_policy(m, pi, op.discount());
    ++c.steps;
    bool changed = false;
    for (state_index s = 0; s < values.size(); ++s) {
      const backup_result b = op.backup(s, values.data());
      const real tolerance = 1e-12 * (1.0 + std::abs(values[s]));
      if (b.action != pi[s] && b.value > values[s] + tolerance) pi.set(s, b.action), changed = true;
    }
    c.stable = !changed;
    if (!changed || c.steps >= max_steps) return c;
  }
}

/// γ = 1, all policies proper: N̄ ≥ the expected number of steps to absorption of every policy, as
/// the file comment describes (policy iteration from `pi`, then a checked scaling); empty when no
/// candidate passes the check.
template <Mdp M>
std::vector<real> certified_step_bound(const M& m, const state_set& absorbing, deterministic_policy pi,
                                       std::size_t max_steps) {
  constexpr real u = std::numeric_limits<real>::epsilon() / 2;
  const std::size_t n = m.num_states();
  const auto one_per_step = [&absorbing](state_index s, action_index) { return absorbing.contains(s) ? 0.0 : 1.0; };
  std::vector<real> steps;
  for (std::size_t it = 0; it < max_steps; ++it) {
    steps = solve_policy_system(m, pi, 1.0, one_per_step);
    bool changed = false;
    for (state_index s = 0; s < n; ++s) {
      if (absorbing.contains(s)) continue;
      real best = steps[s];
      for (action_index a = 0; a < m.num_actions(); ++a) {
        real x = 1.0;
        for (auto [t, p] : m.transition(s, a)) x += p * steps[t];
        if (x > best + 1e-12 * (1.0 + best)) best = x, pi.set(s, a), changed = true;
      }
    }
    if (!changed) break;
  }
  real largest = 0.0;
  std::size_t successors = 0;
  for (state_index s = 0; s < n; ++s) {
    largest = std::max(largest, std::abs(steps[s]));
    for (action_index a = 0; a < m.num_actions(); ++a) {
      std::size_t k = 0;
      for ([[maybe_unused]] auto e : m.transition(s, a)) ++k;
      successors = std::max(successors, k);
    }
  }
  // (1 + δ)N has slack δ in the row of the maximising action; δ covers the rounding of N and of the check.
  std::vector<real> bound(n, 0.0);
  for (real delta = 1e-9 + 64.0 * static_cast<real>(successors + 2) * u * largest; delta < 1e3; delta *= 16) {
    for (state_index s = 0; s < n; ++s) bound[s] = absorbing.contains(s) ? 0.0 : (1.0 + delta) * std::max(steps[s], 1.0);
    bool ok = true;
    for (state_index s = 0; s < n && ok; ++s) {
      if (absorbing.contains(s)) continue;
      for (action_index a = 0; a < m.num_actions() && ok; ++a) {
        real x = 1.0, magnitude = 1.0;
        std::size_t k = 0;
        for (auto [t, p] : m.transition(s, a)) x += p * bound[t], magnitude += std::abs(p * bound[t]), ++k;
        ok = x + 2.0 * static_cast<real>(k + 2) * u * magnitude <= bound[s];
      }
    }
    if (ok) return bound;
  }
  return {};
}

/// γ = 1, all policies proper: a bound on ‖V − V*‖∞ that holds for `values` as they are (the file
/// comment's ‖N̄‖∞ ‖LV − V‖∞, rounding included); infinity when N̄ cannot be certified.
template <Mdp M>
real undiscounted_error_bound(const M& m, const state_set& absorbing, std::span<const real> values,
                              const deterministic_policy& pi) {
  constexpr real u = std::numeric_limits<real>::epsilon() / 2;
  const std::vector<real> steps = certified_step_bound(m, absorbing, pi, 10'000);
  if (steps.empty()) return std::numeric_limits<real>::infinity();
  real residual = 0.0;
  for (state_index s = 0; s < m.num_states(); ++s) {
    if (absorbing.contains(s)) continue;
    real best = -std::numeric_limits<real>::infinity(), rounding = 0.0;
    for (action_index a = 0; a < m.num_actions(); ++a) {
      real q = static_cast<real>(m.reward(s, a)), magnitude = std::abs(q);
      std::size_t k = 0;
      for (auto [t, p] : m.transition(s, a)) q += p * values[t], magnitude += std::abs(p * values[t]), ++k;
      best = std::max(best, q);
      rounding = std::max(rounding, 2.0 * static_cast<real>(k + 2) * u * (magnitude + std::abs(values[s])));
    }
    residual = std::max(residual, std::abs(best - values[s]) * (1.0 + 2.0 * u) + rounding);
  }
  const real largest = *std::max_element(steps.begin(), steps.end());
  return largest * residual * (1.0 + 4.0 * u);
}

}  // namespace detail

/// Solves `m` by value iteration; see the file comment for the stopping rule and its proof.
///
/// \tparam M any `Mdp`; a `TabularMdp` takes the CSR fast path.
/// Complexity: O(nnz) per sweep; memory: two value vectors (one for Gauss–Seidel) and one action
/// per state beyond the model. Throws `error` on an invalid epsilon, discount or initial vector.
template <Mdp M>
[[nodiscard]] mdp_solution solve(const value_iteration& cfg, const M& m) {
  const stopwatch clock;
  detail::check_epsilon(cfg.epsilon);
  const real g = detail::checked_discount(cfg.discount, static_cast<real>(m.discount()));
  const std::size_t n = m.num_states();
  const bellman_operator<M> op(m, g);
  const stop_criteria stop = cfg.stop | iteration_limit{cfg.max_iterations};
  bool jacobi = cfg.order == sweep_order::jacobi;

  mdp_solution out;
  std::vector<real> values = detail::initial_vector(m, cfg.initial_values);
  std::vector<real> scratch(jacobi || g < 1.0 ? n : 0);
  std::vector<action_index> actions(n, 0);

  std::optional<absorption_analysis> absorption;
  if (g == 1.0) {
    absorption = analyse_absorption(m);
    for (state_index s = 0; s < n; ++s)
      if (absorption->absorbing.contains(s)) values[s] = 0.0;
  }
  const real c = g < 1.0 ? g / (1.0 - g) : std::numeric_limits<real>::infinity();

  std::optional<solver_status> status;
  real shift = 0.0;
  bool check = false;             // Gauss–Seidel: the next sweep is a Jacobi check sweep
  int check_sweep = 0, check_length = 3;  // position of this sweep among `check_length` check sweeps
  int checks_done = 0;
  std::size_t next_check = 0, check_gap = 1;
  real last_one_sided = std::numeric_limits<real>::infinity(), prev_one_sided = last_one_sided;
  real first_check_width = std::numeric_limits<real>::infinity();
  while (!status) {
    detail::sweep_stats st;
    const bool two_sided = jacobi || check;
    if (two_sided) {
      st = detail::jacobi_sweep(op, values.data(), scratch.data(), actions.data(), n);
      values.swap(scratch);
    } else {
      st = detail::gauss_seidel_sweep(op, values.data(), actions.data(), n);
    }
    ++out.iterations;
    if (n == 0) st.d_min = st.d_max = 0.0;
    if (!std::isfinite(st.d_min) || !std::isfinite(st.d_max)) {
      status = solver_status::diverged;
      out.residual = std::numeric_limits<real>::infinity();
      break;
    }
    out.residual = std::max(std::abs(st.d_min), std::abs(st.d_max));
    real half_width = std::numeric_limits<real>::infinity();
    if (g < 1.0) {
      const detail::value_interval interval = detail::mcqueen_interval(st, c, two_sided);
      half_width = interval.half_width;
      shift = interval.shift;
      if (half_width <= cfg.epsilon) status = solver_status::converged;
      // Gauss–Seidel: a Jacobi sweep checks McQueen's two-sided bounds (and advances V like any sweep)
      // when the span of the Gauss–Seidel changes suggests they hold, and on a schedule whose gaps grow
      // by half each time (sweeps 1, 2, 3, 5, 8, 12, …), so checks are a shrinking fraction of the sweeps.
      if (!jacobi) {
        // On a well-mixing model the Jacobi check's two-sided bound beats the one-sided Gauss–Seidel
        // bound by far: then Jacobi sweeps continue to the end.
        // The first checks are three Jacobi sweeps in a row: the first still sees the uneven updates of
        // Gauss–Seidel, the next two measure how fast Jacobi's two-sided bound contracts. When it contracts
        // faster per sweep than the one-sided bound of the last Gauss–Seidel sweeps, and is narrower than
        // three more Gauss–Seidel sweeps at their rate would have made it, Jacobi continues.
        if (check) {
          if (check_sweep == 1 && half_width < 0.25 * last_one_sided) jacobi = true;
          if (check_sweep == 3 && std::isfinite(prev_one_sided) && prev_one_sided > 0.0) {
            const real rate_jacobi = half_width / first_check_width, rate_gs = last_one_sided / prev_one_sided;
            if (rate_jacobi < rate_gs && half_width < last_one_sided * rate_gs * rate_gs * rate_gs) jacobi = true;
          }
          first_check_width = half_width;
        } else {
          prev_one_sided = last_one_sided;
          last_one_sided = half_width;
        }
        if (check && check_sweep < check_length && !status) {
          ++check_sweep;
        } else {
          if (check) next_check = out.iterations + check_gap, check_gap += (check_gap + 1) / 2, ++checks_done;
          check_length = checks_done < 3 ? 3 : 1;
          check = !status && (0.5 * c * (st.d_max - st.d_min) <= cfg.epsilon || out.iterations >= next_check);
          check_sweep = check ? 1 : 0;
        }
      }
    } else if (absorption->all_policies_proper()) {
      if (out.residual <= cfg.epsilon * 1e-3) status = solver_status::converged;  // certified below
    } else if (out.residual == 0.0) {
      status = solver_status::iteration_limit;  // an exact fixed point of L, but not provably V*
    }
    out.bound = half_width;
    const double elapsed = clock.seconds();
    if (!status) status = stop.reached(out.iterations, elapsed, g < 1.0 ? half_width : std::numeric_limits<real>::infinity());
    if (cfg.progress) {
      progress_report r{.stage = "value_iteration", .iteration = out.iterations, .elapsed_s = elapsed,
                        .residual = out.residual};
      if (g < 1.0 && !values.empty()) {
        r.lower = start_value(m, std::span<const real>(values)) + shift - half_width;
        r.upper = r.lower + 2.0 * half_width;
      }
      cfg.progress(r);
    }
  }

  out.policy = deterministic_policy(std::move(actions));
  if (g < 1.0 && *status != solver_status::diverged) {
    for (real& v : values) v += shift;
  } else if (g == 1.0 && *status == solver_status::converged) {
    const detail::certification c = detail::certify_by_policy_iteration(m, op, out.policy, values, 10'000);
    out.iterations += c.steps;
    out.residual = bellman_residual(m, std::span<const real>(values), g);
    out.bound = detail::undiscounted_error_bound(m, absorption->absorbing, std::span<const real>(values), out.policy);
    if (!c.stable || !(out.bound <= cfg.epsilon)) status = solver_status::iteration_limit;
  }
  out.finish(std::move(out.policy), std::move(values), *status, clock.seconds());
  return out;
}

}  // namespace dtplan
