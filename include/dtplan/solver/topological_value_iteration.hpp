#pragma once
/// \file
/// `solve(topological_value_iteration{...}, m)`: value iteration one strongly connected component
/// at a time, in reverse topological order (successor components first), with Boost.Graph's
/// `strong_components` on a `successor_graph` adapter of the model.
///
/// A component that is a single state is solved exactly in one backup: with p = T(s|s,a) its value
/// is max_a [R(s,a) + γ Σ_{t≠s} T(t|s,a) V(t)] / (1 − γ p) (the fixed point of the max of increasing
/// affine maps of slope γp < 1 is the largest of their fixed points). Acyclic models are thus solved
/// exactly in one backward pass. A larger component C is swept Gauss–Seidel with the values of its
/// successor components fixed, and stopped with the one-sided bounds of value_iteration.hpp, which hold
/// for the sub-problem (its operator is monotone with V(C) + c ↦ at most LV + γc for c ≥ 0). A closed
/// component (no transition leaves it) is an MDP of its own: it is swept Jacobi and stopped by McQueen's
/// two-sided bounds, as value_iteration does.
///
/// Error bookkeeping (sound): let e(C) bound the error of component C. If C's successor components have
/// errors ≤ δ, the exact solution of C's sub-problem moves by at most γδ (its rows put mass ≤ 1 outside
/// C, discounted by γ), so e(C) ≤ γδ + w(C), where w(C) is the half-width reached inside C. The solver
/// asks w(C) ≤ ε − γδ (≥ ε(1−γ) since δ ≤ ε by induction), hence e(C) ≤ ε for every component, and
/// `bound` = max_C e(C). Exact components contribute e(C) = γδ.
///
/// For γ = 1: models whose components are all single states are solved exactly (a self-loop of
/// probability 1 and reward 0 is worth 0, of positive reward +∞: status `diverged`); models with a cyclic
/// component are delegated to `value_iteration`'s undiscounted rule.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/mdp_solution.hpp>
#include <dtplan/solver/successor_graph.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <boost/graph/strong_components.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace dtplan {

/// Topological value iteration. `solve(topological_value_iteration{.epsilon = 1e-6}, m)`.
struct topological_value_iteration {
  real epsilon = 1e-6;                     ///< on `converged`, ‖values − V*‖∞ ≤ epsilon
  std::optional<real> discount{};          ///< overrides `m.discount()` when set
  std::size_t max_iterations = 1'000'000;  ///< sweeps of any one component
  stop_criteria stop{};                    ///< time limit (checked between sweeps); iteration limit per component
  progress_callback progress{};            ///< called after each cyclic component
};

/// The strongly connected components of the state graph, numbered in reverse topological order
/// (a component's successors have smaller numbers). Returns the number of components.
template <Mdp M>
std::size_t state_components(const M& m, std::vector<state_index>& component) {
  const successor_graph g(m);
  component.assign(m.num_states(), 0);
  if (m.num_states() == 0) return 0;
  return boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), get(boost::vertex_index, g)));
}

/// Solves `m` component by component; see the file comment.
///
/// \tparam M any `Mdp`; a `TabularMdp` is adapted without copying its graph.
/// Complexity: O(nnz) for the components and the acyclic part, plus the sweeps of cyclic components
/// (O(nnz of the component) each). `iterations` counts state backups divided by |S|, rounded up.
template <Mdp M>
[[nodiscard]] mdp_solution solve(const topological_value_iteration& cfg, const M& m) {
  const stopwatch clock;
  detail::check_epsilon(cfg.epsilon);
  const real g = detail::checked_discount(cfg.discount, static_cast<real>(m.discount()));
  const std::size_t n = m.num_states();
  const bellman_operator<M> op(m, g);
  const auto num_actions = op.num_actions();

  std::vector<state_index> comp;
  const std::size_t num_components = state_components(m, comp);
  // Members of each component, in increasing state order (counting sort).
  std::vector<std::size_t> first(num_components + 1, 0);
  for (state_index s = 0; s < n; ++s) ++first[comp[s] + 1];
  for (std::size_t c = 0; c < num_components; ++c) first[c + 1] += first[c];
  std::vector<state_index> members(n);
  {
    std::vector<std::size_t> cursor(first.begin(), first.end() - 1);
    for (state_index s = 0; s < n; ++s) members[cursor[comp[s]]++] = s;
  }
  if (g == 1.0 && num_components < n)
    return solve(value_iteration{.epsilon = cfg.epsilon, .discount = g, .max_iterations = cfg.max_iterations,
                                 .stop = cfg.stop, .progress = cfg.progress},
                 m);

  mdp_solution out;
  std::vector<real> values(n, 0.0);
  std::vector<action_index> actions(n, 0);
  std::vector<real> error(num_components, 0.0);
  std::vector<real> scratch;  // Jacobi check sweeps of closed components
  const real c = g < 1.0 ? g / (1.0 - g) : 0.0;
  std::size_t backups = 0;
  std::optional<solver_status> status;
  real worst = 0.0;

  for (std::size_t k = 0; k < num_components && !status; ++k) {
    const std::span<const state_index> states(members.data() + first[k], first[k + 1] - first[k]);
    real delta = 0.0;    // largest error of a successor component
    bool closed = true;  // no transition leaves the component
    for (state_index s : states)
      for (action_index a = 0; a < num_actions; ++a)
        for (auto [t, p] : m.transition(s, a))
          if (p > 0.0 && comp[t] != k) delta = std::max(delta, error[comp[t]]), closed = false;

    if (states.size() == 1) {
      const state_index s = states[0];
      backup_result best{-std::numeric_limits<real>::infinity(), 0};
      for (action_index a = 0; a < num_actions; ++a) {
        real self = 0.0, rest = 0.0;
        for (auto [t, p] : m.transition(s, a)) (t == s ? self : rest) += p * (t == s ? 1.0 : values[t]);
        const real r = op.reward(s, a);
        real x;
        if (g * self < 1.0)
          x = (r + g * rest) / (1.0 - g * self);
        else  // γ = 1 and a certain self-loop: staying forever is worth 0, +∞ or −∞
          x = r == 0.0 ? 0.0 : r * std::numeric_limits<real>::infinity();
        if (x > best.value || a == 0) best = {x, a};
      }
      values[s] = best.value;
      actions[s] = best.action;
      ++backups;
      if (!std::isfinite(best.value)) status = solver_status::diverged;
      error[k] = g * delta;
      worst = std::max(worst, error[k]);
      if ((k & 4095) == 0 && clock.seconds() >= cfg.stop.seconds) status = solver_status::time_limit;
      continue;
    }

    // A cyclic component (γ < 1 here): Gauss–Seidel sweeps with one-sided bounds. A closed component
    // (nothing leaves it, e.g. the whole of a strongly connected model) is an MDP of its own, for which
    // McQueen's two-sided bounds hold: it is swept Jacobi, which these bounds stop far earlier.
    const real target = std::max(cfg.epsilon - g * delta, cfg.epsilon * (1.0 - g));
    std::size_t sweeps = 0;
    bool check = closed;  // Jacobi sweeps with two-sided bounds
    if (closed && scratch.empty()) scratch.resize(n);
    for (;;) {
      detail::sweep_stats st;
      if (check) {
        st = detail::jacobi_sweep(op, states, values.data(), scratch.data(), actions.data());
        for (state_index s : states) values[s] = scratch[s];
      } else {
        st = detail::gauss_seidel_sweep(op, states, values.data(), actions.data());
      }
      ++sweeps;
      backups += states.size();
      if (!std::isfinite(st.d_min) || !std::isfinite(st.d_max)) {
        status = solver_status::diverged;
        break;
      }
      out.residual = std::max(std::abs(st.d_min), std::abs(st.d_max));
      const auto [half_width, shift] = detail::mcqueen_interval(st, c, check);
      if (half_width <= target || sweeps >= cfg.max_iterations || sweeps >= cfg.stop.iterations ||
          clock.seconds() >= cfg.stop.seconds) {
        if (half_width > target)
          status = clock.seconds() >= cfg.stop.seconds ? solver_status::time_limit : solver_status::iteration_limit;
        for (state_index s : states) values[s] += shift;
        error[k] = g * delta + half_width;
        worst = std::max(worst, error[k]);
        break;
      }
      check = closed;
    }
    if (cfg.progress)
      cfg.progress({.stage = "topological_value_iteration", .iteration = k + 1, .elapsed_s = clock.seconds(),
                    .residual = out.residual, .size = states.size()});
  }

  if (!status) status = solver_status::converged;
  if (num_components == n && out.residual == std::numeric_limits<real>::infinity()) out.residual = 0.0;
  out.bound = *status == solver_status::converged || *status == solver_status::iteration_limit ||
                      *status == solver_status::time_limit
                  ? (*status == solver_status::converged ? worst : std::numeric_limits<real>::infinity())
                  : std::numeric_limits<real>::infinity();
  out.iterations = n == 0 ? 0 : (backups + n - 1) / n;
  out.finish(deterministic_policy(std::move(actions)), std::move(values), *status, clock.seconds());
  return out;
}

}  // namespace dtplan
