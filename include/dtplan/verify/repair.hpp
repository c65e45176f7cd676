#pragma once
/// \file
/// Policy repair: the paper's Figure 4 (safety assurance and policy repair), bounded in iterations,
/// and the estimate of the noise (μ, σ) from observed traces with confidence intervals.
///
/// `assure(model_for, policy, unsafe, noise, options)` runs the scheme:
/// 1. build the model of the observed conditions, `model_for(μ, σ)` — μ̂ when the interval for μ
///    excludes 0 (a shifted trajectory, as when another person moves the object), else 0; σ the upper
///    confidence limit (conservative) or the point estimate;
/// 2. check the policy there: P(F unsafe) ≤ ε certifies it;
/// 3. if even the best policy has Pmin(F unsafe) > ε, the noise is too large for any policy: safety
///    cannot be assured, and the report says why, with the best achievable probability;
/// 4. if the trajectory is shifted, re-plan on the shifted model and check again;
/// 5. otherwise (or if re-planning was not enough) repair (`repair_policy`): compute the critical
///    subsystem of the induced chain (counterexample.hpp), forbid — or penalise — the policy's
///    actions that enter the unsafe states on its paths, re-plan, check again, up to `max_iterations` times.
/// Every iteration is reported: P(F unsafe), expected reward and what changed.
///
/// Re-planning maximises the expected reward (total with γ = 1 by default, runs stopped on entering
/// an unsafe state, as in constrained.hpp) among the allowed actions, by value iteration.
/// Repair is a heuristic; `solve_constrained` gives the best policy that meets ε directly, and its
/// reward is never below a repaired policy's (both are checked with the same criterion).
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/counterexample.hpp>
#include <dtplan/verify/induced_dtmc.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dtplan {

// ---------------------------------------------------------------- statistics

namespace detail {

/// Regularised incomplete beta I_x(a, b) by Lentz's continued fraction (converges for x < (a+1)/(a+b+2)).
inline real beta_fraction(real a, real b, real x) {
  const real tiny = 1e-300;
  real c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  real h = d;
  for (int m = 1; m < 500; ++m) {
    const real m2 = 2.0 * m;
    real aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1.0 + aa * d, c = 1.0 + aa / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d), c = std::abs(c) < tiny ? tiny : c;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1.0 + aa * d, c = 1.0 + aa / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d), c = std::abs(c) < tiny ? tiny : c;
    const real del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return h;
}
inline real incomplete_beta(real a, real b, real x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const real front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}
/// Regularised lower incomplete gamma P(a, x): series below a + 1, continued fraction above.
inline real incomplete_gamma(real a, real x) {
  if (x <= 0.0) return 0.0;
  const real log_front = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    real sum = 1.0 / a, term = sum;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return sum * std::exp(log_front);
  }
  const real tiny = 1e-300;
  real b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const real an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    const real del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return 1.0 - std::exp(log_front) * h;
}
/// Inverts an increasing CDF on [lo, hi] by bisection (to rounding).
template <class F>
real invert(F&& cdf, real p, real lo, real hi) {
  for (int i = 0; i < 200; ++i) {
    const real mid = lo + (hi - lo) / 2;
    if (mid == lo || mid == hi) break;
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return lo + (hi - lo) / 2;
}
}  // namespace detail

/// Φ⁻¹(p), the standard normal quantile.
[[nodiscard]] inline real normal_quantile(real p) {
  return detail::invert([](real x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }, p, -40.0, 40.0);
}
/// The quantile of Student's t with ν degrees of freedom.
[[nodiscard]] inline real student_t_quantile(real p, real nu) {
  auto cdf = [nu](real t) {
    const real tail = 0.5 * detail::incomplete_beta(nu / 2, 0.5, nu / (nu + t * t));
    return t >= 0 ? 1.0 - tail : tail;
  };
  return detail::invert(cdf, p, -1e6, 1e6);
}
/// The quantile of χ² with k degrees of freedom.
[[nodiscard]] inline real chi_squared_quantile(real p, real k) {
  return detail::invert([k](real x) { return detail::incomplete_gamma(k / 2, x / 2); }, p, 0.0, 1e6 + 100 * k);
}

/// μ and σ of the observed deviations, with confidence intervals: Student's t for μ,
/// χ² for σ (exact for Gaussian deviations).
struct noise_estimate {
  std::size_t samples = 0;
  real mu = 0.0, sigma = 0.0;        ///< sample mean and standard deviation (n − 1)
  real mu_low = 0.0, mu_high = 0.0;  ///< confidence interval for μ
  real sigma_low = 0.0, sigma_high = 0.0;
  real confidence = 0.95;
  /// The interval for μ excludes 0: the trajectory is shifted.
  [[nodiscard]] bool shifted() const { return mu_low > 0.0 || mu_high < 0.0; }
};

/// Estimates (μ, σ) from deviations of the observed object position from the nominal trajectory
/// (in the model's units, e.g. discretisation steps). Needs at least 2 samples; throws `error` otherwise.
[[nodiscard]] inline noise_estimate estimate_noise(std::span<const real> deviations, real confidence = 0.95) {
  const std::size_t n = deviations.size();
  if (n < 2)
    throw error({.message = "estimating noise needs at least two observed deviations", .expected = ">= 2 samples",
                 .found = std::to_string(n)});
  if (!(confidence > 0.0 && confidence < 1.0))
    throw error({.message = "invalid confidence level", .expected = "a value in (0, 1)", .found = pctl::detail::number_text(confidence)});
  noise_estimate e;
  e.samples = n;
  e.confidence = confidence;
  real mean = 0.0, m2 = 0.0;  // Welford
  for (std::size_t i = 0; i < n; ++i) {
    const real d = deviations[i] - mean;
    mean += d / static_cast<real>(i + 1);
    m2 += d * (deviations[i] - mean);
  }
  const real dof = static_cast<real>(n - 1);
  e.mu = mean;
  e.sigma = std::sqrt(m2 / dof);
  const real alpha = 1.0 - confidence;
  const real t = student_t_quantile(1.0 - alpha / 2, dof);
  e.mu_low = mean - t * e.sigma / std::sqrt(static_cast<real>(n));
  e.mu_high = mean + t * e.sigma / std::sqrt(static_cast<real>(n));
  e.sigma_low = std::sqrt(m2 / chi_squared_quantile(1.0 - alpha / 2, dof));
  e.sigma_high = std::sqrt(m2 / chi_squared_quantile(alpha / 2, dof));
  return e;
}

/// Deviations of observed traces from the nominal positions, step by step, divided by `step`
/// (traces may be shorter than the nominal trajectory; longer ones are an error).
[[nodiscard]] inline std::vector<real> trace_deviations(const std::vector<std::vector<real>>& traces,
                                                        std::span<const real> nominal, real step = 1.0) {
  std::vector<real> out;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    if (traces[i].size() > nominal.size())
      throw error({.message = "trace " + std::to_string(i) + " is longer than the nominal trajectory",
                   .expected = "at most " + std::to_string(nominal.size()) + " positions",
                   .found = std::to_string(traces[i].size())});
    for (std::size_t k = 0; k < traces[i].size(); ++k) out.push_back((traces[i][k] - nominal[k]) / step);
  }
  return out;
}

// ---------------------------------------------------------------- repair

enum class repair_status {
  certified,                   ///< the given policy meets ε
  certified_after_replanning,  ///< re-planned on the shifted model, meets ε
  certified_after_repair,      ///< repaired (actions forbidden / penalised), meets ε
  cannot_assure,               ///< Pmin > ε: no policy meets ε under the observed noise
  not_repaired,                ///< max_iterations reached, or nothing left to forbid (see solve_constrained)
};

[[nodiscard]] inline const char* to_string(repair_status s) {
  switch (s) {
    case repair_status::certified: return "certified";
    case repair_status::certified_after_replanning: return "certified_after_replanning";
    case repair_status::certified_after_repair: return "certified_after_repair";
    case repair_status::cannot_assure: return "cannot_assure";
    case repair_status::not_repaired: return "not_repaired";
  }
  return "";
}

/// How the actions found in the critical subsystem are taken away.
enum class repair_mode {
  forbid,    ///< removed from the choices of re-planning
  penalise,  ///< their reward lowered by `penalty`
};

struct repair_options {
  real epsilon = 0.01;
  std::size_t max_iterations = 10;    ///< repair rounds
  std::optional<real> discount{};     ///< of re-planning and the reported reward; default 1
  repair_mode mode = repair_mode::forbid;
  real penalty = 1000.0;              ///< with repair_mode::penalise
  std::size_t max_paths = 10'000;     ///< of each counterexample
  real confidence = 0.95;             ///< (assure) of the noise intervals
  bool conservative_sigma = true;     ///< (assure) model σ by its upper confidence limit
  std::string unsafe_label = "unsafe";
};

/// One iteration of the loop: what was done and where it left the policy.
struct repair_step {
  std::size_t iteration = 0;
  std::string action;               ///< "check", "replan", "repair", "give up"
  real risk = 0.0;                  ///< P(F unsafe) of the policy after the step (the verifier's)
  real reward = 0.0;                ///< its expected reward
  std::size_t subsystem_states = 0; ///< of the critical subsystem that guided a repair
  std::size_t removed_actions = 0;  ///< (state, action) pairs forbidden or penalised in this step
  std::size_t changed_states = 0;   ///< states whose action changed
  std::string note;
};

struct repair_result {
  repair_status status = repair_status::not_repaired;
  deterministic_policy policy;
  real risk = 0.0, reward = 0.0;
  real best_achievable = 0.0;        ///< Pmin(F unsafe) of the model checked
  std::optional<noise_estimate> noise;  ///< (assure) the estimate used
  real model_mu = 0.0, model_sigma = 0.0;  ///< (assure) the parameters of the model checked
  std::vector<repair_step> steps;
  std::string reason;                ///< one sentence for the user
};

namespace detail {

/// The MDP with some (state, action) rewards lowered (repair_mode::penalise).
template <Mdp M>
struct penalised_mdp {
  const M* m;
  const std::vector<char>* flagged;
  real penalty;
  [[nodiscard]] std::size_t num_states() const { return m->num_states(); }
  [[nodiscard]] std::size_t num_actions() const { return m->num_actions(); }
  [[nodiscard]] real discount() const { return m->discount(); }
  [[nodiscard]] real reward(state_index s, action_index a) const {
    return m->reward(s, a) - ((*flagged)[std::size_t{s} * m->num_actions() + a] ? penalty : 0.0);
  }
  [[nodiscard]] auto transition(state_index s, action_index a) const { return m->transition(s, a); }
  [[nodiscard]] state_index initial_state() const { return m->initial_state(); }
  [[nodiscard]] sparse_distribution initial_distribution() const { return start_distribution(*m); }
};

template <Mdp M>
std::pair<real, real> risk_and_reward(const M& m, const deterministic_policy& pi, const state_set& unsafe, real gamma,
                                      const std::string& label) {
  const std::vector<state_label> labels{{label, [&unsafe](state_index s) { return unsafe.contains(s); }}};
  verify_options opt;
  opt.precision = 1e-12;
  const real risk = check(induce(m, pi, labels), "P=? [ F \"" + label + "\" ]", opt).value;
  const real reward = evaluate_risk_reward(m, randomised_policy(pi), unsafe, gamma, start_distribution(m)).reward_at_start;
  return {risk, reward};
}

template <Mdp M>
deterministic_policy replan(const M& m, const state_set& unsafe, real gamma, const std::vector<char>* allowed) {
  auto sol = solve_relaxed(m, unsafe, 0.0, gamma, 1e-10, 1'000'000, allowed);
  if (!sol.converged)
    throw error({.message = "re-planning did not converge", .hint = "with discount 1 every policy must stop; set a discount below 1"});
  return std::move(sol.policy);
}

inline std::size_t count_changes(const deterministic_policy& a, const deterministic_policy& b) {
  std::size_t c = 0;
  for (state_index s = 0; s < a.num_states(); ++s) c += a[s] != b[s];
  return c;
}

}  // namespace detail

/// The repair loop on one model (steps 2, 3 and 5 of the file comment): check; if P(F unsafe) > ε,
/// compute the counterexample of the induced chain (its most probable paths into the unsafe states,
/// until their mass exceeds ε, and the critical subsystem they span), remove the policy's action at
/// the last state of each path — the action that enters the unsafe state — re-plan among the
/// remaining actions and check again. A state keeps its last action.
template <Mdp M>
[[nodiscard]] repair_result repair_policy(const M& m, const state_set& unsafe, deterministic_policy policy,
                                          const repair_options& o = {}) {
  const std::size_t n = m.num_states(), na = m.num_actions();
  if (unsafe.size() != n || policy.num_states() != n)
    throw error({.message = "repair: the unsafe set or the policy does not fit the model", .expected = std::to_string(n) + " states",
                 .found = std::to_string(unsafe.size()) + " and " + std::to_string(policy.num_states())});
  const real gamma = o.discount.value_or(1.0);
  repair_result r;
  r.best_achievable = min_risk(m, unsafe).value;
  auto [risk, reward] = detail::risk_and_reward(m, policy, unsafe, gamma, o.unsafe_label);
  r.steps.push_back({0, "check", risk, reward, 0, 0, 0, "the policy as given"});
  std::vector<char> allowed(n * na, 1), flagged(n * na, 0);
  for (std::size_t it = 1; risk > o.epsilon && it <= o.max_iterations; ++it) {
    if (r.best_achievable > o.epsilon) break;
    const std::vector<state_label> labels{{o.unsafe_label, [&unsafe](state_index s) { return unsafe.contains(s); }}};
    const auto chain = induce(m, policy, labels);
    counterexample_options copt;
    copt.max_paths = o.max_paths;
    const pctl::property property = pctl::parse("P<=" + pctl::detail::number_text(o.epsilon) + " [ F \"" + o.unsafe_label + "\" ]");
    const counterexample_result cx = counterexample(chain, property, copt);
    // The actions that enter the unsafe states on the counterexample's paths: the last step of each
    // evidence. (Removing every action of the subsystem's states would also remove the safe ones
    // that merely lie on the way.)
    std::size_t removed = 0;
    for (const evidence_path& path : cx.paths) {
      if (path.states.size() < 2) continue;
      const state_index s = path.states[path.states.size() - 2];
      const std::size_t row = std::size_t{s} * na + policy[s];
      if (o.mode == repair_mode::forbid) {
        std::size_t left = 0;
        for (action_index a = 0; a < na; ++a) left += allowed[std::size_t{s} * na + a];
        if (allowed[row] && left > 1) allowed[row] = 0, ++removed;
      } else if (!flagged[row]) {
        flagged[row] = 1, ++removed;
      }
    }
    if (removed == 0) {
      r.steps.push_back({it, "give up", risk, reward, cx.subsystem ? cx.subsystem->states.size() : 0, 0, 0,
                         "every action that enters the unsafe states on the counterexample is already removed"});
      break;
    }
    deterministic_policy next;
    if (o.mode == repair_mode::forbid) {
      next = detail::replan(m, unsafe, gamma, &allowed);
    } else {
      const detail::penalised_mdp<M> pm{&m, &flagged, o.penalty};
      next = detail::replan(pm, unsafe, gamma, nullptr);
    }
    const std::size_t changed = detail::count_changes(policy, next);
    policy = std::move(next);
    std::tie(risk, reward) = detail::risk_and_reward(m, policy, unsafe, gamma, o.unsafe_label);
    r.steps.push_back({it, "repair", risk, reward, cx.subsystem ? cx.subsystem->states.size() : 0, removed, changed,
                       (o.mode == repair_mode::forbid ? "forbade " : "penalised ") + std::to_string(removed) +
                           " actions entering the unsafe states on the counterexample's paths, re-planned"});
  }
  r.policy = std::move(policy);
  r.risk = risk;
  r.reward = reward;
  char buffer[256];
  if (risk <= o.epsilon) {
    r.status = r.steps.size() == 1 ? repair_status::certified : repair_status::certified_after_repair;
    std::snprintf(buffer, sizeof buffer, "P(F unsafe) = %.6g <= %.6g", risk, o.epsilon);
  } else if (r.best_achievable > o.epsilon) {
    r.status = repair_status::cannot_assure;
    std::snprintf(buffer, sizeof buffer,
                  "no policy meets the bound: the best achievable P(F unsafe) is %.6g > %.6g", r.best_achievable, o.epsilon);
  } else {
    r.status = repair_status::not_repaired;
    std::snprintf(buffer, sizeof buffer,
                  "P(F unsafe) = %.6g > %.6g after %zu repair steps; a policy with %.6g exists (use solve_constrained)",
                  risk, o.epsilon, r.steps.size() - 1, r.best_achievable);
  }
  r.reason = buffer;
  return r;
}

/// The paper's Figure 4 (see the file comment).
/// \param model_for callable (μ, σ) → an `Mdp` over the same states as the policy (the noise model)
/// \param noise the estimate from observed traces (`estimate_noise`)
template <class F>
  requires Mdp<std::invoke_result_t<F, real, real>>
[[nodiscard]] repair_result assure(F&& model_for, const deterministic_policy& policy, const state_set& unsafe,
                                   const noise_estimate& noise, const repair_options& o = {}) {
  const real gamma = o.discount.value_or(1.0);
  const real mu = noise.shifted() ? noise.mu : 0.0;
  const real sigma = o.conservative_sigma ? noise.sigma_high : noise.sigma;
  const auto m = std::invoke(model_for, mu, sigma);
  repair_result r;
  r.noise = noise;
  r.model_mu = mu;
  r.model_sigma = sigma;
  char buffer[320];
  auto [risk, reward] = detail::risk_and_reward(m, policy, unsafe, gamma, o.unsafe_label);
  std::snprintf(buffer, sizeof buffer, "checked under mu = %.4g, sigma = %.4g (estimated from %zu samples)", mu, sigma, noise.samples);
  r.steps.push_back({0, "check", risk, reward, 0, 0, 0, buffer});
  r.best_achievable = min_risk(m, unsafe).value;
  r.policy = policy;
  r.risk = risk;
  r.reward = reward;
  if (risk <= o.epsilon) {
    r.status = repair_status::certified;
    std::snprintf(buffer, sizeof buffer, "P(F unsafe) = %.6g <= %.6g under the observed noise", risk, o.epsilon);
    r.reason = buffer;
    return r;
  }
  if (r.best_achievable > o.epsilon) {
    r.status = repair_status::cannot_assure;
    std::snprintf(buffer, sizeof buffer,
                  "safety cannot be assured: with sigma = %.4g (upper %g%% limit of the estimate %.4g) the best achievable "
                  "P(F unsafe) is %.6g > %.6g",
                  sigma, 100 * noise.confidence, noise.sigma, r.best_achievable, o.epsilon);
    r.reason = buffer;
    r.steps.push_back({1, "give up", risk, reward, 0, 0, 0, r.reason});
    return r;
  }
  deterministic_policy start = policy;
  if (noise.shifted()) {
    start = detail::replan(m, unsafe, gamma, nullptr);
    const std::size_t changed = detail::count_changes(policy, start);
    std::tie(risk, reward) = detail::risk_and_reward(m, start, unsafe, gamma, o.unsafe_label);
    std::snprintf(buffer, sizeof buffer, "trajectory shifted (mu in [%.4g, %.4g]): re-planned on the shifted model",
                  noise.mu_low, noise.mu_high);
    r.steps.push_back({1, "replan", risk, reward, 0, 0, changed, buffer});
    if (risk <= o.epsilon) {
      r.status = repair_status::certified_after_replanning;
      r.policy = std::move(start);
      r.risk = risk;
      r.reward = reward;
      std::snprintf(buffer, sizeof buffer, "re-planned for the shifted trajectory: P(F unsafe) = %.6g <= %.6g", risk, o.epsilon);
      r.reason = buffer;
      return r;
    }
  }
  repair_result inner = repair_policy(m, unsafe, std::move(start), o);
  const std::size_t offset = r.steps.size();
  for (std::size_t i = 1; i < inner.steps.size(); ++i) {  // its step 0 repeats the last check
    inner.steps[i].iteration += offset - 1;
    r.steps.push_back(std::move(inner.steps[i]));
  }
  r.status = inner.status;
  r.policy = std::move(inner.policy);
  r.risk = inner.risk;
  r.reward = inner.reward;
  r.reason = inner.reason;
  return r;
}

}  // namespace dtplan
