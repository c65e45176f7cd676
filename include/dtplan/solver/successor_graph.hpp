#pragma once
/// \file
/// `successor_graph`: the state graph of an MDP (an edge s → t whenever some action of s lists t
/// as a successor) seen through Boost.Graph's IncidenceGraph and VertexListGraph concepts.
///
/// For a `TabularMdp` the graph is an adapter over the model's own CSR arrays, with no copy:
/// the rows of state s are contiguous (rows s·|A| … s·|A| + |A| − 1), so its out-edges are the
/// column range `columns()[row_offsets()[s·|A|] .. row_offsets()[(s+1)·|A|])`. An implicit `Mdp`
/// has no arrays to adapt: its successor lists are collected once into the same layout.
/// Parallel edges (a successor of several actions) are kept; graph searches do not mind them.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/fwd.hpp>

#include <boost/graph/graph_traits.hpp>
#include <boost/graph/properties.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/property_map/property_map.hpp>

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace dtplan {

class successor_graph {
 public:
  using vertex = state_index;
  using edge = std::pair<state_index, state_index>;

  /// Out-edges of one vertex: walks the column array, yielding (source, target).
  class out_edge_iterator
      : public boost::iterator_facade<out_edge_iterator, edge, boost::random_access_traversal_tag, edge> {
   public:
    out_edge_iterator() = default;
    out_edge_iterator(state_index source, const state_index* column) : source_(source), column_(column) {}

   private:
    friend class boost::iterator_core_access;
    edge dereference() const { return {source_, *column_}; }
    bool equal(const out_edge_iterator& o) const { return column_ == o.column_; }
    void increment() { ++column_; }
    void decrement() { --column_; }
    void advance(std::ptrdiff_t n) { column_ += n; }
    std::ptrdiff_t distance_to(const out_edge_iterator& o) const { return o.column_ - column_; }
    state_index source_ = 0;
    const state_index* column_ = nullptr;
  };

  /// Adapts a `TabularMdp` (no copy; `m` must outlive the graph), or collects the successor
  /// lists of any other `Mdp`.
  template <Mdp M>
  explicit successor_graph(const M& m) : num_states_(m.num_states()) {
    if constexpr (TabularMdp<M>) {
      offsets_ = std::span<const nnz_index>(m.row_offsets()).data();
      columns_ = std::span<const state_index>(m.columns()).data();
      stride_ = m.num_actions();
    } else {
      owned_offsets_.reserve(num_states_ + 1);
      owned_offsets_.push_back(0);
      for (state_index s = 0; s < num_states_; ++s) {
        for (action_index a = 0; a < m.num_actions(); ++a)
          for (auto [t, p] : m.transition(s, a))
            if (p > 0.0) owned_columns_.push_back(t);
        owned_offsets_.push_back(owned_columns_.size());
      }
      offsets_ = owned_offsets_.data();
      columns_ = owned_columns_.data();
      stride_ = 1;
    }
  }
  successor_graph(const successor_graph&) = delete;  // may point into its own vectors
  successor_graph& operator=(const successor_graph&) = delete;

  [[nodiscard]] std::size_t num_states() const noexcept { return num_states_; }
  [[nodiscard]] std::pair<out_edge_iterator, out_edge_iterator> out_edges(state_index s) const {
    return {out_edge_iterator(s, columns_ + offsets_[std::size_t{s} * stride_]),
            out_edge_iterator(s, columns_ + offsets_[(std::size_t{s} + 1) * stride_])};
  }
  [[nodiscard]] std::span<const state_index> successors(state_index s) const {
    const auto first = offsets_[std::size_t{s} * stride_];
    return {columns_ + first, offsets_[(std::size_t{s} + 1) * stride_] - first};
  }

 private:
  std::size_t num_states_;
  const nnz_index* offsets_ = nullptr;
  const state_index* columns_ = nullptr;
  std::size_t stride_ = 1;
  std::vector<nnz_index> owned_offsets_;
  std::vector<state_index> owned_columns_;
};

// Boost.Graph's free functions, found by argument-dependent lookup.
inline std::pair<successor_graph::out_edge_iterator, successor_graph::out_edge_iterator> out_edges(
    state_index s, const successor_graph& g) {
  return g.out_edges(s);
}
inline std::size_t out_degree(state_index s, const successor_graph& g) { return g.successors(s).size(); }
inline state_index source(const successor_graph::edge& e, const successor_graph&) { return e.first; }
inline state_index target(const successor_graph::edge& e, const successor_graph&) { return e.second; }
inline std::size_t num_vertices(const successor_graph& g) { return g.num_states(); }
inline std::pair<boost::counting_iterator<state_index>, boost::counting_iterator<state_index>> vertices(
    const successor_graph& g) {
  return {boost::counting_iterator<state_index>(0),
          boost::counting_iterator<state_index>(static_cast<state_index>(g.num_states()))};
}
inline boost::typed_identity_property_map<state_index> get(boost::vertex_index_t, const successor_graph&) {
  return {};
}

}  // namespace dtplan

namespace boost {

struct dtplan_successor_graph_traversal : incidence_graph_tag, vertex_list_graph_tag {};

template <>
struct graph_traits<dtplan::successor_graph> {
  using vertex_descriptor = dtplan::state_index;
  using edge_descriptor = dtplan::successor_graph::edge;
  using directed_category = directed_tag;
  using edge_parallel_category = allow_parallel_edge_tag;
  using traversal_category = dtplan_successor_graph_traversal;
  using out_edge_iterator = dtplan::successor_graph::out_edge_iterator;
  using vertex_iterator = counting_iterator<dtplan::state_index>;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  using degree_size_type = std::size_t;
  using adjacency_iterator = void;
  using in_edge_iterator = void;
  using edge_iterator = void;
  static vertex_descriptor null_vertex() { return static_cast<vertex_descriptor>(-1); }
};

template <>
struct property_map<dtplan::successor_graph, vertex_index_t> {
  using type = typed_identity_property_map<dtplan::state_index>;
  using const_type = type;
};

}  // namespace boost
