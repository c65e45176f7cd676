#pragma once
/// \file
/// `dtmc_graph<D>`: any `Dtmc` seen as a Boost.Graph (IncidenceGraph and
/// VertexListGraph), without copying it; and the edge and iterator types that
/// the policy-induced DTMC (`induced_dtmc`) shares.
///
/// Vertices are state indices; an edge is a transition with positive probability,
/// carried in the descriptor as {source, target, probability}, so that
/// `probability(e, g)` costs nothing. Zero entries stored in a row are not edges.
/// Parallel edges can occur (a randomised policy reaching one state by two actions);
/// the graph is a multigraph (`allow_parallel_edge_tag`).
///
/// A graph type G adapts to the iterator here by two members:
/// `num_segments(s)` and `segment(s, j)` → {row, weight}, the out-edges of s being
/// the positive entries of the rows, each scaled by its weight (one row of weight 1
/// for a DTMC; one row per action of positive probability for an induced chain).
#include <dtplan/concepts/distribution.hpp>
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/fwd.hpp>

#include <boost/graph/graph_traits.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/property_map/property_map.hpp>

#include <cstddef>
#include <iterator>
#include <limits>
#include <utility>

namespace dtplan {

/// A transition of a DTMC as a Boost.Graph edge descriptor.
struct dtmc_edge {
  state_index source = 0;
  state_index target = 0;
  real probability = 0.0;
  friend bool operator==(const dtmc_edge&, const dtmc_edge&) = default;
};

namespace detail {

/// Traversal category of the adapters: out-edges and the vertex list.
struct dtmc_traversal_tag : boost::incidence_graph_tag, boost::vertex_list_graph_tag {};

/// Iterates the positive entries of the segments of a state (see the file comment).
template <class G>
class dtmc_out_edge_iterator {
 public:
  using row_type = std::remove_cvref_t<decltype(std::declval<const G&>().segment(state_index{}, std::size_t{}).first)>;
  using iterator_category = std::forward_iterator_tag;
  using value_type = dtmc_edge;
  using difference_type = std::ptrdiff_t;
  using reference = dtmc_edge;
  using pointer = void;

  dtmc_out_edge_iterator() = default;
  /// `at_end` builds the past-the-end iterator of state s.
  dtmc_out_edge_iterator(const G* g, state_index s, bool at_end) : g_(g), s_(s), num_segments_(g->num_segments(s)) {
    segment_ = at_end ? num_segments_ : 0;
    if (segment_ < num_segments_) {
      load();
      settle();
    }
  }

  dtmc_edge operator*() const { return {s_, static_cast<state_index>(row_.index(k_)), weight_ * row_.probability(k_)}; }
  dtmc_out_edge_iterator& operator++() {
    ++k_;
    settle();
    return *this;
  }
  dtmc_out_edge_iterator operator++(int) {
    auto t = *this;
    ++*this;
    return t;
  }
  friend bool operator==(const dtmc_out_edge_iterator& a, const dtmc_out_edge_iterator& b) {
    return a.segment_ == b.segment_ && a.k_ == b.k_ && a.s_ == b.s_;
  }

 private:
  void load() {
    auto [row, weight] = g_->segment(s_, segment_);
    row_ = std::move(row);
    weight_ = weight;
    k_ = 0;
  }
  // Moves to the next positive entry, or to the end (segment_ == num_segments_, k_ == 0).
  void settle() {
    while (segment_ < num_segments_) {
      for (; k_ < row_.size(); ++k_)
        if (row_.probability(k_) > 0.0) return;
      if (++segment_ < num_segments_) {
        load();
      } else {
        k_ = 0;
      }
    }
  }

  const G* g_ = nullptr;
  state_index s_ = 0;
  std::size_t num_segments_ = 0;
  std::size_t segment_ = 0;
  row_type row_{};
  real weight_ = 1.0;
  std::size_t k_ = 0;
};

/// The graph_traits body shared by the adapters.
template <class G>
struct dtmc_graph_traits {
  using vertex_descriptor = state_index;
  using edge_descriptor = dtmc_edge;
  using directed_category = boost::directed_tag;
  using edge_parallel_category = boost::allow_parallel_edge_tag;
  using traversal_category = dtmc_traversal_tag;
  using out_edge_iterator = dtmc_out_edge_iterator<G>;
  using vertex_iterator = boost::counting_iterator<state_index>;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  using degree_size_type = std::size_t;
  // Not offered (these adapters are incidence graphs only); named so that adaptors such as filtered_graph compile.
  using in_edge_iterator = void;
  using adjacency_iterator = void;
  using edge_iterator = void;
  static vertex_descriptor null_vertex() { return std::numeric_limits<state_index>::max(); }
};

}  // namespace detail

/// A non-owning Boost.Graph view of any `Dtmc` (the chain must outlive the view).
/// Complexity: `out_edges` O(1); traversing them O(row length).
template <Dtmc D>
class dtmc_graph {
 public:
  explicit dtmc_graph(const D& dtmc) : dtmc_(&dtmc) {}
  [[nodiscard]] const D& dtmc() const noexcept { return *dtmc_; }
  [[nodiscard]] std::size_t num_states() const { return dtmc_->num_states(); }
  [[nodiscard]] std::size_t num_segments(state_index) const noexcept { return 1; }
  [[nodiscard]] auto segment(state_index s, std::size_t) const { return std::pair{dtmc_->successors(s), real{1}}; }

 private:
  const D* dtmc_;
};

// Boost.Graph free functions, found by argument-dependent lookup. They are
// constrained on the segment protocol so that `induced_dtmc` gets them too.
template <class G>
concept segmented_graph = requires(const G& g, state_index s, std::size_t j) {
  { g.num_segments(s) } -> std::convertible_to<std::size_t>;
  g.segment(s, j);
  { g.num_states() } -> std::convertible_to<std::size_t>;
};

template <segmented_graph G>
std::pair<detail::dtmc_out_edge_iterator<G>, detail::dtmc_out_edge_iterator<G>> out_edges(state_index s, const G& g) {
  return {detail::dtmc_out_edge_iterator<G>(&g, s, false), detail::dtmc_out_edge_iterator<G>(&g, s, true)};
}
template <segmented_graph G>
std::size_t out_degree(state_index s, const G& g) {
  auto [first, last] = out_edges(s, g);
  std::size_t n = 0;
  for (; first != last; ++first) ++n;
  return n;
}
template <segmented_graph G>
state_index source(const dtmc_edge& e, const G&) noexcept {
  return e.source;
}
template <segmented_graph G>
state_index target(const dtmc_edge& e, const G&) noexcept {
  return e.target;
}
/// The transition probability carried by an edge.
template <segmented_graph G>
real probability(const dtmc_edge& e, const G&) noexcept {
  return e.probability;
}
template <segmented_graph G>
std::pair<boost::counting_iterator<state_index>, boost::counting_iterator<state_index>> vertices(const G& g) {
  return {boost::counting_iterator<state_index>(0),
          boost::counting_iterator<state_index>(static_cast<state_index>(g.num_states()))};
}
template <segmented_graph G>
std::size_t num_vertices(const G& g) {
  return g.num_states();
}

/// Calls f(target, probability) for every out-edge of s: the fast loop the checker uses.
template <segmented_graph G, class F>
void for_each_successor(const G& g, state_index s, F&& f) {
  const std::size_t n = g.num_segments(s);
  for (std::size_t j = 0; j < n; ++j) {
    const auto [row, w] = g.segment(s, j);
    for (std::size_t k = 0; k < row.size(); ++k) {
      const real p = row.probability(k);
      if (p > 0.0) f(static_cast<state_index>(row.index(k)), w * p);
    }
  }
}

}  // namespace dtplan

template <class D>
struct boost::graph_traits<dtplan::dtmc_graph<D>> : dtplan::detail::dtmc_graph_traits<dtplan::dtmc_graph<D>> {};
