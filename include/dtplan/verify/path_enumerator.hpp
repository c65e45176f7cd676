#pragma once
/// \file
/// `path_enumerator`: the evidences of `φ U ψ` on a DTMC (finite paths s0 … sn, sn ⊨ ψ, the earlier
/// states ⊨ φ ∧ ¬ψ) one at a time in order of decreasing probability, by the recursive enumeration
/// algorithm (REA) of Jiménez and Marzal (1999), the algorithm Han, Katoen and Damman use for
/// counterexamples (counterexample.hpp). Paths need not be simple: cycles are enumerated (each lap is
/// another path). `most_probable_path`: the first of them, a shortest path for the weights −log P(s,t)
/// by Boost.Graph's `dijkstra_shortest_paths` with a predecessor recorder.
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
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/dtmc_graph.hpp>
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
#include <string>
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
      // One edge per distinct target, sorted (the CSR graph wants them so), repeated targets summed.
      auto emit_row = [&](state_index from) {
        std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (std::size_t i = 0; i < row.size(); ++i) {
          if (i > 0 && row[i].first == row[i - 1].first) {
            probs.back() += row[i].second;
            continue;
          }
          edges.emplace_back(from, row[i].first), probs.push_back(row[i].second);
        }
      };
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
        emit_row(s);
      }
      row.clear();
      for (auto [s, p] : dtmc.initial_distribution())
        if (p > 0.0 && relevant.contains(s)) row.emplace_back(s, p);
      emit_row(source_);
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

}  // namespace dtplan
