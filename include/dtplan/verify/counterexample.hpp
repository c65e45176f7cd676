#pragma once
/// \file
/// Counterexamples for `P<=λ [ φ U ψ ]` (and `P<λ`, `F ψ`) on a DTMC: why a chain is unsafe.
///
/// - `most_probable_path`: the strongest evidence, a shortest path for the weights −log P(s,t)
///   by Boost.Graph's `dijkstra_shortest_paths` with a predecessor recorder.
/// - `path_enumerator`: the evidences (finite paths s0 … sn, sn ⊨ ψ, the earlier states ⊨ φ ∧ ¬ψ)
///   one at a time in order of decreasing probability, by the recursive enumeration algorithm
///   (REA) of Jiménez and Marzal (1999), the algorithm Han, Katoen and Damman use for
///   counterexamples. Paths need not be simple: cycles are enumerated (each lap is another path).
/// - `counterexample`: the k most probable paths, k the first count whose mass exceeds λ (the
///   smallest counterexample), and a critical subsystem: the states of the first i ≤ k of those paths,
///   i the smallest for which the sub-chain alone carries probability above λ (greedy growth by
///   most probable paths, then bisection on i; each candidate checked exactly by `check`). Because
///   a subsystem holds every path inside it, it usually needs far fewer paths than the path set.
/// - Output: paths as text (JSON is the CLI's: nlohmann/json stays in io/), the subsystem as
///   Graphviz DOT (`boost::write_graphviz`) and as PRISM explicit files (io/prism.hpp's writers).
///
/// Preprocessing (facts/prism.md, counterexamples 1–2): only states with P(φ U ψ) > 0 matter
/// (prob0 by backward search); ψ-states end a path; ¬φ ∧ ¬ψ states are dropped. A virtual source
/// with edges to the initial states (weighted by the initial distribution) and a virtual sink
/// behind every ψ-state turn the problem into k shortest paths between two vertices. Parallel
/// transitions (two actions of a randomised policy reaching one state) are merged: a path is a
/// sequence of states.
///
/// REA in brief: Dijkstra gives every vertex v its best path π¹(v) (the tree). The k-th best path
/// of v ends with an edge (u, v) appended to some j-th best path of u; each vertex keeps a heap of
/// such candidates. To get π^k(v), with π^{k−1}(v) = π^j(u)·(u,v), add π^{j+1}(u)·(u,v) (computed
/// recursively, on demand) to v's heap and pop the best. Only vertices on the paths built are
/// touched. Cost: O(m + n log n) for the tree, then O(L log d) per path of L edges (d in-degree).
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/dtmc_graph.hpp>
#include <dtplan/verify/pctl.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/precompute.hpp>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/graphviz.hpp>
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

/// One evidence: the visited states (the first an initial state, the last a ψ-state) and its probability
/// (the initial probability of the first state times the transition probabilities).
struct evidence_path {
  std::vector<state_index> states;
  real probability = 0.0;
};

/// Enumerates the evidences of `φ U ψ` in order of decreasing probability (REA; see the file comment).
/// Built once from the chain (O(|S| + |T| log |S|)); `next()` returns the next path, or nothing when
/// there are no more (only when the relevant part of the chain is acyclic). Ties are broken
/// deterministically. The chain is copied into internal arrays: it need not outlive the enumerator.
class path_enumerator {
 public:
  /// \tparam D a `Dtmc` (or an adapter such as `induced_dtmc`)
  /// \param phi, psi the states satisfying φ and ψ (universe |S|)
  template <Dtmc D>
  path_enumerator(const D& dtmc, const state_set& phi, const state_set& psi) {
    const std::size_t n = dtmc.num_states();
    if (phi.size() != n || psi.size() != n)
      throw error({.message = "path enumeration: the state sets do not fit the chain",
                   .expected = std::to_string(n) + " states", .found = std::to_string(phi.size()) + " and " + std::to_string(psi.size())});
    using graph_type = std::conditional_t<segmented_graph<D>, D, dtmc_graph<D>>;
    auto build = [&](const graph_type& g) {
      const state_set relevant = prob0(make_reverse_dtmc(g), phi, psi).complement();
      source_ = static_cast<state_index>(n);
      sink_ = static_cast<state_index>(n + 1);
      const std::size_t vertices = n + 2;
      // Forward edges, sorted by source, parallel edges merged.
      std::vector<std::pair<state_index, state_index>> edges;
      std::vector<real> probs;
      std::vector<std::pair<state_index, real>> row;
      for (state_index s = 0; s < n; ++s) {
        if (!relevant.contains(s)) continue;
        if (psi.contains(s)) {
          edges.emplace_back(s, sink_), probs.push_back(1.0);
          continue;
        }
        row.clear();
        for_each_successor(g, s, [&](state_index t, real p) {
          if (relevant.contains(t)) row.emplace_back(t, p);
        });
        std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (std::size_t i = 0; i < row.size(); ++i) {
          if (i > 0 && row[i].first == row[i - 1].first) {
            probs.back() += row[i].second;
            continue;
          }
          edges.emplace_back(s, row[i].first), probs.push_back(row[i].second);
        }
      }
      row.clear();
      for (auto [s, p] : dtmc.initial_distribution())
        if (p > 0.0 && relevant.contains(s)) row.emplace_back(s, p);
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (i > 0 && row[i].first == row[i - 1].first) {
          probs.back() += row[i].second;
          continue;
        }
        edges.emplace_back(source_, row[i].first), probs.push_back(row[i].second);
      }
      // Sources n and n+1 come last, so the list is sorted by source.
      init(vertices, edges, probs);
    };
    if constexpr (segmented_graph<D>) build(dtmc);
    else build(dtmc_graph<D>(dtmc));
  }

  /// The next most probable evidence, or nothing when all have been listed.
  [[nodiscard]] std::optional<evidence_path> next() {
    if (!ensure(sink_, returned_)) return std::nullopt;
    evidence_path path;
    path.probability = paths_[sink_][returned_].probability;
    state_index v = sink_;
    std::uint32_t k = returned_;
    while (true) {
      const path_entry e = paths_[v][k];
      if (e.pred == none) break;
      if (v != sink_) path.states.push_back(v);
      v = e.pred;
      k = e.pred_k;
    }
    std::reverse(path.states.begin(), path.states.end());
    ++returned_;
    return path;
  }
  /// Paths returned so far.
  [[nodiscard]] std::size_t num_returned() const noexcept { return returned_; }

 private:
  static constexpr state_index none = std::numeric_limits<state_index>::max();
  struct path_entry {
    state_index pred = none;     // the previous vertex (none: the empty path at the source)
    std::uint32_t pred_k = 0;    // which path of pred this one extends
    real edge_probability = 1.0;
    real probability = 1.0;
  };
  struct candidate {
    real probability;
    state_index pred;
    std::uint32_t pred_k;
    real edge_probability;
  };
  // Max-heap by probability; ties by (pred, k), so that the order is deterministic.
  static bool heap_less(const candidate& a, const candidate& b) {
    if (a.probability != b.probability) return a.probability < b.probability;
    if (a.pred != b.pred) return a.pred > b.pred;
    return a.pred_k > b.pred_k;
  }

  struct edge_weight {
    real weight = 0.0;
  };
  using forward_graph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, edge_weight,
                                                          boost::no_property, state_index, std::size_t>;

  void init(std::size_t vertices, const std::vector<std::pair<state_index, state_index>>& edges,
            const std::vector<real>& probs) {
    std::vector<edge_weight> weights(probs.size());
    for (std::size_t i = 0; i < probs.size(); ++i) weights[i].weight = -std::log(probs[i]);
    const forward_graph g(boost::edges_are_sorted, edges.begin(), edges.end(), weights.begin(), vertices);
    // The most probable path to every vertex: Dijkstra on −log p, recording the tree's edges.
    std::vector<real> distance(vertices, std::numeric_limits<real>::infinity());
    using edge_type = boost::graph_traits<forward_graph>::edge_descriptor;
    std::vector<edge_type> tree_edge(vertices);
    std::vector<char> has_tree_edge(vertices, 0);
    // The predecessor recorder: the tree edge of each vertex, and the order in which vertices are
    // settled (a parent is always settled before its children, also across ties of distance).
    struct recorder : boost::default_dijkstra_visitor {
      std::vector<edge_type>* tree;
      std::vector<char>* has_tree;
      std::vector<state_index>* order;
      void edge_relaxed(edge_type e, const forward_graph& gr) const {
        (*tree)[target(e, gr)] = e;
        (*has_tree)[target(e, gr)] = 1;
      }
      void finish_vertex(state_index v, const forward_graph&) const { order->push_back(v); }
    };
    std::vector<state_index> order;
    boost::dijkstra_shortest_paths(
        g, source_,
        boost::weight_map(get(&edge_weight::weight, g))
            .distance_map(boost::make_iterator_property_map(distance.begin(), get(boost::vertex_index, g)))
            .visitor(recorder{{}, &tree_edge, &has_tree_edge, &order}));
    // Reverse adjacency (in-edges with their probabilities) for the candidate heaps.
    in_offsets_.assign(vertices + 1, 0);
    for (const auto& [s, t] : edges) ++in_offsets_[t + 1];
    for (std::size_t v = 0; v < vertices; ++v) in_offsets_[v + 1] += in_offsets_[v];
    in_source_.resize(edges.size());
    in_probability_.resize(edges.size());
    std::vector<std::size_t> cursor(in_offsets_.begin(), in_offsets_.end() - 1);
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const std::size_t at = cursor[edges[i].second]++;
      in_source_[at] = edges[i].first;
      in_probability_[at] = probs[i];
    }
    // The first path of every reached vertex: products of probabilities along the tree.
    paths_.assign(vertices, {});
    heaps_.assign(vertices, {});
    heap_ready_.assign(vertices, 0);
    paths_[source_].push_back({});
    for (state_index v : order) {
      if (v == source_ || !has_tree_edge[v]) continue;
      const edge_type e = tree_edge[v];
      const state_index u = source(e, g);
      const real p = probs[get(boost::edge_index, g, e)];
      paths_[v].push_back({u, 0, p, paths_[u][0].probability * p});
    }
  }

  // Makes sure paths_[v][k] exists; false when v has fewer than k+1 paths.
  bool ensure(state_index v, std::uint32_t k) {
    while (paths_[v].size() <= k)
      if (!next_path(v)) return false;
    return true;
  }

  bool next_path(state_index v) {
    if (paths_[v].empty()) return false;
    auto& heap = heaps_[v];
    if (!heap_ready_[v]) {
      heap_ready_[v] = 1;
      const path_entry first = paths_[v][0];
      for (std::size_t i = in_offsets_[v]; i < in_offsets_[v + 1]; ++i) {
        const state_index u = in_source_[i];
        if (paths_[u].empty() || u == first.pred) continue;  // unreached, or the tree edge (its path 1 is π¹(v))
        heap.push_back({paths_[u][0].probability * in_probability_[i], u, 0, in_probability_[i]});
      }
      std::make_heap(heap.begin(), heap.end(), heap_less);
    }
    const path_entry last = paths_[v].back();
    if (last.pred != none && ensure(last.pred, last.pred_k + 1)) {
      const real p = paths_[last.pred][last.pred_k + 1].probability * last.edge_probability;
      heaps_[v].push_back({p, last.pred, last.pred_k + 1, last.edge_probability});
      std::push_heap(heaps_[v].begin(), heaps_[v].end(), heap_less);
    }
    auto& h = heaps_[v];  // `ensure` may have grown heaps_ of other vertices, never the vector itself
    if (h.empty()) return false;
    std::pop_heap(h.begin(), h.end(), heap_less);
    const candidate c = h.back();
    h.pop_back();
    paths_[v].push_back({c.pred, c.pred_k, c.edge_probability, c.probability});
    return true;
  }

  state_index source_ = 0, sink_ = 0;
  std::vector<std::size_t> in_offsets_;
  std::vector<state_index> in_source_;
  std::vector<real> in_probability_;
  std::vector<std::vector<path_entry>> paths_;
  std::vector<std::vector<candidate>> heaps_;
  std::vector<char> heap_ready_;
  std::uint32_t returned_ = 0;
};

/// The most probable evidence of `φ U ψ` (Dijkstra on −log p), or nothing when P(φ U ψ) = 0.
template <Dtmc D>
[[nodiscard]] std::optional<evidence_path> most_probable_path(const D& dtmc, const state_set& phi, const state_set& psi) {
  path_enumerator e(dtmc, phi, psi);
  return e.next();
}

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
    return error({.message = "counterexamples: " + what, .where = {"property", 1, f.column},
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

/// The subsystem as Graphviz DOT (`boost::write_graphviz`): vertices named by their original
/// state index ("outside" for the sink), ψ-states drawn as double circles, edges labelled with P.
inline void write_subsystem_dot(std::ostream& out, const critical_subsystem& c) {
  struct vertex_data {
    std::string name;
    bool target = false;
  };
  struct edge_data {
    real probability = 0.0;
  };
  using graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, vertex_data, edge_data>;
  const std::size_t m = c.dtmc.num_states();
  graph g(m);
  const state_set& target = c.dtmc.label("target");
  for (std::size_t i = 0; i < m; ++i) {
    g[i].name = i + 1 < m ? std::to_string(c.states[i]) : "outside";
    g[i].target = target.contains(i);
    for (auto [t, p] : c.dtmc.successors(static_cast<state_index>(i))) add_edge(i, t, edge_data{p}, g);
  }
  boost::write_graphviz(
      out, g,
      [&](std::ostream& o, std::size_t v) {
        o << "[label=\"" << g[v].name << '"' << (g[v].target ? ", shape=doublecircle" : "") << ']';
      },
      [&](std::ostream& o, const boost::graph_traits<graph>::edge_descriptor& e) {
        o << "[label=\"" << pctl::detail::number_text(g[e].probability) << "\"]";
      });
}

/// The subsystem as PRISM explicit files (`.tra`, `.lab`), for re-checking with PRISM or Storm.
inline void write_subsystem_prism(std::ostream& tra, std::ostream& lab, const critical_subsystem& c) {
  write_prism_tra(tra, c.dtmc);
  write_prism_lab(lab, c.dtmc);
}

}  // namespace dtplan
