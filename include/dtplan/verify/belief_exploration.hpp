#pragma once
/// \file
/// `explore_beliefs(m, policy, options)`: the belief-space Markov chain of an alpha-vector policy,
/// explored from b0 within a budget of beliefs and of memory, as a partial finite-state controller
/// for the product chain (verify/controller_product.hpp) and the bounds of verify/check_policy.hpp.
///
/// What it keeps. Every belief met is stored once, in one arena (a state index and a probability
/// per support entry, 12 bytes, and about 40 bytes per belief for its offset, hash, reach mass and
/// slot in an open-addressing index), not as one heap vector and one string key per belief. With
/// `merge_tolerance` 0 a belief is keyed by its exact bits, and its best vector is computed only
/// when it is expanded: the frontier, often ten times the explored part, costs no dot products.
/// The controller it returns has one node per expanded belief and a single open node for the
/// whole frontier (the product lumps open pairs by their labels anyway), so its size is that of
/// the explored part.
///
/// Order. `most_probable_first` (the default) expands the stored belief of largest reach mass
/// next: the mass of b0 is 1 and each edge b → b′ adds mass(b)·P(o | b, a) to b′ (for a chain with
/// cycles this is a heuristic, an expected visit count along first discoveries, not a probability).
/// Reachability bounds lose at most the probability of reaching the frontier, so spending the
/// budget on the likeliest beliefs first tightens them fastest per belief. `breadth_first` expands
/// in discovery order (shortest observation histories first), as `make_policy_graph` does.
///
/// Memory. `max_memory_bytes` (0: no limit) caps an estimate of what the exploration and the
/// checking after it hold: the arena and index as they are, plus the product chain that the
/// expanded beliefs will give, from its exact pair and transition counts (`product_bytes_per_state`
/// and `_per_transition` bytes each: the product's CSR arrays, its build buffer and the checker's
/// vectors, measured on Hallway). When the next expansion would cross the cap, exploration stops
/// cleanly: what is left is frontier, and the bounds stay sound (the frontier is read as [0, 1]),
/// only wider. b0 is always expanded.
///
/// Complexity: per expansion one belief update, one best-vector search (|Γ|·|supp b|), and a hash
/// and comparison per successor; O(log n) for the priority queue.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/finite_state_controller.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

enum class exploration_order { most_probable_first, breadth_first };

[[nodiscard]] inline const char* to_string(exploration_order o) noexcept {
  return o == exploration_order::breadth_first ? "breadth_first" : "most_probable_first";
}

/// Why an exploration stopped.
enum class exploration_stop { complete, budget, memory };

[[nodiscard]] inline const char* to_string(exploration_stop s) noexcept {
  switch (s) {
    case exploration_stop::complete: return "complete";
    case exploration_stop::budget: return "budget";
    case exploration_stop::memory: return "memory";
  }
  return "";
}

struct belief_exploration_options {
  std::size_t max_beliefs = 100'000;  ///< beliefs expanded at most (b0 always)
  std::size_t max_memory_bytes = 0;   ///< cap on the estimate in the file comment; 0: none
  real merge_tolerance = 0.0;         ///< as policy_graph_options (0: equal beliefs only)
  exploration_order order = exploration_order::most_probable_first;
  std::size_t product_bytes_per_state = 96;       ///< the estimate's cost of one product pair
  std::size_t product_bytes_per_transition = 48;  ///< and of one product transition
};

struct belief_exploration {
  /// Node k < expanded is the k-th expanded belief (node 0 is b0); node `expanded`, when there is
  /// a frontier, is the one open node every frontier belief maps to.
  finite_state_controller controller;
  std::size_t expanded = 0;          ///< beliefs expanded
  std::size_t frontier = 0;          ///< beliefs met and not expanded
  std::size_t merged = 0;            ///< successors found equal to a stored belief
  std::size_t support_entries = 0;   ///< Σ |supp b| over stored beliefs
  std::size_t product_pairs = 0;     ///< Σ |supp b| over expanded beliefs (the product's explored pairs)
  std::size_t product_transitions = 0;  ///< the product's transitions out of those pairs
  std::size_t memory_bytes = 0;      ///< the estimate at the end (exploration + product)
  real frontier_mass = 0.0;          ///< Σ reach mass of the frontier (see the order above)
  exploration_stop stop = exploration_stop::complete;
  double time_s = 0.0;
};

namespace detail {

/// The arena of stored beliefs and their exact-key index (open addressing, linear probing).
class belief_store {
 public:
  belief_store(real tolerance) : tolerance_(tolerance), slots_(1024, 0) {}

  [[nodiscard]] std::size_t size() const noexcept { return hashes_.size(); }
  [[nodiscard]] std::size_t entries() const noexcept { return states_.size(); }
  [[nodiscard]] std::size_t bytes() const noexcept {
    return states_.capacity() * sizeof(state_index) + probabilities_.capacity() * sizeof(real) +
           offsets_.capacity() * sizeof(std::uint64_t) + hashes_.capacity() * sizeof(std::uint64_t) +
           vectors_.capacity() * sizeof(std::uint32_t) + slots_.capacity() * sizeof(std::uint32_t);
  }

  /// The stored belief k into `out`.
  void load(std::size_t k, belief& out) const {
    out = belief{};
    out.reserve(offsets_[k + 1] - offsets_[k]);
    for (std::uint64_t i = offsets_[k]; i < offsets_[k + 1]; ++i) out.add(states_[i], probabilities_[i]);
  }

  /// The index of `b` (with best vector `vector`, or `no_vector` when the key ignores it), and
  /// whether it was stored before.
  std::pair<std::size_t, bool> find_or_add(const belief& b, std::uint32_t vector) {
    const std::uint64_t h = hash(b, vector);
    std::size_t slot = h & (slots_.size() - 1);
    for (; slots_[slot] != 0; slot = (slot + 1) & (slots_.size() - 1)) {
      const std::size_t k = slots_[slot] - 1;
      if (hashes_[k] == h && equal(k, b, vector)) return {k, true};
    }
    const std::size_t k = hashes_.size();
    if (k + 1 >= std::numeric_limits<std::uint32_t>::max())
      throw error({.message = "the belief exploration exceeds 2^32 beliefs", .hint = "lower the budget"});
    if (offsets_.empty()) offsets_.push_back(0);
    for (auto [s, p] : b) states_.push_back(s), probabilities_.push_back(p);
    offsets_.push_back(states_.size());
    hashes_.push_back(h);
    vectors_.push_back(vector);
    slots_[slot] = static_cast<std::uint32_t>(k + 1);
    if (2 * hashes_.size() > slots_.size()) grow();
    return {k, false};
  }

  static constexpr std::uint32_t no_vector = std::numeric_limits<std::uint32_t>::max();

 private:
  [[nodiscard]] std::uint64_t cell(real p) const {
    if (tolerance_ > 0.0) return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p / tolerance_)));
    std::uint64_t bits = 0;
    std::memcpy(&bits, &p, sizeof bits);
    return bits;
  }
  [[nodiscard]] std::uint64_t hash(const belief& b, std::uint32_t vector) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ vector;
    auto mix = [&h](std::uint64_t x) {
      h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdULL;
      h ^= h >> 33;
    };
    for (auto [s, p] : b) mix(s), mix(cell(p));
    return h;
  }
  [[nodiscard]] bool equal(std::size_t k, const belief& b, std::uint32_t vector) const {
    if (vectors_[k] != vector || offsets_[k + 1] - offsets_[k] != b.size()) return false;
    std::uint64_t i = offsets_[k];
    for (auto [s, p] : b) {
      if (states_[i] != s || cell(probabilities_[i]) != cell(p)) return false;
      ++i;
    }
    return true;
  }
  void grow() {
    std::vector<std::uint32_t> bigger(2 * slots_.size(), 0);
    for (std::size_t k = 0; k < hashes_.size(); ++k) {
      std::size_t slot = hashes_[k] & (bigger.size() - 1);
      while (bigger[slot] != 0) slot = (slot + 1) & (bigger.size() - 1);
      bigger[slot] = static_cast<std::uint32_t>(k + 1);
    }
    slots_.swap(bigger);
  }

  real tolerance_;
  std::vector<state_index> states_;
  std::vector<real> probabilities_;
  std::vector<std::uint64_t> offsets_;
  std::vector<std::uint64_t> hashes_;
  std::vector<std::uint32_t> vectors_;
  std::vector<std::uint32_t> slots_;
};

}  // namespace detail

/// Explores the belief chain of `policy` on `m` from b0 (see the file comment).
/// Throws when the budget is 0, the tolerance is invalid, or the policy does not fit the model.
template <Pomdp M>
[[nodiscard]] belief_exploration explore_beliefs(const M& m, const alpha_vector_policy& policy,
                                                 const belief_exploration_options& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  detail::require_policy_fits(m, policy);
  if (options.max_beliefs == 0)
    throw error({.message = "the belief budget must be at least 1", .hint = "budget 1 expands b0 only"});
  if (!(options.merge_tolerance == 0.0 || (options.merge_tolerance >= 1e-15 && options.merge_tolerance <= 1.0)))
    throw error({.message = "invalid merge tolerance", .expected = "0 or a number from 1e-15 to 1",
                 .found = std::to_string(options.merge_tolerance)});
  // With tolerance 0 equal keys mean equal beliefs, hence the same best vector: the key can leave
  // the vector out and the search wait for the expansion. A positive tolerance must not merge two
  // beliefs that play differently, so the vector is part of the key and found at once.
  const bool vector_in_key = options.merge_tolerance > 0.0;
  detail::belief_store store(options.merge_tolerance);
  std::vector<real> mass;
  std::vector<std::uint32_t> expanded_as;  // stored belief -> controller node, or `none`
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  struct edge {
    std::uint32_t from;
    observation_index observation;
    std::uint32_t to;  // a stored belief
  };
  std::vector<edge> edges;
  std::vector<action_index> actions;  // per controller node
  using queued = std::pair<real, std::uint32_t>;
  auto later = [](const queued& a, const queued& b) { return a.first < b.first || (a.first == b.first && a.second > b.second); };
  std::priority_queue<queued, std::vector<queued>, decltype(later)> heap(later);
  std::size_t next_in_order = 0;  // breadth first: the stored beliefs in discovery order

  belief_exploration out;
  belief current;
  auto add = [&](const belief& b, real reach) {
    const std::uint32_t vector = vector_in_key ? static_cast<std::uint32_t>(policy.best(b)) : detail::belief_store::no_vector;
    const auto [k, found] = store.find_or_add(b, vector);
    if (!found) mass.push_back(0.0), expanded_as.push_back(none);
    if (expanded_as[k] == none) {
      mass[k] += reach;
      if (options.order == exploration_order::most_probable_first) heap.emplace(mass[k], static_cast<std::uint32_t>(k));
    }
    return std::pair{static_cast<std::uint32_t>(k), found};
  };
  add(initial_belief(m), 1.0);

  belief_updater<M> updater(m);
  std::vector<belief_successor> successors;
  auto estimate = [&](std::size_t pairs, std::size_t transitions) {
    return store.bytes() + mass.capacity() * sizeof(real) + expanded_as.capacity() * sizeof(std::uint32_t) +
           edges.capacity() * sizeof(edge) + heap.size() * sizeof(queued) + pairs * options.product_bytes_per_state +
           transitions * options.product_bytes_per_transition;
  };
  out.stop = exploration_stop::complete;
  for (;;) {
    // The next belief to expand.
    std::uint32_t k = none;
    if (options.order == exploration_order::most_probable_first) {
      while (!heap.empty()) {
        const auto [w, candidate] = heap.top();
        heap.pop();
        if (expanded_as[candidate] == none && w == mass[candidate]) {
          k = candidate;
          break;
        }
      }
    } else {
      while (next_in_order < store.size() && expanded_as[next_in_order] != none) ++next_in_order;
      if (next_in_order < store.size()) k = static_cast<std::uint32_t>(next_in_order);
    }
    if (k == none) break;
    if (out.expanded >= options.max_beliefs) {
      out.stop = exploration_stop::budget;
      break;
    }
    store.load(k, current);
    const std::size_t best = policy.best(current);
    const action_index a = policy.vectors()[best].action;
    // The product pairs and transitions this expansion adds (exact: the pairs at a node are its support).
    std::size_t transitions = 0;
    for (auto [s, p] : current)
      for (auto [next, t] : m.transition(s, a))
        if (t > 0.0) transitions += m.observation(a, next).size();
    if (options.max_memory_bytes != 0 && out.expanded > 0 &&
        estimate(out.product_pairs + current.size(), out.product_transitions + transitions) > options.max_memory_bytes) {
      out.stop = exploration_stop::memory;
      break;
    }
    const auto node = static_cast<std::uint32_t>(actions.size());
    expanded_as[k] = node;
    actions.push_back(a);
    ++out.expanded;
    out.product_pairs += current.size();
    out.product_transitions += transitions;
    updater.successors(current, a, successors);
    const real reach = mass[k];
    for (auto& s : successors) {
      const auto [to, found] = add(s.next, reach * s.probability);
      out.merged += found ? 1 : 0;
      edges.push_back({node, s.observation, to});
    }
  }

  out.frontier = store.size() - out.expanded;
  out.support_entries = store.entries();
  out.memory_bytes = estimate(out.product_pairs, out.product_transitions);
  for (std::size_t k = 0; k < store.size(); ++k)
    if (expanded_as[k] == none) out.frontier_mass += mass[k];
  if (out.stop == exploration_stop::complete && out.frontier > 0) out.stop = exploration_stop::budget;
  for (action_index a : actions) out.controller.add_node(a);
  if (out.frontier > 0) {
    const controller_node open = out.controller.add_node(0, true);
    for (const auto& e : edges)
      out.controller.add_edge(e.from, e.observation, expanded_as[e.to] == none ? open : expanded_as[e.to]);
  } else {
    for (const auto& e : edges) out.controller.add_edge(e.from, e.observation, expanded_as[e.to]);
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace dtplan
