#pragma once
/// \file
/// Point-based value iteration baselines: `solve(pbvi{...}, m)` (Pineau, Gordon and Thrun
/// 2003) and `solve(perseus{...}, m)` (Spaan and Vlassis 2005).
///
/// PBVI alternates backups of Γ at every belief of a set B with expansions of B (for each
/// b and action, one simulated successor; the one farthest in L1 from B joins it).
/// Perseus samples B once by random exploration, then does randomised backups: a backup at
/// a random belief not yet improved, until every belief of B is improved.
///
/// Both keep Γ a set of plan values (PBVI starts from the blind bound, Perseus from min R/(1−γ)), so `lower` is
/// sound; `upper` is FIB's value at b0. With `pbvi::horizon = H > 0`, PBVI solves the
/// H-step problem instead (Γ_0 = {0}, exactly H backups; `upper` from H steps of QMDP):
/// this is also how an undiscounted (γ = 1) model is solved.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/point_based_backup.hpp>
#include <dtplan/solver/point_based_result.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace dtplan {

/// Options of PBVI.
struct pbvi {
  std::size_t expansions = 8;         ///< rounds of belief-set expansion (B at most doubles each round)
  std::size_t backups_per_expansion = 0;  ///< sweeps of backups over B per round; 0: until the value at B moves < 1e-9·scale, at most 200
  std::size_t max_beliefs = 5000;     ///< B never grows beyond this
  std::size_t horizon = 0;            ///< > 0: solve the finite-horizon problem with exactly this many backups
  real precision = 0.0;               ///< stop early once FIB(b0) − L(b0) ≤ precision
  double timeout_s = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 1;
  progress_callback progress{};
};

/// Options of Perseus.
struct perseus {
  std::size_t beliefs = 1000;         ///< size of the sampled set B
  std::size_t exploration_horizon = 0;  ///< random-walk length from b0; 0: from γ as in `simulate_policy`
  std::size_t iterations = 200;       ///< randomised backup stages at most
  real precision = 0.0;
  double timeout_s = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 1;
  progress_callback progress{};
};

namespace detail {
inline real l1_distance(const belief& a, const belief& b) {
  real d = 0.0;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a.index(i) < b.index(j))) d += a.probability(i++);
    else if (i == a.size() || b.index(j) < a.index(i)) d += b.probability(j++);
    else d += std::abs(a.probability(i++) - b.probability(j++));
  }
  return d;
}

/// H steps of the QMDP recursion from zero: an upper bound on the H-step value.
template <Pomdp M>
real finite_horizon_qmdp(const M& m, std::size_t horizon, const belief& b0) {
  const std::size_t ns = m.num_states(), na = m.num_actions();
  std::vector<real> v(ns, 0.0), q(ns * na, 0.0);
  for (std::size_t h = 0; h < horizon; ++h) {
    for (std::size_t s = 0; s < ns; ++s)
      for (std::size_t a = 0; a < na; ++a) {
        real x = m.reward(static_cast<state_index>(s), static_cast<action_index>(a));
        for (auto [s2, t] : m.transition(static_cast<state_index>(s), static_cast<action_index>(a)))
          x += m.discount() * t * v[s2];
        q[s * na + a] = x;
      }
    for (std::size_t s = 0; s < ns; ++s) v[s] = *std::max_element(q.begin() + s * na, q.begin() + (s + 1) * na);
  }
  if (horizon == 0) return 0.0;
  real best = -std::numeric_limits<real>::infinity();
  for (std::size_t a = 0; a < na; ++a) {
    real x = 0.0;
    for (auto [s, p] : b0) x += p * q[std::size_t{s} * na + a];
    best = std::max(best, x);
  }
  return best;
}

inline void report_point_based(const progress_callback& cb, const char* stage, std::size_t it, double t, real l,
                               real u, std::size_t alphas, std::size_t backups, std::size_t beliefs) {
  if (!cb) return;
  progress_report r;
  r.stage = stage;
  r.iteration = it;
  r.elapsed_s = t;
  r.lower = l;
  r.upper = u;
  r.residual = u - l;
  r.size = alphas;
  r.backups = backups;
  r.points = beliefs;
  cb(r);
}

/// After a stage of a point-based solver: reports it, and says whether the solver stops there (the gap to the
/// upper bound `u` within `opt.precision`, or `opt.timeout_s` passed).
template <class Options>
std::optional<solver_status> report_stage(const Options& opt, const char* stage, std::size_t it, const stopwatch& clock,
                                          real l, real u, std::size_t alphas, std::size_t backups, std::size_t beliefs) {
  const double t = clock.seconds();
  report_point_based(opt.progress, stage, it, t, l, u, alphas, backups, beliefs);
  if (opt.precision > 0.0 && u - l <= opt.precision) return solver_status::gap_reached;
  if (t >= opt.timeout_s) return solver_status::time_limit;
  return std::nullopt;
}

/// Keeps one copy of vectors that are equal, and drops those pointwise dominated by another.
inline void prune_pointwise_dominated(std::vector<alpha_vector>& gamma) {
  std::vector<unsigned char> drop(gamma.size(), 0);
  for (std::size_t i = 0; i < gamma.size(); ++i)
    for (std::size_t j = 0; j < gamma.size() && !drop[i]; ++j) {
      if (i == j || drop[j]) continue;
      bool dominated = true;
      for (std::size_t s = 0; s < gamma[i].values.size() && dominated; ++s)
        dominated = gamma[i].values[s] <= gamma[j].values[s];
      drop[i] = dominated;
    }
  std::size_t out = 0;
  for (std::size_t i = 0; i < gamma.size(); ++i)
    if (!drop[i]) {
      if (out != i) gamma[out] = std::move(gamma[i]);
      ++out;
    }
  gamma.resize(out);
}
}  // namespace detail

/// PBVI. \tparam M a `Pomdp`. Throws when γ = 1 and no horizon is given.
template <Pomdp M>
[[nodiscard]] point_based_result solve(const pbvi& opt, const M& m) {
  stopwatch clock;
  const bool finite = opt.horizon > 0;
  if (!finite) require_discounted(m, "PBVI without a horizon");
  const belief b0 = initial_belief(m);
  const real upper = finite ? detail::finite_horizon_qmdp(m, opt.horizon, b0) : fib_upper_bound(m).value(b0);
  std::vector<alpha_vector> gamma;
  if (finite) gamma.push_back(alpha_vector{.action = 0, .values = std::vector<real>(m.num_states(), 0.0)});
  else gamma = blind_lower_bound(m);

  backup_workspace<M> w(m);
  std::vector<belief> set{b0};
  std::mt19937_64 rng(opt.seed);
  point_based_result out;
  out.upper = upper;
  std::size_t sweeps = 0;
  auto sweep = [&] {
    std::vector<alpha_vector> next;
    next.reserve(set.size());
    for (const auto& b : set) {
      auto [alpha, v] = point_based_backup(m, w, gamma, b);
      // A backup never lowers the value at b in the discounted case; keep the old best if round-off says otherwise.
      const auto [k, old] = best_alpha(gamma, b);
      next.push_back(!finite && v < old ? gamma[k] : std::move(alpha));
      ++out.backups;
    }
    detail::prune_pointwise_dominated(next);
    gamma = std::move(next);
    ++sweeps;
  };
  auto expand = [&] {
    const std::size_t n = set.size();
    for (std::size_t i = 0; i < n && set.size() < opt.max_beliefs; ++i) {
      belief farthest;
      real far_d = 0.0;
      for (action_index a = 0; a < m.num_actions(); ++a) {
        // One simulated successor: a state from b, a next state, an observation.
        const state_index s = detail::sample_index(set[i], rng);
        const state_index s2 = detail::sample_index(m.transition(s, a), rng);
        const auto o = static_cast<observation_index>(detail::sample_index(m.observation(a, s2), rng));
        auto nb = w.updater.try_update(set[i], a, o);
        if (!nb) continue;
        real d = std::numeric_limits<real>::infinity();
        for (const auto& b : set) d = std::min(d, detail::l1_distance(*nb, b));
        if (d > far_d) far_d = d, farthest = std::move(*nb);
      }
      if (far_d > 1e-9) set.push_back(std::move(farthest));
    }
  };

  out.status = solver_status::iteration_limit;
  if (finite) {
    for (std::size_t e = 0; e < opt.expansions; ++e) expand();
    for (std::size_t h = 0; h < opt.horizon; ++h) {
      if (clock.seconds() >= opt.timeout_s) {
        out.status = solver_status::time_limit;
        break;
      }
      sweep();
      detail::report_point_based(opt.progress, "pbvi", sweeps, clock.seconds(), best_alpha(gamma, b0).second, upper,
                                 gamma.size(), out.backups, set.size());
    }
    if (sweeps == opt.horizon) out.status = solver_status::converged;  // the H-step plans at B, by construction
  } else {
    const real scale = std::max<real>(1.0, std::abs(upper));
    for (std::size_t e = 0; e <= opt.expansions; ++e) {
      if (e > 0) expand();
      std::vector<real> before(set.size());
      for (std::size_t k = 0; opt.backups_per_expansion == 0 ? k < 200 : k < opt.backups_per_expansion; ++k) {
        for (std::size_t i = 0; i < set.size(); ++i) before[i] = best_alpha(gamma, set[i]).second;
        sweep();
        real change = 0.0;
        for (std::size_t i = 0; i < set.size(); ++i) change = std::max(change, best_alpha(gamma, set[i]).second - before[i]);
        if (opt.backups_per_expansion == 0 && change < 1e-9 * scale) break;
        if (clock.seconds() >= opt.timeout_s) break;
      }
      if (const auto stop = detail::report_stage(opt, "pbvi", sweeps, clock, best_alpha(gamma, b0).second, upper,
                                                 gamma.size(), out.backups, set.size())) {
        out.status = *stop;
        break;
      }
    }
  }
  out.lower = best_alpha(gamma, b0).second;
  out.iterations = sweeps;
  out.beliefs = set.size();
  out.time_s = clock.seconds();
  out.policy = alpha_vector_policy(std::move(gamma));
  return out;
}

/// Perseus. \tparam M a `Pomdp`. Throws when γ = 1.
template <Pomdp M>
[[nodiscard]] point_based_result solve(const perseus& opt, const M& m) {
  stopwatch clock;
  require_discounted(m, "Perseus");
  const belief b0 = initial_belief(m);
  const real upper = fib_upper_bound(m).value(b0);
  // Γ starts as Spaan and Vlassis do, from min R/(1−γ): the blind bound can be a fixed point of
  // the backups at every sampled belief (tiger's "listen"), where Perseus's non-strict test stalls.
  real rmin = std::numeric_limits<real>::infinity();
  for (std::size_t s = 0; s < m.num_states(); ++s)
    for (std::size_t a = 0; a < m.num_actions(); ++a)
      rmin = std::min<real>(rmin, m.reward(static_cast<state_index>(s), static_cast<action_index>(a)));
  std::vector<alpha_vector> gamma{
      alpha_vector{.action = 0, .values = std::vector<real>(m.num_states(), rmin / (1.0 - m.discount()))}};
  backup_workspace<M> w(m);
  std::mt19937_64 rng(opt.seed);
  // B: random walks from b0 with uniformly random actions.
  const std::size_t walk = opt.exploration_horizon ? opt.exploration_horizon : detail::default_horizon(m.discount());
  std::vector<belief> set{b0};
  while (set.size() < opt.beliefs) {
    belief b = b0;
    state_index s = detail::sample_index(b0, rng);
    for (std::size_t t = 0; t < walk && set.size() < opt.beliefs; ++t) {
      const auto a = static_cast<action_index>(rng() % m.num_actions());
      const state_index s2 = detail::sample_index(m.transition(s, a), rng);
      const auto o = static_cast<observation_index>(detail::sample_index(m.observation(a, s2), rng));
      auto nb = w.updater.try_update(b, a, o);
      if (!nb) break;
      b = std::move(*nb);
      s = s2;
      set.push_back(b);
    }
  }
  point_based_result out;
  out.upper = upper;
  out.status = solver_status::iteration_limit;
  std::vector<real> value(set.size());
  std::vector<std::size_t> pending;
  for (std::size_t stage = 0; stage < opt.iterations; ++stage) {
    for (std::size_t i = 0; i < set.size(); ++i) value[i] = best_alpha(gamma, set[i]).second;
    pending.resize(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) pending[i] = i;
    std::vector<alpha_vector> next;
    while (!pending.empty()) {
      const std::size_t pick = rng() % pending.size();
      const belief& b = set[pending[pick]];
      auto [alpha, v] = point_based_backup(m, w, gamma, b);
      ++out.backups;
      if (v >= value[pending[pick]]) next.push_back(std::move(alpha));
      else next.push_back(gamma[best_alpha(gamma, b).first]);
      // Keep the beliefs that the new set has not improved yet.
      std::size_t keep = 0;
      for (std::size_t k = 0; k < pending.size(); ++k)
        if (best_alpha(next, set[pending[k]]).second < value[pending[k]]) pending[keep++] = pending[k];
      pending.resize(keep);
    }
    gamma = std::move(next);
    real improvement = 0.0;
    for (std::size_t i = 0; i < set.size(); ++i)
      improvement = std::max(improvement, best_alpha(gamma, set[i]).second - value[i]);
    ++out.iterations;
    const real l = best_alpha(gamma, b0).second;
    if (const auto stop = detail::report_stage(opt, "perseus", out.iterations, clock, l, upper, gamma.size(),
                                               out.backups, set.size())) {
      out.status = *stop;
      break;
    }
    if (improvement < 1e-10 * std::max<real>(1.0, std::abs(l))) {
      out.status = solver_status::converged;  // a stage that improves no belief of B: a fixed point on B
      break;
    }
  }
  out.lower = best_alpha(gamma, b0).second;
  out.beliefs = set.size();
  out.time_s = clock.seconds();
  out.policy = alpha_vector_policy(std::move(gamma));
  return out;
}

}  // namespace dtplan
