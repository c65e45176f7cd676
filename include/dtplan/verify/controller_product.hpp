#pragma once
/// \file
/// `make_product(m, controller, labels)`: the Markov chain of a POMDP run by a finite-state
/// controller, for the existing checker (verify/check.hpp) to take as it is.
///
/// States are the pairs (s, n) reachable from b0 × {initial node}; from (s, n) the controller plays
/// a = action(n), the model moves to s′ with T(s′ | s, a) and emits o with O(o | a, s′), and the
/// controller moves to δ(n, o):  P((s, n) → (s′, δ(n, o))) = Σ_o T(s′ | s, a) · O(o | a, s′).
/// This is exact for the controller. Labels are lifted from s: (s, n) carries every label of s;
/// "init" marks the start pairs. A pair whose node is open (successors unknown) is made absorbing
/// and labelled `frontier_label` (unless `frontier_filter` leaves its state out): what happens after it is unknown, so a reachability probability
/// is bracketed by reading the frontier as never reaching the target (lower) and as reaching it
/// (upper) (verify/check_policy.hpp). Pairs at open nodes with the same labels are lumped into one
/// absorbing state (bisimilar), so the frontier costs a few states, not |frontier| × |support| (with
/// `frontier_per_state`, at most one per model state). Rewards: R(s, action(n)) as state rewards (0 at the frontier).
///
/// Throws when a closed node has no edge for an observation that can occur, naming the node, the
/// state and the observation, and when the product would exceed `max_states`.
/// Complexity: O(Σ_(s,n) Σ_s′ |O(· | a, s′)|) time, one hash entry per pair.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/policy/finite_state_controller.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dtplan {

struct product_options {
  std::string frontier_label = "frontier";  ///< the label of the pairs at open nodes
  std::size_t max_states = std::numeric_limits<state_index>::max();
  /// Start distribution over model states; empty: the model's b0.
  sparse_distribution initial = {};
  /// Model states whose pairs at open nodes get `frontier_label` (empty: every state). A caller that
  /// knows the quantity is decided at some states (the target cannot be reached from them whatever
  /// the controller does) leaves them out, so the frontier there does not widen the bounds.
  state_set frontier_filter = {};
  /// One frontier state per model state rather than per class of equally labelled ones: for a
  /// caller that gives each frontier pair a value depending on its state (reward bounds).
  bool frontier_per_state = false;
};

/// One state of the product.
struct product_state {
  state_index state = 0;
  controller_node node = 0;
};

struct product_chain {
  sparse_dtmc dtmc;
  std::vector<product_state> states;  ///< product index → (s, n); at the frontier, one pair of its class
  std::size_t frontier_states = 0;    ///< states at open nodes (one per class of equally labelled pairs)
};

/// The product of `m` and `controller`, with `labels` (sets of model states) lifted to the pairs.
template <Pomdp M>
[[nodiscard]] product_chain make_product(const M& m, const finite_state_controller& controller,
                                         std::span<const std::pair<std::string, state_set>> labels = {},
                                         const product_options& options = {}) {
  if (controller.num_nodes() == 0) throw error("the controller has no nodes");
  for (controller_node n = 0; n < controller.num_nodes(); ++n) {
    if (controller.action(n) >= m.num_actions())
      throw error({.message = "controller node " + std::to_string(n) + " plays an action the model does not have",
                   .expected = "an action below " + std::to_string(m.num_actions()),
                   .found = std::to_string(controller.action(n))});
    for (const auto& e : controller.edges(n))
      if (e.observation >= m.num_observations())
        throw error({.message = "controller node " + std::to_string(n) + " has an edge for an observation the model does not have",
                     .expected = "an observation below " + std::to_string(m.num_observations()),
                     .found = std::to_string(e.observation)});
  }
  for (const auto& [name, set] : labels) {
    if (set.size() != m.num_states())
      throw error({.message = "label \"" + name + "\" has the wrong universe size",
                   .expected = std::to_string(m.num_states()), .found = std::to_string(set.size())});
    if (name == options.frontier_label || name == "init")
      throw error({.message = "label \"" + name + "\" is reserved in the product chain",
                   .hint = "rename the label, or set product_options::frontier_label"});
  }
  if (options.frontier_filter.size() != 0 && options.frontier_filter.size() != m.num_states())
    throw error({.message = "the frontier filter has the wrong universe size", .expected = std::to_string(m.num_states()),
                 .found = std::to_string(options.frontier_filter.size())});

  product_chain out;
  std::unordered_map<std::uint64_t, state_index> index;
  auto key = [](state_index s, controller_node n) { return (std::uint64_t{n} << 32) | s; };
  auto find_or_add = [&](state_index s, controller_node n) {
    const auto [it, inserted] = index.try_emplace(key(s, n), static_cast<state_index>(out.states.size()));
    if (inserted) {
      if (out.states.size() >= options.max_states)
        throw error({.message = "the product chain exceeds its size limit",
                     .expected = "at most " + std::to_string(options.max_states) + " states",
                     .hint = "raise the limit, or check a smaller controller"});
      out.states.push_back({s, n});
    }
    return it->second;
  };

  // Pairs at open nodes are absorbing, so two of them with the same labels (and the same frontier
  // mark) are bisimilar: each such class is one state, which keeps the product near the size of its
  // explored part however wide the frontier is. The class depends on the model state only, so it is
  // found once per state.
  std::unordered_map<std::string, state_index> sinks;
  constexpr state_index no_sink = std::numeric_limits<state_index>::max();
  std::vector<state_index> sink_of(m.num_states(), no_sink);
  auto frontier_sink = [&](state_index s, controller_node n) {
    if (sink_of[s] != no_sink) return sink_of[s];
    std::string signature(labels.size() + 1, '0');
    for (std::size_t k = 0; k < labels.size(); ++k)
      if (labels[k].second.contains(s)) signature[k] = '1';
    if (options.frontier_filter.size() == 0 || options.frontier_filter.contains(s)) signature.back() = '1';
    if (options.frontier_per_state) signature += std::to_string(s);
    const auto it = sinks.find(signature);
    if (it != sinks.end()) return sink_of[s] = it->second;
    const state_index i = find_or_add(s, n);
    sinks.emplace(std::move(signature), i);
    return sink_of[s] = i;
  };

  const sparse_distribution& start = options.initial.empty() ? m.initial_belief() : options.initial;
  sparse_distribution initial;
  for (auto [s, p] : start)
    if (p > 0.0) initial.add(find_or_add(s, controller.initial()), p);
  initial.normalise();

  // Rows in discovery order, straight into CSR arrays: each row's entries (one per successor state
  // and observation) are merged by target before they are stored, so the buffers hold the chain's
  // transitions and no more.
  std::vector<nnz_index> offsets{0};
  std::vector<state_index> columns;
  std::vector<real> probabilities;
  std::vector<real> rewards;
  bool any_reward = false;
  std::vector<std::pair<state_index, real>> row;
  for (state_index i = 0; i < out.states.size(); ++i) {
    const auto [s, n] = out.states[i];
    if (controller.is_open(n)) {
      columns.push_back(i), probabilities.push_back(1.0), offsets.push_back(columns.size());
      rewards.push_back(0.0);
      ++out.frontier_states;
      continue;
    }
    const action_index a = controller.action(n);
    rewards.push_back(m.reward(s, a));
    any_reward = any_reward || rewards.back() != 0.0;
    row.clear();
    for (auto [next, t] : m.transition(s, a)) {
      if (!(t > 0.0)) continue;
      for (auto [o, q] : m.observation(a, next)) {
        if (!(q > 0.0)) continue;
        const auto to = controller.successor(n, o);
        if (!to)
          throw error({.message = "controller node " + std::to_string(n) + " has no edge for observation " +
                                  std::to_string(o) + ", which can follow action " + std::to_string(a) + " from state " +
                                  std::to_string(s),
                       .hint = "give the node an edge for every observation it can see, or mark it open"});
        row.emplace_back(controller.is_open(*to) ? frontier_sink(next, *to) : find_or_add(next, *to), t * q);
      }
    }
    std::sort(row.begin(), row.end());
    real sum = 0.0;
    for (std::size_t k = 0; k < row.size(); ++k) {
      sum += row[k].second;
      if (k > 0 && row[k].first == columns.back() && columns.size() > offsets.back()) {
        probabilities.back() += row[k].second;
      } else {
        columns.push_back(row[k].first);
        probabilities.push_back(row[k].second);
      }
    }
    if (!(std::abs(sum - 1.0) <= 1e-6))
      throw error({.message = "product state " + std::to_string(i) + " (model state " + std::to_string(s) + ", node " +
                              std::to_string(n) + ") has outgoing probability " + std::to_string(sum),
                   .expected = "1 (the model's T and O rows each summing to one)",
                   .hint = "check the model with dtplan info"});
    offsets.push_back(columns.size());
  }

  const auto size = static_cast<state_index>(out.states.size());
  std::vector<std::pair<std::string, state_set>> product_labels;
  product_labels.emplace_back("init", state_set(size));
  for (auto [i, p] : initial) product_labels.back().second.insert(i);
  product_labels.emplace_back(options.frontier_label, state_set(size));
  for (const auto& [name, set] : labels) product_labels.emplace_back(name, state_set(size));
  for (state_index i = 0; i < size; ++i) {
    const auto [s, n] = out.states[i];
    if (controller.is_open(n) && (options.frontier_filter.size() == 0 || options.frontier_filter.contains(s)))
      product_labels[1].second.insert(i);
    for (std::size_t k = 0; k < labels.size(); ++k)
      if (labels[k].second.contains(s)) product_labels[k + 2].second.insert(i);
  }
  if (!any_reward) rewards.clear();
  out.dtmc = sparse_dtmc(size, std::move(offsets), std::move(columns), std::move(probabilities), std::move(initial),
                         std::move(product_labels), std::move(rewards));
  return out;
}

}  // namespace dtplan
