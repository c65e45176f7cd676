#pragma once
/// \file
/// Counterexamples for `P<=λ [ φ U ψ ]` (and `P<λ`, `F ψ`) on a DTMC: why a chain is unsafe.
///
/// - `counterexample`: the k most probable paths (path_enumerator.hpp: REA, in order of decreasing
///   probability), k the first count whose mass exceeds λ (the
///   smallest counterexample), and a critical subsystem: the states of the first i ≤ k of those paths,
///   i the smallest for which the sub-chain alone carries probability above λ (greedy growth by
///   most probable paths, then bisection on i; each candidate checked exactly by `check`). Because
///   a subsystem holds every path inside it, it usually needs far fewer paths than the path set.
/// - Output: paths as text (JSON is the CLI's: nlohmann/json stays in io/), the subsystem as
///   Graphviz DOT (in `boost::write_graphviz`'s layout) and as PRISM explicit files (io/prism.hpp's writers).
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/dtmc_graph.hpp>
#include <dtplan/verify/path_enumerator.hpp>
#include <dtplan/verify/pctl.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/precompute.hpp>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/visitors.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace dtplan {

/// A set of states whose sub-chain carries probability above the threshold on its own.
struct critical_subsystem {
  std::vector<state_index> states;  ///< original indices, ascending
  real probability = 0.0;           ///< P(φ U ψ) inside the subsystem (midpoint of sound bounds)
  real error_bound = 0.0;           ///< |probability − exact| ≤ error_bound
  /// The sub-chain: state i is `states[i]`; the last state, labelled "outside", absorbs every
  /// transition that leaves the subsystem. Labels: the original ones restricted, "target" (the
  /// ψ-states, absorbing), "outside", "init".
  sparse_dtmc dtmc;
};

enum class counterexample_status {
  violated,    ///< the listed paths' mass exceeds the threshold: they are a counterexample
  path_limit,  ///< the property is violated but max_paths paths did not reach the threshold (see the subsystem)
  holds,       ///< the property holds: no counterexample exists; the listed paths are the most probable ones
};

[[nodiscard]] inline const char* to_string(counterexample_status s) {
  switch (s) {
    case counterexample_status::violated: return "violated";
    case counterexample_status::path_limit: return "path_limit";
    case counterexample_status::holds: return "holds";
  }
  return "";
}

struct counterexample_options {
  std::size_t max_paths = 100'000;  ///< stop listing after this many paths
  bool subsystem = true;            ///< also compute a critical subsystem
  real precision = 1e-10;           ///< of the exact checks (the property and the subsystems)
};

struct counterexample_result {
  counterexample_status status = counterexample_status::holds;
  std::vector<evidence_path> paths;  ///< in order of decreasing probability
  real mass = 0.0;                   ///< Σ of the listed paths' probabilities (compensated summation)
  real threshold = 0.0;              ///< λ of P<=λ (P<λ: `strict`)
  bool strict = false;
  real probability = 0.0;            ///< P(φ U ψ) at the initial distribution, checked exactly
  real probability_error = 0.0;      ///< its error bound
  bool violated = false;             ///< probability > λ (≥ for P<λ)
  std::optional<critical_subsystem> subsystem;  ///< when asked for and some path exists
};

namespace detail {
inline bool exceeds(real mass, real threshold, bool strict) { return strict ? mass >= threshold : mass > threshold; }

template <Dtmc D>
state_set satisfying(const D& dtmc, const pctl::formula_ptr& f) {
  if (!f) return state_set(dtmc.num_states(), true);
  return check(dtmc, pctl::property{f, pctl::to_string(*f)}).satisfied;
}
}  // namespace detail

/// The sub-chain of `dtmc` on `members` (see `critical_subsystem`) and its exact P(φ U ψ).
template <Dtmc D>
[[nodiscard]] critical_subsystem make_subsystem(const D& dtmc, const state_set& phi, const state_set& psi,
                                                const state_set& members, real precision = 1e-10) {
  critical_subsystem out;
  out.states = members.members();
  const std::size_t m = out.states.size();
  std::vector<state_index> local(dtmc.num_states(), std::numeric_limits<state_index>::max());
  for (std::size_t i = 0; i < m; ++i) local[out.states[i]] = static_cast<state_index>(i);
  const auto outside = static_cast<state_index>(m);
  sparse_dtmc_builder b(static_cast<state_index>(m + 1));
  for (std::size_t i = 0; i < m; ++i) {
    const state_index s = out.states[i];
    if (psi.contains(s) || !phi.contains(s)) {
      b.add_transition(static_cast<state_index>(i), static_cast<state_index>(i), 1.0);
      continue;
    }
    real kept = 0.0, total = 0.0;
    for (auto [t, p] : dtmc.successors(s)) {
      if (!(p > 0.0)) continue;
      total += p;
      if (local[t] < m) b.add_transition(static_cast<state_index>(i), local[t], p), kept += p;
    }
    if (total - kept > 0.0) b.add_transition(static_cast<state_index>(i), outside, total - kept);
  }
  b.add_transition(outside, outside, 1.0);
  if constexpr (requires { dtmc.labels(); })
    for (const auto& entry : dtmc.labels()) {
      const std::string name(std::get<0>(entry));
      if (name == "target" || name == "outside") continue;
      b.declare_label(name);
      for (std::size_t i = 0; i < m; ++i)
        if (std::get<1>(entry).contains(out.states[i])) b.add_label(name, static_cast<state_index>(i));
    }
  b.declare_label("target");
  for (std::size_t i = 0; i < m; ++i)
    if (psi.contains(out.states[i])) b.add_label("target", static_cast<state_index>(i));
  b.add_label("outside", outside);
  sparse_distribution init;
  real inside = 0.0;
  for (auto [s, p] : dtmc.initial_distribution())
    if (p > 0.0 && local[s] < m) init.add(local[s], p), inside += p;
  if (inside < 1.0) init.add(outside, 1.0 - inside);
  b.declare_label("init");
  for (auto [s, p] : init) b.add_label("init", s);
  b.set_initial_distribution(std::move(init));
  out.dtmc = std::move(b).build();
  verify_options opt;
  opt.precision = precision;
  const check_result r = check(out.dtmc, "P=? [ F \"target\" ]", opt);
  out.probability = r.value;
  out.error_bound = r.error_bound;
  return out;
}

/// A counterexample for `P<=λ [ φ U ψ ]`, `P<λ [ ... ]` or `F ψ` on `dtmc` (see the file comment).
/// A `P=?` query lists the `max_paths` most probable paths with threshold 1 (never reached).
/// Throws `error` for other operators (lower bounds, bounded until, next, globally): rewrite
/// `P>=p [ F a ]` as `P<=1-p [ G !a ]`'s complement by hand, or check `P<=1-p [ !a U b ]` forms.
template <Dtmc D>
[[nodiscard]] counterexample_result counterexample(const D& dtmc, const pctl::property& property,
                                                   const counterexample_options& options = {}) {
  using k = pctl::state_formula::kind;
  const pctl::state_formula& f = *property.formula;
  auto unsupported = [&](std::string what) {
    return error({.message = "counterexamples: " + what, .where = source_location{"property", 1, f.column},
                  .expected = "P<=p [ F psi ], P<=p [ phi U psi ], P<p [ ... ] or P=? [ ... ]",
                  .found = property.text,
                  .hint = "counterexamples are sets of paths that reach psi; express the unsafe event as reachability"});
  };
  if (f.op != k::probability) throw unsupported("the property is not a P operator");
  if (f.cmp == pctl::comparison::greater || f.cmp == pctl::comparison::greater_equal)
    throw unsupported("lower probability bounds have no path counterexample here");
  if (f.path.op != pctl::path_formula::kind::until) throw unsupported("only until and eventually are supported");
  if (f.path.bound) throw unsupported("bounded until is not supported by the path enumeration");

  counterexample_result r;
  r.threshold = f.cmp == pctl::comparison::query ? 1.0 : f.bound;
  r.strict = f.cmp == pctl::comparison::less;
  const state_set phi = detail::satisfying(dtmc, f.path.left);
  const state_set psi = detail::satisfying(dtmc, f.path.right);
  {
    auto q = std::make_shared<pctl::state_formula>(f);
    q->cmp = pctl::comparison::query;
    verify_options opt;
    opt.precision = options.precision;
    const check_result c = check(dtmc, pctl::property{q, pctl::to_string(*q)}, opt);
    r.probability = c.value;
    r.probability_error = c.error_bound;
  }
  r.violated = f.cmp != pctl::comparison::query && detail::exceeds(r.probability, r.threshold, r.strict);

  path_enumerator paths(dtmc, phi, psi);
  real compensation = 0.0;
  while (r.paths.size() < options.max_paths && !detail::exceeds(r.mass, r.threshold, r.strict)) {
    auto p = paths.next();
    if (!p) break;
    // Kahan summation: thousands of small terms.
    const real y = p->probability - compensation;
    const real t = r.mass + y;
    compensation = (t - r.mass) - y;
    r.mass = t;
    r.paths.push_back(std::move(*p));
  }
  if (!r.violated) r.status = counterexample_status::holds;
  else if (detail::exceeds(r.mass, r.threshold, r.strict)) r.status = counterexample_status::violated;
  else r.status = counterexample_status::path_limit;

  if (options.subsystem && !r.paths.empty()) {
    const std::size_t n = dtmc.num_states();
    auto prefix_set = [&](std::size_t count) {
      state_set set(n);
      for (std::size_t i = 0; i < count; ++i)
        for (state_index s : r.paths[i].states) set.insert(s);
      return set;
    };
    auto enough = [&](const critical_subsystem& c) { return detail::exceeds(c.probability - c.error_bound, r.threshold, r.strict); };
    critical_subsystem best = make_subsystem(dtmc, phi, psi, prefix_set(r.paths.size()), options.precision);
    if (r.violated && enough(best)) {
      // The subsystem's probability grows with the prefix: bisect for the shortest prefix that suffices.
      std::size_t lo = 0, hi = r.paths.size();  // prefix lo does not suffice (0: empty), hi does
      while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        critical_subsystem c = make_subsystem(dtmc, phi, psi, prefix_set(mid), options.precision);
        if (enough(c)) hi = mid, best = std::move(c);
        else lo = mid;
      }
    }
    r.subsystem = std::move(best);
  }
  return r;
}

/// Parses `property` (PRISM syntax) and computes its counterexample.
template <Dtmc D>
[[nodiscard]] counterexample_result counterexample(const D& dtmc, std::string_view property,
                                                   const counterexample_options& options = {}) {
  return counterexample(dtmc, pctl::parse(property), options);
}

/// Text: one line per path, "k  probability  cumulative  s0 s1 ... sn", then the summary.
inline void write_paths_text(std::ostream& out, const counterexample_result& r) {
  real cumulative = 0.0;
  char buffer[64];
  for (std::size_t i = 0; i < r.paths.size(); ++i) {
    cumulative += r.paths[i].probability;
    std::snprintf(buffer, sizeof buffer, "%zu %.6e %.6e ", i + 1, r.paths[i].probability, cumulative);
    out << buffer;
    for (std::size_t j = 0; j < r.paths[i].states.size(); ++j) out << (j ? " " : "") << r.paths[i].states[j];
    out << '\n';
  }
  std::snprintf(buffer, sizeof buffer, "%.17g", r.mass);
  out << r.paths.size() << " paths, mass " << buffer << ", threshold " << pctl::detail::number_text(r.threshold)
      << ", probability " << pctl::detail::number_text(r.probability) << ": " << to_string(r.status) << '\n';
  if (r.subsystem)
    out << "critical subsystem: " << r.subsystem->states.size() << " states, probability "
        << pctl::detail::number_text(r.subsystem->probability) << '\n';
}

/// The subsystem as Graphviz DOT, in `boost::write_graphviz`'s layout (vertices, then edges in each
/// vertex's successor order): vertices named by their original state index ("outside" for the sink),
/// ψ-states drawn as double circles, edges labelled with P. Written directly from the chain: GCC 12 reads
/// an uninitialised `boost::optional` into `adjacency_list`'s edge iterator (-Wmaybe-uninitialized), and a
/// graph copy was all that went through it.
inline void write_subsystem_dot(std::ostream& out, const critical_subsystem& c) {
  const std::size_t m = c.dtmc.num_states();
  const state_set& target = c.dtmc.label("target");
  out << "digraph G {\n";
  for (std::size_t i = 0; i < m; ++i)
    out << i << "[label=\"" << (i + 1 < m ? std::to_string(c.states[i]) : "outside") << '"'
        << (target.contains(i) ? ", shape=doublecircle" : "") << "];\n";
  for (std::size_t i = 0; i < m; ++i)
    for (auto [t, p] : c.dtmc.successors(static_cast<state_index>(i)))
      out << i << "->" << t << " [label=\"" << pctl::detail::number_text(p) << "\"];\n";
  out << "}\n";
}

/// The subsystem as PRISM explicit files (`.tra`, `.lab`), for re-checking with PRISM or Storm.
inline void write_subsystem_prism(std::ostream& tra, std::ostream& lab, const critical_subsystem& c) {
  write_prism_tra(tra, c.dtmc);
  write_prism_lab(lab, c.dtmc);
}

}  // namespace dtplan
