#pragma once
/// \file
/// Initial bounds on the optimal value of a discounted POMDP:
/// the blind-policy lower bound (one alpha vector per action), and the QMDP and
/// fast informed (FIB) upper bounds, Q tables whose U(b) = max_a Σ_s b(s) Q(s, a).
///
/// All three are computed by Jacobi iteration of a monotone γ-contraction H with
/// H(Q + c) = H(Q) + γc, and made sound *whenever* the iteration stops by
/// McQueen's shift: with d = Q_{k+1} − Q_k, the fixed point lies in
/// [Q_{k+1} + γ/(1−γ)·min d, Q_{k+1} + γ/(1−γ)·max d] componentwise. Upper bounds
/// take the upper end and lower bounds the lower end, so an early stop only loosens them.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace dtplan {

/// Throws when γ = 1: the bounds below (and every solver built on them) need a
/// discounted model. Undiscounted models have a finite value only with an absorbing
/// goal or a finite horizon; the message says so.
template <Pomdp M>
void require_discounted(const M& m, const std::string& algorithm) {
  if (!(m.discount() < 1.0))
    throw error({.message = algorithm + " needs a discounted model (discount < 1)",
                 .found = "discount " + std::to_string(m.discount()),
                 .hint = "the total reward of an undiscounted POMDP is finite only with an absorbing goal or a "
                         "finite horizon; give the model a discount below 1 (e.g. 0.95; dtplan solve --discount G), "
                         "or use solve(pbvi{.horizon = H}, m) for a finite horizon H"});
}

/// Iteration limits shared by the bound computations.
struct bound_options {
  real tolerance = 1e-7;          ///< stop once the McQueen interval width γ/(1−γ)(max d − min d) is below this
  /// At least 1: McQueen's shift needs one application of the operator (zero is refused). With γ = 1
  /// also the cap on the policy-iteration steps of `undiscounted_qmdp_bound` (as SARSOP calls it).
  std::size_t max_iterations = 100000;
};

/// Throws unless `opt` can give a sound bound: zero iterations would shift a vector never iterated.
inline void require_iterations(const bound_options& opt, const std::string& algorithm) {
  if (opt.max_iterations == 0)
    throw error({.message = algorithm + ": bound_options.max_iterations must be at least 1",
                 .found = "max_iterations 0",
                 .hint = "McQueen's shift makes the bound sound only after one application of the operator; "
                         "any limit of 1 or more gives a sound (if loose) bound"});
}

/// The discount of `m` after both checks above: what every bound below starts with.
template <Pomdp M>
[[nodiscard]] real checked_bound_discount(const M& m, const bound_options& opt, const std::string& algorithm) {
  require_discounted(m, algorithm);
  require_iterations(opt, algorithm);
  return m.discount();
}

/// A Q table Q(s, a), stored row-major by state: `q[s * |A| + a]`.
struct q_bound {
  std::size_t num_states = 0;
  std::size_t num_actions = 0;
  std::vector<real> q;
  std::size_t iterations = 0;
  /// converged, or iteration_limit when the iteration stopped at its cap (the discounted bounds are
  /// sound either way, by McQueen's shift; see `sound`).
  solver_status status = solver_status::converged;
  /// Whether q is a proven bound. False only for `undiscounted_qmdp_bound` (and FIB iterated from it)
  /// stopped at its step cap: the table is then a policy's value, below V*, and must not be used as one.
  bool sound = true;

  [[nodiscard]] real operator()(std::size_t s, std::size_t a) const { return q[s * num_actions + a]; }

  /// max_a Σ_s b(s) Q(s, a).
  template <Distribution B>
  [[nodiscard]] real value(const B& b) const {
    real best = -std::numeric_limits<real>::infinity();
    for (std::size_t a = 0; a < num_actions; ++a) {
      real v = 0.0;
      for (auto [s, p] : b) v += p * q[std::size_t{s} * num_actions + a];
      best = std::max(best, v);
    }
    return best;
  }

  /// max_a Q(s, a) per state: the corner values of the sawtooth bound.
  [[nodiscard]] std::vector<real> state_values() const {
    std::vector<real> v(num_states, -std::numeric_limits<real>::infinity());
    for (std::size_t s = 0; s < num_states; ++s)
      for (std::size_t a = 0; a < num_actions; ++a) v[s] = std::max(v[s], q[s * num_actions + a]);
    return v;
  }

  /// One alpha vector per action, Q(·, a): the QMDP policy (or the FIB one).
  [[nodiscard]] alpha_vector_policy as_policy() const {
    std::vector<alpha_vector> vectors(num_actions);
    for (std::size_t a = 0; a < num_actions; ++a) {
      vectors[a].action = static_cast<action_index>(a);
      vectors[a].values.resize(num_states);
      for (std::size_t s = 0; s < num_states; ++s) vectors[a].values[s] = q[s * num_actions + a];
    }
    return alpha_vector_policy(std::move(vectors));
  }
};

namespace detail {
/// Applies McQueen's shift to the last iterate: `upper` picks the upper end.
inline void mcqueen_shift(std::vector<real>& next, const std::vector<real>& previous, real gamma, bool upper) {
  real lo = std::numeric_limits<real>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < next.size(); ++i) {
    const real d = next[i] - previous[i];
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  const real shift = gamma / (1.0 - gamma) * (upper ? hi : lo);
  for (real& v : next) v += shift;
}

inline bool mcqueen_converged(const std::vector<real>& next, const std::vector<real>& previous, real gamma,
                              real tolerance) {
  real lo = std::numeric_limits<real>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < next.size(); ++i) {
    const real d = next[i] - previous[i];
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  return gamma / (1.0 - gamma) * (hi - lo) <= tolerance;
}

/// Jacobi iteration of a Q-table operator from `out.q`: `apply(q, next)` writes H(q) into `next`; stops at
/// McQueen's tolerance or the cap, then shifts the last iterate up to a sound upper bound.
template <class Apply>
void iterate_upper_bound(q_bound& out, real gamma, const bound_options& opt, Apply apply) {
  std::vector<real> next(out.q.size());
  for (std::size_t it = 0; it < opt.max_iterations; ++it) {
    apply(static_cast<const std::vector<real>&>(out.q), next);
    out.iterations = it + 1;
    const bool done = mcqueen_converged(next, out.q, gamma, opt.tolerance);
    std::swap(out.q, next);
    out.status = done ? solver_status::converged : solver_status::iteration_limit;
    if (done) break;
  }
  mcqueen_shift(out.q, next, gamma, true);
}
}  // namespace detail

/// One application of the fast informed bound's operator at (s, a), for discounted and undiscounted models:
/// R(s, a) + γ Σ_o max_a′ Σ_s′ T(s′|s,a) O(o|a,s′) Q(s′, a′). Holds the per-observation scratch rows, so a
/// sweep allocates nothing; only the observations that occur are visited and reset.
template <Pomdp M>
class fib_operator {
 public:
  explicit fib_operator(const M& m)
      : m_(m), na_(m.num_actions()), acc_(std::size_t{m.num_observations()} * na_, 0.0), seen_(m.num_observations(), 0) {}

  [[nodiscard]] real operator()(state_index s, action_index a, const std::vector<real>& q, real gamma) {
    for (auto [s2, t] : m_.transition(s, a))
      for (auto [o, p] : m_.observation(a, s2)) {
        if (!seen_[o]) seen_[o] = 1, used_.push_back(o);
        const real w = t * p;
        real* row = &acc_[std::size_t{o} * na_];
        const real* qs = &q[std::size_t{s2} * na_];
        for (std::size_t a2 = 0; a2 < na_; ++a2) row[a2] += w * qs[a2];
      }
    real x = m_.reward(s, a);
    for (observation_index o : used_) {
      real* row = &acc_[std::size_t{o} * na_];
      x += gamma * *std::max_element(row, row + na_);
      std::fill(row, row + na_, 0.0);
      seen_[o] = 0;
    }
    used_.clear();
    return x;
  }

 private:
  const M& m_;
  std::size_t na_;
  std::vector<real> acc_;
  std::vector<unsigned char> seen_;
  std::vector<observation_index> used_;
};

/// The blind-policy lower bound: α_a = R(·, a) + γ T_a α_a, the value of always doing a.
/// Every vector is the value of an executable policy, so max_a α_a·b ≤ V*(b).
/// Complexity: O(iterations · nnz(T)). Throws when γ = 1.
template <Pomdp M>
[[nodiscard]] std::vector<alpha_vector> blind_lower_bound(const M& m, bound_options opt = {}) {
  const real gamma = checked_bound_discount(m, opt, "the blind lower bound");
  const std::size_t ns = m.num_states(), na = m.num_actions();
  std::vector<alpha_vector> out(na);
  std::vector<real> v(ns, 0.0), next(ns, 0.0);
  for (std::size_t a = 0; a < na; ++a) {
    std::fill(v.begin(), v.end(), 0.0);
    for (std::size_t it = 0; it < opt.max_iterations; ++it) {
      for (std::size_t s = 0; s < ns; ++s) {
        real x = m.reward(static_cast<state_index>(s), static_cast<action_index>(a));
        for (auto [s2, t] : m.transition(static_cast<state_index>(s), static_cast<action_index>(a)))
          x += gamma * t * v[s2];
        next[s] = x;
      }
      const bool done = detail::mcqueen_converged(next, v, gamma, opt.tolerance);
      std::swap(v, next);
      if (done || it + 1 == opt.max_iterations) break;
    }
    // v is the last iterate and next the one before: shift down to a sound lower bound.
    detail::mcqueen_shift(v, next, gamma, false);
    out[a].action = static_cast<action_index>(a);
    out[a].values = v;
  }
  return out;
}

/// The QMDP upper bound Q(s, a) = R(s, a) + γ Σ_s′ T(s′|s,a) max_a′ Q(s′, a′): the value when the
/// state becomes known after one step. Complexity: O(iterations · nnz(T)). Throws when γ = 1.
template <Pomdp M>
[[nodiscard]] q_bound qmdp_upper_bound(const M& m, bound_options opt = {}) {
  const real gamma = checked_bound_discount(m, opt, "QMDP");
  const std::size_t ns = m.num_states(), na = m.num_actions();
  q_bound out{ns, na, std::vector<real>(ns * na, 0.0), 0};
  std::vector<real> vmax(ns);
  detail::iterate_upper_bound(out, gamma, opt, [&](const std::vector<real>& q, std::vector<real>& next) {
    for (std::size_t s = 0; s < ns; ++s) vmax[s] = *std::max_element(&q[s * na], &q[s * na] + na);
    for (std::size_t s = 0; s < ns; ++s)
      for (std::size_t a = 0; a < na; ++a) {
        real x = m.reward(static_cast<state_index>(s), static_cast<action_index>(a));
        for (auto [s2, t] : m.transition(static_cast<state_index>(s), static_cast<action_index>(a)))
          x += gamma * t * vmax[s2];
        next[s * na + a] = x;
      }
  });
  return out;
}

/// The fast informed bound (Hauskrecht 2000):
/// Q(s, a) = R(s, a) + γ Σ_o max_a′ Σ_s′ T(s′|s,a) O(o|a,s′) Q(s′, a′); QMDP ≥ FIB ≥ V*.
/// Complexity: O(iterations · Σ_{s,a,s′} |O(·|a,s′)| · |A|). Throws when γ = 1.
template <Pomdp M>
[[nodiscard]] q_bound fib_upper_bound(const M& m, bound_options opt = {}) {
  const real gamma = checked_bound_discount(m, opt, "the fast informed bound");
  const std::size_t ns = m.num_states(), na = m.num_actions();
  // Start from QMDP: it lies above FIB's fixed point, which shortens the iteration.
  q_bound out = qmdp_upper_bound(m, opt);
  out.iterations = 0;
  fib_operator<M> fib(m);
  detail::iterate_upper_bound(out, gamma, opt, [&](const std::vector<real>& q, std::vector<real>& next) {
    for (std::size_t s = 0; s < ns; ++s)
      for (std::size_t a = 0; a < na; ++a)
        next[s * na + a] = fib(static_cast<state_index>(s), static_cast<action_index>(a), q, gamma);
  });
  return out;
}

}  // namespace dtplan
