#pragma once
/// \file
/// `check(dtmc, property, options)`: PCTL model checking of a DTMC, with a sound error bound.
///
/// Method, for `P[ φ U ψ ]` (F and G reduce to it):
/// 1. prob0 / prob1 by backward search on Boost.Graph (precompute.hpp): states decided exactly;
/// 2. the remaining "maybe" states split into strongly connected components
///    (`boost::strong_components` on a `filtered_graph` of the chain), solved in
///    topological order, sinks first: a component of one state is solved exactly
///    (a division when it has a self-loop), so acyclic chains are solved exactly;
/// 3. a larger component by interval iteration (Gauss–Seidel sweeps of a lower
///    vector from 0 and an upper vector from 1, both sound), stopped when the upper
///    and lower values differ by at most 2·precision at every state: the midpoint is
///    then within `precision` of the exact value (not a relative-change heuristic);
/// 4. or, with `solution_method::sparse_lu`, Eigen's SparseLU on all maybe states,
///    followed by a certificate: with z = (I − A)⁻¹·1, the vectors x ± δz are checked
///    to be an upper and a lower fixed-point bound (F(u) ≤ u, F(l) ≥ l), which proves
///    the reported error bound δ·z.
///
/// Expected reward to reach ψ (`R[ F ψ ]`): infinite where P(F ψ) < 1; on the rest,
/// x = r + A x solved per component as above, non-trivial components by sound value
/// iteration (Quatmann & Katoen 2018: x_k, y_k = Aᵏ1 and the bounds
/// x_k + y_k·min x_k/(1−y_k) ≤ x* ≤ x_k + y_k·max x_k/(1−y_k)), which needs no a-priori upper bound.
/// Rewards must be non-negative. The per-state reward is the state reward plus the
/// expected transition reward, Σ_t P(s,t)·r(s,t) (as PRISM counts them).
/// Bounded operators (`U<=k`, `F<=k`, `G<=k`, `C<=k`, `I=k`): k matrix–vector products, exact in floating point.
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
#include <dtplan/verify/dtmc_graph.hpp>
#include <dtplan/verify/pctl.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/precompute.hpp>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <boost/graph/filtered_graph.hpp>
#include <boost/graph/strong_components.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace dtplan {

/// How the unbounded operators are solved.
enum class solution_method {
  interval_iteration,  ///< topological, exact on trivial components, sound iteration elsewhere (default)
  sparse_lu,           ///< Eigen SparseLU on the maybe states, with a certified error bound (small models)
};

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
  /// A bound p of `P~p` / `R~r` inside a state's [lower, upper] (undecided): the quantity is solved
  /// again with the precision divided by 1000, down to `min_precision`; states still undecided then
  /// are reported (`check_result::undecided`). Set equal to `precision` to turn refinement off.
  real min_precision = 1e-15;
  /// Reward structures for `R{"name"}` / `R{i}` / `R` (the first). Empty: the chain's own state rewards
  /// (and its transition rewards when it has them), whatever the name.
  std::span<const reward_structure> rewards = {};
};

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

namespace detail {

struct interval_values {
  std::vector<real> lo, hi;
};

/// A chain's transitions restricted to a subset, renumbered: the rows the numerical loops stream.
struct local_matrix {
  std::vector<state_index> global;  ///< local → global index
  std::vector<std::size_t> offsets{0};
  std::vector<state_index> columns;  ///< local columns
  std::vector<real> values;
  std::vector<real> b;               ///< constant part of each row
};

template <class D>
class checker {
 public:
  using graph_type = std::conditional_t<segmented_graph<D>, D, dtmc_graph<D>>;

  checker(const D& dtmc, const verify_options& options)
      : dtmc_(dtmc), view_(dtmc), options_(options), n_(dtmc.num_states()), precision_(options.precision) {
    if (!(options.precision > 0.0)) throw error({.message = "the precision must be positive", .found = number_text(options.precision)});
  }

  check_result run(const pctl::property& property) {
    const auto start = std::chrono::steady_clock::now();
    check_result r;
    r.num_states = n_;
    const pctl::state_formula& f = *property.formula;
    r.is_query = property.is_query();
    interval_values v;
    if (r.is_query) {
      v = quantity(f);
    } else {
      truth t = satisfy3(f);
      r.satisfied = std::move(t.yes);
      for (auto [s, p] : dtmc_.initial_distribution())
        if (p > 0.0 && t.unknown.contains(s)) r.undecided = true;
      v.lo.resize(n_);
      for (std::size_t s = 0; s < n_; ++s) v.lo[s] = r.satisfied.contains(s) ? 1.0 : 0.0;
      v.hi = v.lo;
    }
    r.values.resize(n_);
    for (std::size_t s = 0; s < n_; ++s) r.values[s] = midpoint(v.lo[s], v.hi[s]);
    r.holds = true;
    for (auto [s, p] : dtmc_.initial_distribution()) {
      if (!(p > 0.0)) continue;
      r.value += p * r.values[s];
      r.error_bound += p * half_width(v.lo[s], v.hi[s]);
      if (!r.is_query && !r.satisfied.contains(s)) r.holds = false;
    }
    if (std::isinf(r.value) && std::isfinite(r.error_bound)) r.error_bound = 0.0;
    r.lower = std::move(v.lo);
    r.upper = std::move(v.hi);
    r.undecided_states = undecided_;
    r.precision = precision_;
    r.status = status_;
    r.iterations = iterations_;
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }

 private:
  // The chain itself when it is an adapter already (induced_dtmc), else a view of it.
  [[nodiscard]] const graph_type& graph() const {
    if constexpr (segmented_graph<D>) return dtmc_;
    else return view_;
  }
  static std::string number_text(real x) { return pctl::detail::number_text(x); }
  static real midpoint(real lo, real hi) { return lo == hi ? lo : lo + (hi - lo) / 2; }
  static real half_width(real lo, real hi) {
    if (std::isinf(lo) && std::isinf(hi)) return 0.0;
    return (hi - lo) / 2;
  }
  static error located(const pctl::state_formula& f, std::string message, std::string expected = "",
                       std::string hint = "") {
    return error({.message = std::move(message), .where = {"property", 1, f.column}, .expected = std::move(expected),
                  .hint = std::move(hint)});
  }

  const reverse_dtmc& reverse() {
    if (!reverse_) reverse_ = make_reverse_dtmc(graph());
    return *reverse_;
  }
  void note(check_status s) {
    if (static_cast<int>(s) > static_cast<int>(status_)) status_ = s;
  }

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
            throw error({.message = "unknown label \"" + f.name + "\"", .where = {"property", 1, f.column},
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
        // Refine while some state's bounds straddle the bound and the precision may still shrink.
        interval_values v;
        const std::size_t undecided_before = undecided_;  // nested formulas count once
        for (;;) {
          undecided_ = undecided_before;
          v = quantity(f);
          bool straddles = false;
          for (std::size_t s = 0; s < n_ && !straddles; ++s)
            straddles = pctl::satisfies(v.lo[s], f.cmp, f.bound) != pctl::satisfies(v.hi[s], f.cmp, f.bound);
          if (!straddles || precision_ <= options_.min_precision) break;
          precision_ = std::max(precision_ / 1000, options_.min_precision);
        }
        truth out{state_set(n_), state_set(n_)};
        for (std::size_t s = 0; s < n_; ++s) {
          const bool lo_holds = pctl::satisfies(v.lo[s], f.cmp, f.bound), hi_holds = pctl::satisfies(v.hi[s], f.cmp, f.bound);
          bool holds = lo_holds;
          if (lo_holds != hi_holds) {
            ++undecided_;
            out.unknown.insert(s);
            holds = pctl::satisfies(midpoint(v.lo[s], v.hi[s]), f.cmp, f.bound);
          }
          if (holds) out.yes.insert(s);
        }
        return out;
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

  /// P(X target) per state: exact.
  interval_values next(const state_set& target) {
    interval_values v;
    v.lo.assign(n_, 0.0);
    for (state_index s = 0; s < n_; ++s) {
      real sum = 0.0;
      for_each_successor(graph(), s, [&](state_index t, real q) {
        if (target.contains(t)) sum += q;
      });
      v.lo[s] = std::min(sum, real{1});
    }
    v.hi = v.lo;
    ++iterations_;
    return v;
  }

  /// Builds the rows of `subset` in `order` (global indices), with columns into the subset,
  /// b(s) = Σ_{t ∈ one} P(s,t) plus `constant[s]` when given.
  local_matrix restrict(const std::vector<state_index>& order, const state_set* one,
                        const std::vector<real>* constant = nullptr) {
    local_matrix m;
    m.global = order;
    std::vector<state_index> local(n_, std::numeric_limits<state_index>::max());
    for (std::size_t i = 0; i < order.size(); ++i) local[order[i]] = static_cast<state_index>(i);
    m.b.assign(order.size(), 0.0);
    m.offsets.reserve(order.size() + 1);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const state_index s = order[i];
      real b = constant ? (*constant)[s] : 0.0;
      for_each_successor(graph(), s, [&](state_index t, real q) {
        if (local[t] != std::numeric_limits<state_index>::max()) {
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

  interval_values bounded_until(const state_set& phi, const state_set& psi, std::uint64_t k) {
    // A few steps: iterate on the whole chain in place of the rows (the precomputation and the
    // restricted copy would cost more than the steps themselves).
    if (k <= 32) {
      std::vector<real> x(n_, 0.0), y(n_, 0.0);
      psi.for_each([&](std::size_t s) { x[s] = 1.0; });
      for (std::uint64_t step = 0; step < k; ++step) {
        for (state_index s = 0; s < n_; ++s) {
          if (psi.contains(s)) {
            y[s] = 1.0;
          } else if (!phi.contains(s)) {
            y[s] = 0.0;
          } else {
            real sum = 0.0;
            for_each_successor(graph(), s, [&](state_index t, real q) { sum += q * x[t]; });
            y[s] = std::min(sum, real{1});
          }
        }
        x.swap(y);
        ++iterations_;
      }
      return {x, x};
    }
    const state_set no = prob0(reverse(), phi, psi);
    interval_values v;
    v.lo.assign(n_, 0.0);
    psi.for_each([&](std::size_t s) { v.lo[s] = 1.0; });
    state_set maybe = no.complement();
    maybe.subtract(psi);
    const std::vector<state_index> order = maybe.members();
    if (!order.empty() && k > 0) {
      const local_matrix m = restrict(order, &psi);
      std::vector<real> x(order.size(), 0.0), y(order.size());
      for (std::uint64_t step = 0; step < k; ++step) {
        for (std::size_t i = 0; i < order.size(); ++i) {
          real sum = m.b[i];
          for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) sum += m.values[e] * x[m.columns[e]];
          y[i] = sum;
        }
        x.swap(y);
        ++iterations_;
        if (x == y) break;  // a fixed point: more steps change nothing (exact comparison on purpose)
      }
      for (std::size_t i = 0; i < order.size(); ++i) v.lo[order[i]] = std::min(x[i], real{1});
    }
    v.hi = v.lo;
    return v;
  }

  /// The maybe states in topological order of their components, sinks first, and the component boundaries.
  std::pair<std::vector<state_index>, std::vector<std::size_t>> components(const state_set& maybe) {
    std::vector<std::size_t> component(n_, 0);
    boost::filtered_graph<graph_type, boost::keep_all, in_state_set> view(graph(), boost::keep_all{},
                                                                          in_state_set{&maybe});
    const std::size_t count = boost::strong_components(
        view, boost::make_iterator_property_map(component.begin(), boost::typed_identity_property_map<state_index>()),
        boost::vertex_index_map(boost::typed_identity_property_map<state_index>()));
    // Boost numbers components in the order Tarjan's algorithm closes them: every
    // edge between two components goes from a higher number to a lower one.
    std::vector<std::size_t> start(count + 1, 0);
    maybe.for_each([&](std::size_t s) { ++start[component[s] + 1]; });
    for (std::size_t c = 0; c < count; ++c) start[c + 1] += start[c];
    std::vector<state_index> order(start[count]);
    std::vector<std::size_t> cursor(start.begin(), start.end() - 1);
    maybe.for_each([&](std::size_t s) { order[cursor[component[s]]++] = static_cast<state_index>(s); });
    // Components that hold no maybe state (filtered out) are empty ranges; drop them.
    std::vector<std::size_t> bounds{0};
    for (std::size_t c = 0; c < count; ++c)
      if (start[c + 1] > start[c]) bounds.push_back(start[c + 1]);
    return {std::move(order), std::move(bounds)};
  }

  interval_values until(const state_set& phi, const state_set& psi) {
    const reverse_dtmc& rev = reverse();
    const state_set no = prob0(rev, phi, psi);
    const state_set yes = prob1(rev, phi, psi, no);
    interval_values v;
    v.lo.assign(n_, 0.0);
    yes.for_each([&](std::size_t s) { v.lo[s] = 1.0; });
    v.hi = v.lo;
    state_set maybe = no.complement();
    maybe.subtract(yes);
    if (maybe.none()) return v;
    if (options_.method == solution_method::sparse_lu) {
      const local_matrix m = restrict(maybe.members(), &yes);
      solve_lu(m, v, true);
      return v;
    }
    auto [order, bounds] = components(maybe);
    const local_matrix m = restrict(order, &yes);
    std::vector<real> lo(order.size(), 0.0), hi(order.size(), 1.0);
    for (std::size_t c = 0; c + 1 < bounds.size(); ++c) solve_probability_component(m, bounds[c], bounds[c + 1], lo, hi);
    for (std::size_t i = 0; i < order.size(); ++i) {
      v.lo[order[i]] = std::clamp(lo[i], real{0}, real{1});
      v.hi[order[i]] = std::clamp(hi[i], real{0}, real{1});
    }
    return v;
  }

  // Exact solve of a one-state component; true when it was one.
  static bool solve_trivial(const local_matrix& m, std::size_t i, std::vector<real>& lo, std::vector<real>& hi) {
    real self = 0.0, sum_lo = m.b[i], sum_hi = m.b[i];
    for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) {
      const state_index j = m.columns[e];
      if (j == i) {
        self += m.values[e];
      } else {
        sum_lo += m.values[e] * lo[j];
        sum_hi += m.values[e] * hi[j];
      }
    }
    if (self == 0.0) {
      lo[i] = sum_lo;
      hi[i] = sum_hi;
    } else {
      lo[i] = sum_lo / (1.0 - self);
      hi[i] = sum_hi / (1.0 - self);
    }
    return true;
  }

  void solve_probability_component(const local_matrix& m, std::size_t first, std::size_t last, std::vector<real>& lo,
                                   std::vector<real>& hi) {
    if (last - first == 1) {
      solve_trivial(m, first, lo, hi);
      return;
    }
    note(check_status::converged);
    for (std::size_t i = first; i < last; ++i) lo[i] = 0.0, hi[i] = 1.0;
    const real target = 2 * precision_;
    for (std::size_t it = 0;; ++it) {
      if (it >= options_.max_iterations) {
        note(check_status::iteration_limit);
        return;
      }
      real width = 0.0;
      bool moved = false;
      for (std::size_t i = first; i < last; ++i) {
        real l = m.b[i], h = m.b[i];
        for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) {
          l += m.values[e] * lo[m.columns[e]];
          h += m.values[e] * hi[m.columns[e]];
        }
        // Gauss–Seidel in place; both sequences stay sound bounds (monotone operator, sound start).
        if (l > lo[i]) lo[i] = l, moved = true;
        if (h < hi[i]) hi[i] = h, moved = true;
        width = std::max(width, hi[i] - lo[i]);
      }
      ++iterations_;
      if (width <= target) return;
      // Both sequences stuck in floating point (a precision near rounding): more sweeps change nothing.
      if (!moved) {
        note(check_status::iteration_limit);
        return;
      }
    }
  }

  // ---- rewards ----
  struct resolved_rewards {
    std::span<const real> state;
    std::span<const real> transition;
  };
  resolved_rewards find_rewards(const pctl::state_formula& f) {
    if (!options_.rewards.empty()) {
      const reward_structure* chosen = nullptr;
      if (!f.name.empty()) {
        for (const auto& r : options_.rewards)
          if (r.name == f.name) chosen = &r;
        if (!chosen) {
          std::string known;
          for (const auto& r : options_.rewards) known += (known.empty() ? "\"" : ", \"") + r.name + "\"";
          throw located(f, "unknown reward structure \"" + f.name + "\"", "one of " + known);
        }
      } else if (f.reward_index) {
        if (*f.reward_index > options_.rewards.size())
          throw located(f, "reward structure index out of range",
                        "an index from 1 to " + std::to_string(options_.rewards.size()));
        chosen = &options_.rewards[*f.reward_index - 1];
      } else {
        chosen = &options_.rewards.front();
      }
      return {chosen->state_rewards, chosen->transition_rewards};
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
      case k::cumulative: {
        const std::vector<real> r = per_state_rewards(f, false);
        std::vector<real> x(n_, 0.0), y(n_);
        for (std::uint64_t step = 0; step < f.reward.steps; ++step) {
          for (state_index s = 0; s < n_; ++s) {
            real sum = r[s];
            for_each_successor(graph(), s, [&](state_index t, real q) { sum += q * x[t]; });
            y[s] = sum;
          }
          x.swap(y);
          ++iterations_;
        }
        return {x, x};
      }
      case k::instantaneous: {
        std::vector<real> x = per_state_rewards(f, true), y(n_);
        for (std::uint64_t step = 0; step < f.reward.steps; ++step) {
          for (state_index s = 0; s < n_; ++s) {
            real sum = 0.0;
            for_each_successor(graph(), s, [&](state_index t, real q) { sum += q * x[t]; });
            y[s] = sum;
          }
          x.swap(y);
          ++iterations_;
        }
        return {x, x};
      }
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
    interval_values v;
    v.lo.assign(n_, std::numeric_limits<real>::infinity());
    sure.for_each([&](std::size_t s) { v.lo[s] = 0.0; });
    v.hi = v.lo;
    state_set maybe = sure;
    maybe.subtract(psi);
    if (maybe.none()) return v;
    if (options_.method == solution_method::sparse_lu) {
      const local_matrix m = restrict(maybe.members(), nullptr, &r);
      solve_lu(m, v, false);
      return v;
    }
    auto [order, bounds] = components(maybe);
    const local_matrix m = restrict(order, nullptr, &r);
    std::vector<real> lo(order.size(), 0.0), hi(order.size(), 0.0);
    for (std::size_t c = 0; c + 1 < bounds.size(); ++c) solve_reward_component(m, bounds[c], bounds[c + 1], lo, hi);
    for (std::size_t i = 0; i < order.size(); ++i) {
      v.lo[order[i]] = lo[i];
      v.hi[order[i]] = hi[i];
    }
    return v;
  }

  // Sound value iteration on one component (Jacobi form, as the bounds require).
  void solve_reward_component(const local_matrix& m, std::size_t first, std::size_t last, std::vector<real>& lo,
                              std::vector<real>& hi) {
    if (last - first == 1) {
      solve_trivial(m, first, lo, hi);
      return;
    }
    note(check_status::converged);
    const std::size_t size = last - first;
    std::vector<real> b_lo(size), b_hi(size);
    for (std::size_t i = first; i < last; ++i) {
      real l = m.b[i], h = m.b[i];
      for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) {
        const std::size_t j = m.columns[e];
        if (j < first || j >= last) l += m.values[e] * lo[j], h += m.values[e] * hi[j];
      }
      b_lo[i - first] = l;
      b_hi[i - first] = h;
    }
    std::vector<real> x_lo(size, 0.0), x_hi(size, 0.0), y(size, 1.0), n_lo(size), n_hi(size), n_y(size);
    const real target = 2 * precision_;
    for (std::size_t it = 0;; ++it) {
      if (it >= options_.max_iterations) {
        note(check_status::iteration_limit);
        for (std::size_t i = 0; i < size; ++i) {
          lo[first + i] = x_lo[i];  // x_k is a lower bound for non-negative rewards
          hi[first + i] = std::numeric_limits<real>::infinity();
        }
        return;
      }
      for (std::size_t i = 0; i < size; ++i) {
        real l = b_lo[i], h = b_hi[i], stay = 0.0;
        const std::size_t row = first + i;
        for (std::size_t e = m.offsets[row]; e < m.offsets[row + 1]; ++e) {
          const std::size_t j = m.columns[e];
          if (j < first || j >= last) continue;
          l += m.values[e] * x_lo[j - first];
          h += m.values[e] * x_hi[j - first];
          stay += m.values[e] * y[j - first];
        }
        n_lo[i] = l, n_hi[i] = h, n_y[i] = stay;
      }
      x_lo.swap(n_lo), x_hi.swap(n_hi), y.swap(n_y);
      ++iterations_;
      real min_ratio = std::numeric_limits<real>::infinity(), max_ratio = 0.0;
      bool bounded = true;
      for (std::size_t i = 0; i < size; ++i) {
        if (!(y[i] < 1.0)) {
          bounded = false;
          break;
        }
        min_ratio = std::min(min_ratio, x_lo[i] / (1.0 - y[i]));
        max_ratio = std::max(max_ratio, x_hi[i] / (1.0 - y[i]));
      }
      if (!bounded) continue;
      real width = 0.0;
      for (std::size_t i = 0; i < size; ++i)
        width = std::max(width, (x_hi[i] + y[i] * max_ratio) - (x_lo[i] + y[i] * min_ratio));
      // Stuck in floating point (a precision near rounding): the bounds are as tight as they get.
      const bool stuck = x_lo == n_lo && x_hi == n_hi && y == n_y;
      if (width <= target || stuck) {
        if (stuck) note(check_status::iteration_limit);
        for (std::size_t i = 0; i < size; ++i) {
          lo[first + i] = x_lo[i] + y[i] * min_ratio;
          hi[first + i] = x_hi[i] + y[i] * max_ratio;
        }
        return;
      }
    }
  }

  // ---- exact option ----
  void solve_lu(const local_matrix& m, interval_values& v, bool probabilities) {
    note(check_status::converged);
    const auto size = static_cast<Eigen::Index>(m.global.size());
    std::vector<Eigen::Triplet<real>> triplets;
    triplets.reserve(m.values.size() + m.global.size());
    for (Eigen::Index i = 0; i < size; ++i) {
      triplets.emplace_back(i, i, 1.0);
      for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e)
        triplets.emplace_back(i, static_cast<Eigen::Index>(m.columns[e]), -m.values[e]);
    }
    Eigen::SparseMatrix<real> a(size, size);
    a.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SparseLU<Eigen::SparseMatrix<real>> lu;
    lu.compute(a);
    if (lu.info() != Eigen::Success) throw error("sparse LU failed: the equation system is singular");
    const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(m.b.data(), size);
    const Eigen::VectorXd x = lu.solve(b);
    const Eigen::VectorXd z = lu.solve(Eigen::VectorXd::Ones(size));  // expected steps inside the maybe states
    ++iterations_;
    // Certificate: with F(y) = b + A y, F(x + δz) ≤ x + δz and F(x − δz) ≥ x − δz prove x* ∈ [x − δz, x + δz].
    auto apply = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd out(size);
      for (Eigen::Index i = 0; i < size; ++i) {
        real sum = m.b[i];
        for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) sum += m.values[e] * y[m.columns[e]];
        out[i] = sum;
      }
      return out;
    };
    const Eigen::VectorXd residual = apply(x) - x;
    real delta = residual.cwiseAbs().maxCoeff() + std::numeric_limits<real>::min();
    bool proved = false;
    for (int attempt = 0; attempt < 40 && !proved; ++attempt, delta *= 4) {
      if ((z.array() <= 0).any()) break;
      const Eigen::VectorXd up = x + delta * z, down = x - delta * z;
      proved = ((apply(up) - up).array() <= 0).all() && ((apply(down) - down).array() >= 0).all();
      if (proved) {
        for (Eigen::Index i = 0; i < size; ++i) {
          const state_index s = m.global[static_cast<std::size_t>(i)];
          v.lo[s] = probabilities ? std::clamp(down[i], 0.0, 1.0) : std::max(down[i], 0.0);
          v.hi[s] = probabilities ? std::clamp(up[i], 0.0, 1.0) : up[i];
        }
      }
    }
    if (!proved) {
      note(check_status::iteration_limit);
      for (Eigen::Index i = 0; i < size; ++i) {
        const state_index s = m.global[static_cast<std::size_t>(i)];
        v.lo[s] = probabilities ? 0.0 : 0.0;
        v.hi[s] = probabilities ? 1.0 : std::numeric_limits<real>::infinity();
      }
    }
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
