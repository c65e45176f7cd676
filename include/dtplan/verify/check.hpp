#pragma once
/// \file
/// `check(dtmc, property, options)`: PCTL model checking of a DTMC, with a sound error bound.
///
/// This file is the semantics: the walk over the formula, three-valued connectives, refinement and
/// the reduction of each operator to an equation system. The numbers come from the engines in
/// verify/engine/ (fixpoint_system.hpp is what they take and return), picked by one switch (`solve`).
///
/// Method, for `P[ φ U ψ ]` (F and G reduce to it):
/// 1. prob0 / prob1 by backward search on Boost.Graph (precompute.hpp): states decided exactly;
/// 2. the remaining "maybe" states become x = A·x + b, its rows grouped into strongly connected
///    components (`boost::strong_components` on a `filtered_graph` of the chain) in topological order,
///    sinks first;
/// 3. an engine solves it: `solution_method::interval_iteration` (engine/interval_iteration.hpp: exact
///    on one-state components, so acyclic chains are solved exactly; interval iteration elsewhere) or
///    `solution_method::sparse_lu` (engine/sparse_lu.hpp: LU with a certified error bound). With
///    `storage_precision::float_precision`, interval iteration sweeps a float copy of the system, its
///    rounding folded into the bounds (engine/compact_interval_iteration.hpp).
///
/// Expected reward to reach ψ (`R[ F ψ ]`): infinite where P(F ψ) < 1; on the rest, x = r + A x, solved
/// as above (non-trivial components by sound value iteration, engine/sound_value_iteration.hpp).
/// Rewards must be non-negative. The per-state reward is the state reward plus the
/// expected transition reward, Σ_t P(s,t)·r(s,t) (as PRISM counts them).
/// Bounded operators (`X`, `U<=k`, `F<=k`, `G<=k`, `C<=k`, `I=k`): k matrix–vector products
/// (engine/bounded_steps.hpp), exact in floating point.
///
/// A nested `P~p` / `R~r` whose bound some state's interval cannot decide is a three-valued set: the
/// enclosing operator is then solved on the set proved true and on the set not proved false (every
/// operator is monotone in its operands: more target states, more probability and less reward), and
/// its interval spans both, so the undecided inner states reach the outer answer where they matter.
///
/// The answer is given for every state (with its bounds), and at the initial distribution.
/// Complexity: O(|S| + |T|) for the graph parts; O(|T|) per sweep.
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/check_result.hpp>
#include <dtplan/verify/detail/checker_common.hpp>
#include <dtplan/verify/dtmc_graph.hpp>
#include <dtplan/verify/engine/bounded_steps.hpp>
#include <dtplan/verify/engine/compact_interval_iteration.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>
#include <dtplan/verify/engine/interval_iteration.hpp>
#include <dtplan/verify/engine/sparse_lu.hpp>
#include <dtplan/verify/pctl.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/precompute.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace dtplan {
namespace detail {

template <class D>
class checker {
 public:
  using graph_type = std::conditional_t<segmented_graph<D>, D, dtmc_graph<D>>;

  checker(const D& dtmc, const verify_options& options)
      : dtmc_(dtmc), view_(dtmc), options_(options), n_(dtmc.num_states()), precision_(options.precision) {
    if (!(options.precision > 0.0)) throw error({.message = "the precision must be positive", .found = number_text(options.precision)});
    if (options.method == solution_method::sparse_lu && options.storage == storage_precision::float_precision)
      throw error({.message = "float storage is interval iteration's; sparse LU factorises the chain as read",
                   .found = "method sparse_lu with storage float",
                   .hint = "use storage_precision::double_precision with sparse_lu"});
  }

  check_result run(const pctl::property& property) {
    const auto start = std::chrono::steady_clock::now();
    check_result r;
    r.num_states = n_;
    const pctl::state_formula& f = *property.formula;
    r.is_query = property.is_query();
    interval_values v;
    state_set unknown(n_);
    if (r.is_query) {
      v = quantity(f);
    } else {
      truth t = satisfy3(f);
      r.satisfied = std::move(t.yes);
      unknown = std::move(t.unknown);
      v = indicator(r.satisfied);
    }
    r.values = midpoints(v);
    r.holds = true;
    for (auto [s, p] : dtmc_.initial_distribution())
      if (p > 0.0)
        add_initial_state(r, p, r.values[s], half_width(v.lo[s], v.hi[s]), !r.is_query && !r.satisfied.contains(s),
                          unknown.contains(s));
    r.undecided_states = undecided_;
    finish_result(r, std::move(v), precision_, status_, iterations_, start);
    return r;
  }

 private:
  // The chain itself when it is an adapter already (induced_dtmc), else a view of it.
  [[nodiscard]] const graph_type& graph() const {
    if constexpr (segmented_graph<D>) return dtmc_;
    else return view_;
  }
  static std::string number_text(real x) { return pctl::detail::number_text(x); }

  const reverse_dtmc& reverse() {
    if (!reverse_) reverse_ = make_reverse_dtmc(graph());
    return *reverse_;
  }
  void note(check_status s) { status_ = worse(status_, s); }

  // ---- state formulas ----
  /// Three-valued truth: `yes` as decided (by the midpoint where the bounds do not decide), and the
  /// states where that decision is not proved.
  struct truth {
    state_set yes, unknown;
  };
  /// A three-valued operand as the two sets that bracket it: proved true (`under`) and not proved false (`over`).
  struct operand {
    state_set under, over;
    bool exact = true;  ///< under == over: nothing undecided
  };
  operand operand_of(const pctl::state_formula& f) {
    truth t = satisfy3(f);
    const bool exact = t.unknown.none();
    state_set under = t.yes;
    under.subtract(t.unknown);
    return {std::move(under), std::move(t.yes) | t.unknown, exact};
  }
  /// The interval spanning both: the operator on the operands' lower and upper sets.
  static interval_values hull(interval_values a, const interval_values& b) {
    for (std::size_t s = 0; s < a.lo.size(); ++s) {
      a.lo[s] = std::min(a.lo[s], b.lo[s]);
      a.hi[s] = std::max(a.hi[s], b.hi[s]);
    }
    return a;
  }

  truth satisfy3(const pctl::state_formula& f) {
    using k = pctl::state_formula::kind;
    const state_set none(n_);
    switch (f.op) {
      case k::constant: return {state_set(n_, f.value), none};
      case k::label:
        if (!dtmc_.has_label(f.name)) {
          try {
            (void)dtmc_.label(f.name);
          } catch (const error& e) {
            throw error({.message = "unknown label \"" + f.name + "\"", .where = source_location{"property", 1, f.column},
                         .expected = e.expected(), .hint = "labels come from the .lab file or the model's predicates"});
          }
        }
        return {dtmc_.label(f.name), none};
      case k::negation: {
        truth a = satisfy3(*f.left);
        return {a.yes.complement(), std::move(a.unknown)};
      }
      case k::conjunction: return combine(satisfy3(*f.left), satisfy3(*f.right), false, false);
      case k::disjunction: return combine(satisfy3(*f.left), satisfy3(*f.right), true, false);
      case k::implication: return combine(satisfy3(*f.left), satisfy3(*f.right), true, true);
      case k::equivalence: {
        const truth a = satisfy3(*f.left), b = satisfy3(*f.right);
        return {(a.yes & b.yes) | (a.yes.complement() & b.yes.complement()), a.unknown | b.unknown};
      }
      case k::probability:
      case k::reward: {
        const std::size_t undecided_before = undecided_;  // nested formulas count once
        const interval_values v = refine(
            [&] {
              undecided_ = undecided_before;
              return quantity(f);
            },
            [&](const interval_values& x) { return straddles(x, f); }, precision_, options_.min_precision);
        decision d = decide(v, f);
        undecided_ += d.undecided;
        return {std::move(d.yes), std::move(d.unknown)};
      }
    }
    return {none, none};
  }
  /// a ∧ b (or a ∨ b; with `negate_left`, ¬a ∨ b) in three values: a state is proved when the
  /// decided operands already fix the result.
  truth combine(truth a, const truth& b, bool disjunction, bool negate_left) {
    if (negate_left) a.yes = a.yes.complement();
    const state_set a_true = state_set(a.yes).subtract(a.unknown), b_true = state_set(b.yes).subtract(b.unknown);
    const state_set a_false = a.yes.complement().subtract(a.unknown), b_false = b.yes.complement().subtract(b.unknown);
    truth out;
    state_set proved;
    if (disjunction) {
      out.yes = a.yes | b.yes;
      proved = a_true | b_true | (a_false & b_false);
    } else {
      out.yes = a.yes & b.yes;
      proved = a_false | b_false | (a_true & b_true);
    }
    out.unknown = proved.complement();
    return out;
  }

  // ---- quantities ----
  interval_values quantity(const pctl::state_formula& f) {
    using k = pctl::state_formula::kind;
    if (f.op == k::probability) return probability(f.path);
    if (f.op == k::reward) return reward(f);
    throw located(f, "expected a P or R operator");
  }

  interval_values probability(const pctl::path_formula& p) {
    using k = pctl::path_formula::kind;
    switch (p.op) {
      case k::next: {
        const operand target = operand_of(*p.right);
        interval_values v = next(target.under);
        return target.exact ? v : hull(std::move(v), next(target.over));
      }
      case k::until: {
        const operand phi = operand_of(*p.left), psi = operand_of(*p.right);
        auto solve = [&](const state_set& f, const state_set& g) {
          return p.bound ? bounded_until(f, g, *p.bound) : until(f, g);
        };
        interval_values v = solve(phi.under, psi.under);
        return phi.exact && psi.exact ? v : hull(std::move(v), solve(phi.over, psi.over));
      }
      case k::globally: {
        // P(G φ) = 1 − P(true U ¬φ).
        const operand phi = operand_of(*p.right);
        auto solve = [&](const state_set& f) {
          const state_set bad = f.complement();
          const state_set all(n_, true);
          interval_values v = p.bound ? bounded_until(all, bad, *p.bound) : until(all, bad);
          for (std::size_t s = 0; s < n_; ++s) {
            const real lo = 1.0 - v.hi[s], hi = 1.0 - v.lo[s];
            v.lo[s] = lo;
            v.hi[s] = hi;
          }
          return v;
        };
        interval_values v = solve(phi.under);
        return phi.exact ? v : hull(std::move(v), solve(phi.over));
      }
    }
    return {};
  }

  /// P(X target) per state: one product, exact.
  interval_values next(const state_set& target) {
    std::vector<real> x(n_, 0.0);
    target.for_each([&](std::size_t s) { x[s] = 1.0; });
    return steps(whole_chain(std::vector<real>(n_, 0.0)), std::move(x), {.steps = 1, .clamp_to_one = true});
  }

  interval_values bounded_until(const state_set& phi, const state_set& psi, std::uint64_t k) {
    // A few steps: iterate on the whole chain (ψ rows fixed at 1, rows outside φ at 0) in place of the
    // maybe states (prob0 would cost more than the steps themselves).
    if (k <= 32) {
      std::vector<real> b(n_, 0.0);
      psi.for_each([&](std::size_t s) { b[s] = 1.0; });
      state_set rows = phi;
      rows.subtract(psi);
      std::vector<real> x = b;
      return steps(whole_chain(std::move(b), &rows), std::move(x), {.steps = k, .clamp_to_one = true});
    }
    const state_set no = prob0(reverse(), phi, psi);
    interval_values v = indicator(psi);
    state_set maybe = no.complement();
    maybe.subtract(psi);
    const std::vector<state_index> order = maybe.members();
    if (!order.empty() && k > 0) {
      const engine::fixpoint_system m = make_fixpoint_system(order, {0, order.size()}, &psi);
      std::vector<real> x(order.size(), 0.0);
      iterations_ += engine::repeated_multiply(m, x, {.steps = k, .stop_at_fixed_point = true});
      for (std::size_t i = 0; i < order.size(); ++i) v.lo[order[i]] = v.hi[order[i]] = std::min(x[i], real{1});
    }
    return v;
  }

  interval_values until(const state_set& phi, const state_set& psi) {
    const reverse_dtmc& rev = reverse();
    const state_set no = prob0(rev, phi, psi);
    const state_set yes = prob1(rev, phi, psi, no);
    interval_values v = indicator(yes);
    state_set maybe = no.complement();
    maybe.subtract(yes);
    if (maybe.none()) return v;
    return solve_maybe(maybe, &yes, nullptr, engine::quantity_kind::probability, std::move(v));
  }

  // ---- equation systems and the engines ----
  /// The rows of `order` (chain states), columns into `order`, b(s) = `constant[s]` (when given) plus
  /// Σ_{t ∈ one} P(s,t); `components` are the row ranges (engine/fixpoint_system.hpp).
  engine::fixpoint_system make_fixpoint_system(std::vector<state_index> order, std::vector<std::size_t> components,
                                               const state_set* one, const std::vector<real>* constant = nullptr) {
    engine::fixpoint_system m;
    m.global = std::move(order);
    m.components = std::move(components);
    constexpr state_index outside = std::numeric_limits<state_index>::max();
    std::vector<state_index> local(n_, outside);
    for (std::size_t i = 0; i < m.size(); ++i) local[m.global[i]] = static_cast<state_index>(i);
    m.b.assign(m.size(), 0.0);
    m.offsets.reserve(m.size() + 1);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const state_index s = m.global[i];
      real b = constant ? (*constant)[s] : 0.0;
      for_each_successor(graph(), s, [&](state_index t, real q) {
        if (local[t] != outside) {
          m.columns.push_back(local[t]);
          m.values.push_back(q);
        } else if (one && one->contains(t)) {
          b += q;
        }
      });
      m.b[i] = b;
      m.offsets.push_back(m.columns.size());
    }
    return m;
  }

  /// Every state a row, in the chain's numbering: the matrix itself for the bounded operators (its rows
  /// outside `rows`, when given, are constants b).
  engine::fixpoint_system whole_chain(std::vector<real> b, const state_set* rows = nullptr) {
    engine::fixpoint_system m;
    m.global.resize(n_);
    std::iota(m.global.begin(), m.global.end(), state_index{0});
    m.components = {0, n_};
    m.b = std::move(b);
    m.offsets.reserve(n_ + 1);
    for (state_index s = 0; s < n_; ++s) {
      if (!rows || rows->contains(s))
        for_each_successor(graph(), s, [&](state_index t, real q) {
          m.columns.push_back(t);
          m.values.push_back(q);
        });
      m.offsets.push_back(m.columns.size());
    }
    return m;
  }

  /// `repeated_multiply` from `x`: exact intervals.
  interval_values steps(const engine::fixpoint_system& m, std::vector<real> x, const engine::step_settings& settings) {
    iterations_ += engine::repeated_multiply(m, x, settings);
    return {x, x};
  }

  /// The one place an engine is chosen.
  engine::interval_solution solve(const engine::fixpoint_system& m, engine::quantity_kind kind) {
    const engine::engine_settings settings{precision_, options_.max_iterations, kind};
    engine::interval_solution x;
    switch (options_.method) {
      case solution_method::sparse_lu: x = engine::sparse_lu(m, settings); break;
      case solution_method::interval_iteration:
        x = options_.storage == storage_precision::float_precision ? engine::compact_interval_iteration(m, settings)
                                                                   : engine::interval_iteration(m, settings);
        break;
    }
    note(x.status);
    iterations_ += x.iterations;
    return x;
  }

  /// The maybe states' system (b from `one` and `constant`), solved, scattered into `v`.
  interval_values solve_maybe(const state_set& maybe, const state_set* one, const std::vector<real>* constant,
                              engine::quantity_kind kind, interval_values v) {
    // LU ignores the component order: it is not computed for it.
    auto [order, bounds] = options_.method == solution_method::sparse_lu
                               ? std::pair{maybe.members(), std::vector<std::size_t>{0, maybe.count()}}
                               : topological_components(graph(), maybe);
    const engine::fixpoint_system m = make_fixpoint_system(std::move(order), std::move(bounds), one, constant);
    const engine::interval_solution x = solve(m, kind);
    const bool probabilities = kind == engine::quantity_kind::probability;
    for (std::size_t i = 0; i < m.size(); ++i) {
      v.lo[m.global[i]] = probabilities ? std::clamp(x.lo[i], real{0}, real{1}) : x.lo[i];
      v.hi[m.global[i]] = probabilities ? std::clamp(x.hi[i], real{0}, real{1}) : x.hi[i];
    }
    return v;
  }

  // ---- rewards ----
  struct resolved_rewards {
    std::span<const real> state;
    std::span<const real> transition;
  };
  resolved_rewards find_rewards(const pctl::state_formula& f) {
    if (!options_.rewards.empty()) {
      const reward_structure& chosen = chosen_reward_structure(options_.rewards, f);
      return {chosen.state_rewards, chosen.transition_rewards};
    }
    resolved_rewards r{dtmc_.state_rewards(), {}};
    if constexpr (requires { dtmc_.transition_rewards(); }) r.transition = dtmc_.transition_rewards();
    if (r.state.empty() && r.transition.empty())
      throw located(f, "the chain has no rewards", "", "give a reward structure (--srew / --trew, or verify_options::rewards)");
    return r;
  }

  /// r(s) = state reward + Σ_t P(s,t)·r(s,t).
  std::vector<real> per_state_rewards(const pctl::state_formula& f, bool state_only) {
    const resolved_rewards rw = find_rewards(f);
    std::vector<real> r(n_, 0.0);
    if (!rw.state.empty()) {
      if (rw.state.size() != n_)
        throw located(f, "the state rewards do not fit the chain", std::to_string(n_) + " values");
      std::copy(rw.state.begin(), rw.state.end(), r.begin());
    }
    if (!rw.transition.empty() && !state_only) {
      if constexpr (TabularDtmc<D>) {
        const auto offsets = dtmc_.row_offsets();
        const auto probabilities = dtmc_.probabilities();
        if (rw.transition.size() != probabilities.size())
          throw located(f, "the transition rewards do not fit the chain", std::to_string(probabilities.size()) + " values");
        for (std::size_t s = 0; s < n_; ++s)
          for (std::size_t e = offsets[s]; e < offsets[s + 1]; ++e) r[s] += probabilities[e] * rw.transition[e];
      } else {
        throw located(f, "transition rewards need an explicit (tabular) chain");
      }
    }
    for (std::size_t s = 0; s < n_; ++s)
      if (!std::isfinite(r[s]))
        throw located(f, "the reward of state " + std::to_string(s) + " is not finite");
    return r;
  }

  interval_values reward(const pctl::state_formula& f) {
    using k = pctl::reward_formula::kind;
    switch (f.reward.op) {
      case k::cumulative:
        return steps(whole_chain(per_state_rewards(f, false)), std::vector<real>(n_, 0.0), {.steps = f.reward.steps});
      case k::instantaneous:
        return steps(whole_chain(std::vector<real>(n_, 0.0)), per_state_rewards(f, true), {.steps = f.reward.steps});
      case k::reachability: break;
    }
    const std::vector<real> r = per_state_rewards(f, false);
    for (std::size_t s = 0; s < n_; ++s)
      if (r[s] < 0.0)
        throw located(f, "negative reward in state " + std::to_string(s), "non-negative rewards",
                      "expected rewards to reach a target are checked for non-negative rewards only");
    const operand target = operand_of(*f.reward.target);
    interval_values v = reach_reward(r, target.under);
    return target.exact ? v : hull(std::move(v), reach_reward(r, target.over));
  }

  /// Expected reward to reach `psi` (non-negative rewards `r`): infinite where P(F psi) < 1.
  interval_values reach_reward(const std::vector<real>& r, const state_set& psi) {
    const state_set all(n_, true);
    const reverse_dtmc& rev = reverse();
    const state_set no = prob0(rev, all, psi);
    const state_set sure = prob1(rev, all, psi, no);
    interval_values v = unreached_reward(sure);
    state_set maybe = sure;
    maybe.subtract(psi);
    if (maybe.none()) return v;
    return solve_maybe(maybe, nullptr, &r, engine::quantity_kind::reward, std::move(v));
  }

  const D& dtmc_;
  dtmc_graph<D> view_;
  const verify_options& options_;
  std::size_t n_;
  std::optional<reverse_dtmc> reverse_;
  check_status status_ = check_status::exact;
  std::size_t iterations_ = 0;
  std::size_t undecided_ = 0;
  real precision_;  ///< options_.precision, tightened by refinement
};

}  // namespace detail

/// Checks a parsed property on a chain. Throws `dtplan::error` (with the property's
/// column) for unknown labels or reward structures.
template <Dtmc D>
[[nodiscard]] check_result check(const D& dtmc, const pctl::property& property, const verify_options& options = {}) {
  if (!property.formula) throw error("empty property");
  return detail::checker<D>(dtmc, options).run(property);
}

/// Parses and checks a property in PRISM syntax.
template <Dtmc D>
[[nodiscard]] check_result check(const D& dtmc, std::string_view property, const verify_options& options = {}) {
  return check(dtmc, pctl::parse(property), options);
}

}  // namespace dtplan
