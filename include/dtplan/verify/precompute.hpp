#pragma once
/// \file
/// Qualitative precomputation for `φ U ψ` on a DTMC, by graph search on Boost.Graph
/// (PRISM's Prob0 and Prob1): the states where the probability is exactly 0 or exactly 1.
///
/// Both are backward breadth-first searches (`boost::breadth_first_visit` from many
/// sources) on the transposed chain, restricted by a `boost::filtered_graph`:
/// - prob0: the complement of the states that reach ψ through φ-states;
/// - prob1: the complement of the states that reach a prob0 state through φ∧¬ψ states.
/// Complexity: O(|S| + |transitions|) each, plus one transposition (`reverse_dtmc`).
/// `topological_components` orders the states the numerical part solves (Tarjan's algorithm, as Boost's
/// `strong_components`), for the engines that solve component by component.
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/dtmc_graph.hpp>

#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/two_bit_color_map.hpp>
#include <boost/pending/queue.hpp>

#include <cstddef>
#include <utility>
#include <vector>

namespace dtplan {

/// The transposed transition graph (an edge t → s for every transition s → t), in Boost.Graph's CSR.
using reverse_dtmc = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property,
                                                       boost::no_property, state_index, std::size_t>;

/// Transposes any adapted chain (`dtmc_graph`, `induced_dtmc`); O(|S| + |transitions|).
template <segmented_graph G>
[[nodiscard]] reverse_dtmc make_reverse_dtmc(const G& g) {
  const std::size_t n = g.num_states();
  // Counting sort of the reversed edges by their source (the original target): Boost's
  // "edges are sorted" constructor then builds the CSR in one pass.
  std::vector<std::size_t> count(n + 1, 0);
  for (state_index s = 0; s < n; ++s) for_each_successor(g, s, [&](state_index t, real) { ++count[t + 1]; });
  for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];
  std::vector<std::pair<state_index, state_index>> edges(count[n]);
  std::vector<std::size_t> cursor(count.begin(), count.end() - 1);
  for (state_index s = 0; s < n; ++s) for_each_successor(g, s, [&](state_index t, real) { edges[cursor[t]++] = {t, s}; });
  return reverse_dtmc(boost::edges_are_sorted, edges.begin(), edges.end(), n);
}

namespace detail {
struct in_state_set {
  const state_set* set = nullptr;
  bool operator()(state_index s) const { return set->contains(s); }
};

/// The states reached backwards from `sources` through states of `allowed` (sources included).
inline state_set backward_reach(const reverse_dtmc& reverse, const state_set& sources, const state_set& allowed) {
  const std::size_t n = num_vertices(reverse);
  state_set through = allowed | sources;
  boost::filtered_graph<reverse_dtmc, boost::keep_all, in_state_set> view(reverse, boost::keep_all{},
                                                                         in_state_set{&through});
  boost::two_bit_color_map<boost::typed_identity_property_map<state_index>> colour(n);
  boost::queue<state_index> queue;
  const std::vector<state_index> start = sources.members();
  boost::breadth_first_visit(view, start.begin(), start.end(), queue, boost::default_bfs_visitor{}, colour);
  state_set reached(n);
  for (state_index s = 0; s < n; ++s)
    if (get(colour, s) != boost::two_bit_white) reached.insert(s);
  return reached;
}
}  // namespace detail

/// States s with P_s(φ U ψ) = 0.
[[nodiscard]] inline state_set prob0(const reverse_dtmc& reverse, const state_set& phi, const state_set& psi) {
  return detail::backward_reach(reverse, psi, phi).complement();
}

/// States s with P_s(φ U ψ) = 1, given `no` = prob0(φ, ψ).
[[nodiscard]] inline state_set prob1(const reverse_dtmc& reverse, const state_set& phi, const state_set& psi,
                                     const state_set& no) {
  state_set between = phi;
  between.subtract(psi);
  return detail::backward_reach(reverse, no, between).complement();
}

/// The states of `subset` grouped by strongly connected component (of the chain restricted to `subset`),
/// in topological order, sinks first: every transition between two groups goes to an earlier one.
/// Returns the states and the group boundaries (group c is [bounds[c], bounds[c + 1])).
template <segmented_graph G>
[[nodiscard]] std::pair<std::vector<state_index>, std::vector<std::size_t>> topological_components(const G& g,
                                                                                               const state_set& subset) {
  std::vector<std::size_t> component(g.num_states(), 0);
  boost::filtered_graph<G, boost::keep_all, detail::in_state_set> view(g, boost::keep_all{}, detail::in_state_set{&subset});
  const std::size_t count = boost::strong_components(
      view, boost::make_iterator_property_map(component.begin(), boost::typed_identity_property_map<state_index>()),
      boost::vertex_index_map(boost::typed_identity_property_map<state_index>()));
  // Boost numbers components in the order Tarjan's algorithm closes them: every
  // edge between two components goes from a higher number to a lower one.
  std::vector<std::size_t> start(count + 1, 0);
  subset.for_each([&](std::size_t s) { ++start[component[s] + 1]; });
  for (std::size_t c = 0; c < count; ++c) start[c + 1] += start[c];
  std::vector<state_index> order(start[count]);
  std::vector<std::size_t> cursor(start.begin(), start.end() - 1);
  subset.for_each([&](std::size_t s) { order[cursor[component[s]]++] = static_cast<state_index>(s); });
  // Components that hold no state of the subset (filtered out) are empty ranges; drop them.
  std::vector<std::size_t> bounds{0};
  for (std::size_t c = 0; c < count; ++c)
    if (start[c + 1] > start[c]) bounds.push_back(start[c + 1]);
  return {std::move(order), std::move(bounds)};
}

}  // namespace dtplan
