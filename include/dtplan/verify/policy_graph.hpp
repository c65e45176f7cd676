#pragma once
/// \file
/// `make_policy_graph(m, policy, options)`: the policy graph of an alpha-vector policy, as data.
///
/// Nodes are the beliefs reached from b0 when the policy acts (breadth first, so a node's depth is
/// the length of the shortest observation history that reaches it); each node plays the action of
/// the vector best at its belief. Edges carry the observation and its probability P(o | b, a).
/// A successor belief is merged into an existing node when both have the same support, the same
/// best vector, and every probability in the same cell of a grid of width `merge_tolerance` (so
/// they differ by less than it everywhere; tolerance 0 merges equal beliefs only). Requiring the
/// same best vector keeps a merge from changing the action; requiring the same support keeps
/// every state the product chain can reach from the node inside the node's belief, so each
/// observation that can follow has an edge.
///
/// Nodes at `max_depth`, or beyond `max_beliefs` expanded nodes, are left open: their
/// successors are not computed. The graph is then a partial controller and checking its product
/// gives bounds rather than one value (verify/controller_product.hpp, verify/check_policy.hpp).
///
/// Complexity: one belief update per (expanded node, observation), plus a hash of each successor.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/finite_state_controller.hpp>
#include <dtplan/solver/belief.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace dtplan {

struct policy_graph_options {
  std::size_t max_depth = std::numeric_limits<std::size_t>::max();  ///< nodes at this depth stay open
  std::size_t max_beliefs = 100'000;  ///< at most this many nodes are expanded (breadth first); the rest stay open
  real merge_tolerance = 1e-9;        ///< grid width of the merge test (0: equal beliefs only)
};

struct policy_graph_node {
  belief b;
  action_index action = 0;
  std::size_t vector = 0;  ///< index of the best alpha vector at b
  std::size_t depth = 0;
  bool open = true;        ///< successors not computed
};

struct policy_graph_edge {
  controller_node from = 0, to = 0;
  observation_index observation = 0;
  real probability = 0.0;  ///< P(o | b_from, a_from)
  bool merged = false;     ///< the successor belief was merged into an existing node
};

struct policy_graph {
  std::vector<policy_graph_node> nodes;  ///< node 0 is b0
  std::vector<policy_graph_edge> edges;  ///< grouped by source node, by observation within a node
  std::size_t depth = 0;                 ///< the largest node depth
  std::size_t merged = 0;                ///< successor beliefs merged into an existing node
  std::size_t expanded = 0;              ///< nodes whose successors were computed
  double time_s = 0.0;

  [[nodiscard]] std::size_t open_nodes() const noexcept { return nodes.size() - expanded; }
  /// Every node expanded: the graph is a complete controller for the policy (up to merging).
  [[nodiscard]] bool complete() const noexcept { return expanded == nodes.size(); }

  /// The graph as a controller (open nodes stay open).
  [[nodiscard]] finite_state_controller controller() const {
    finite_state_controller c;
    for (const auto& n : nodes) c.add_node(n.action, n.open);
    for (const auto& e : edges) c.add_edge(e.from, e.observation, e.to);
    return c;
  }
};

namespace detail {

/// Support, best vector and grid cells as bytes: beliefs with equal keys are merged.
inline std::string belief_key(const belief& b, std::size_t vector, real tolerance) {
  std::string key;
  key.reserve(sizeof(std::uint64_t) * (1 + 2 * b.size()));
  auto put = [&](std::uint64_t x) { key.append(reinterpret_cast<const char*>(&x), sizeof x); };
  put(vector);
  for (auto [s, p] : b) {
    put(s);
    if (tolerance > 0.0) {
      put(static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p / tolerance))));
    } else {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &p, sizeof bits);
      put(bits);
    }
  }
  return key;
}

/// Whether `p` keeps its vectors on slices of the flat states (a solver's mixed-observability
/// policy, whose best() takes flat beliefs), for policy types that can.
template <class P>
bool over_slices(const P& p) {
  if constexpr (requires { p.slices(); }) return p.slices() != nullptr;
  else return false;
}

template <Pomdp M>
void require_policy_fits(const M& m, const alpha_vector_policy& policy) {
  if (policy.num_states() != m.num_states())
    throw error({.message = "the policy's vectors do not fit the model",
                 .expected = std::to_string(m.num_states()) + " values per vector (the model's states)",
                 .found = std::to_string(policy.num_states()),
                 .hint = "use the policy with the model file it was computed for"});
  for (std::size_t k = 0; k < policy.size(); ++k) {
    const auto& alpha = policy.vectors()[k];
    if (alpha.observed_state != no_observed_state && !over_slices(policy))
      throw error({.message = "alpha vector " + std::to_string(k + 1) + " applies to one observed state (a MOMDP policy)",
                   .expected = "a plain POMDP policy (numObsValue 1)",
                   .hint = "policy graphs are built for plain POMDPs; flatten the model and re-solve it"});
    if (alpha.action >= m.num_actions())
      throw error({.message = "alpha vector " + std::to_string(k + 1) + " names an action the model does not have",
                   .expected = "an action below " + std::to_string(m.num_actions()), .found = std::to_string(alpha.action)});
  }
}

}  // namespace detail

/// The policy graph of `policy` on `m` from the belief `b0`.
/// Throws when the policy's vectors do not fit the model or it is a MOMDP policy.
template <Pomdp M>
[[nodiscard]] policy_graph make_policy_graph(const M& m, const alpha_vector_policy& policy, const belief& b0,
                                             const policy_graph_options& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  detail::require_policy_fits(m, policy);
  // Below 1e-15 the grid cells would overflow their 64-bit index; 0 means exact equality.
  if (!(options.merge_tolerance == 0.0 || (options.merge_tolerance >= 1e-15 && options.merge_tolerance <= 1.0)))
    throw error({.message = "invalid merge tolerance", .expected = "0 or a number from 1e-15 to 1",
                 .found = std::to_string(options.merge_tolerance)});
  policy_graph g;
  std::unordered_map<std::string, controller_node> index;
  auto add = [&](belief b, std::size_t depth) {
    const std::size_t k = policy.best(b);
    std::string key = detail::belief_key(b, k, options.merge_tolerance);
    if (const auto it = index.find(key); it != index.end()) return std::pair{it->second, true};
    const auto n = static_cast<controller_node>(g.nodes.size());
    g.nodes.push_back({std::move(b), policy.vectors()[k].action, k, depth, true});
    index.emplace(std::move(key), n);
    g.depth = std::max(g.depth, depth);
    return std::pair{n, false};
  };
  add(b0, 0);
  belief_updater<M> updater(m);
  std::vector<belief_successor> successors;
  // Nodes are numbered in breadth-first order, so expanding them by index is the breadth-first walk.
  for (controller_node n = 0; n < g.nodes.size(); ++n) {
    if (g.nodes[n].depth >= options.max_depth || g.expanded >= options.max_beliefs) continue;
    g.nodes[n].open = false;
    ++g.expanded;
    const action_index a = g.nodes[n].action;
    const std::size_t depth = g.nodes[n].depth + 1;
    updater.successors(g.nodes[n].b, a, successors);
    for (auto& s : successors) {
      const auto [to, merged] = add(std::move(s.next), depth);
      g.merged += merged ? 1 : 0;
      g.edges.push_back({n, to, s.observation, s.probability, merged});
    }
  }
  g.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return g;
}

/// The policy graph from the model's start belief.
template <Pomdp M>
[[nodiscard]] policy_graph make_policy_graph(const M& m, const alpha_vector_policy& policy,
                                             const policy_graph_options& options = {}) {
  return make_policy_graph(m, policy, initial_belief(m), options);
}

}  // namespace dtplan
