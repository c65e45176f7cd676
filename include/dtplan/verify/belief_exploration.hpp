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
/// expanded beliefs will give, from its pair count (exact: the pairs at a node are its belief's
/// support) and its transition count (entries into expanded beliefs one each, entries into the
/// frontier lumped as the product lumps them, two per pair, and added when the belief they reach
/// is expanded; equal targets are not merged, so this errs high), at `product_bytes_per_state` and
/// `_per_transition` bytes each: the product's CSR arrays and index and the checker's vectors,
/// calibrated on Hallway (benchmarks/policy_verify.cpp prints the estimate beside the measured peak
/// resident size). It is an estimate, not a bound on the process. When the next expansion would
/// cross the cap, exploration stops cleanly: what is left is frontier, and the bounds stay sound
/// (the frontier is read as [0, 1]), only wider. b0 is always expanded.
///
/// Complexity: per expansion one belief update, one best-vector search (|Γ|·|supp b|), a hash and
/// comparison per successor, one pass over the product entries it adds (the count above), and
/// O(log n) for the priority queue.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/finite_state_controller.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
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
  std::size_t product_bytes_per_transition = 16;  ///< and of one product transition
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
  /// The bytes held once `beliefs` more beliefs of `entries` entries in all are stored, with the
  /// growth of each array as std::vector grows it (at least doubling).
  [[nodiscard]] std::size_t bytes(std::size_t entries = 0, std::size_t beliefs = 0) const noexcept {
    auto grown = [](std::size_t size, std::size_t capacity, std::size_t more) {
      return size + more <= capacity ? capacity : std::max(2 * capacity, size + more);
    };
    const std::size_t e = grown(states_.size(), states_.capacity(), entries);
    const std::size_t b = grown(hashes_.size(), hashes_.capacity(), beliefs);
    const std::size_t slots = 2 * (hashes_.size() + beliefs) > slots_.size() ? 4 * slots_.size() : slots_.size();
    return e * (sizeof(state_index) + sizeof(real)) + (b + 1) * sizeof(std::uint64_t) * 2 + b * sizeof(std::uint32_t) +
           slots * sizeof(std::uint32_t);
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

  /// The index of `b` if it is stored.
  [[nodiscard]] std::optional<std::size_t> find(const belief& b, std::uint32_t vector) const {
    const std::uint64_t h = hash(b, vector);
    for (std::size_t slot = h & (slots_.size() - 1); slots_[slot] != 0; slot = (slot + 1) & (slots_.size() - 1)) {
      const std::size_t k = slots_[slot] - 1;
      if (hashes_[k] == h && equal(k, b, vector)) return k;
    }
    return std::nullopt;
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
  std::vector<std::uint64_t> incoming;     // stored open belief -> product entries from expanded rows into it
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
  auto add = [&](const belief& b, real reach, std::uint32_t vector) {
    const auto [k, found] = store.find_or_add(b, vector);
    if (!found) mass.push_back(0.0), expanded_as.push_back(none), incoming.push_back(0);
    if (expanded_as[k] == none) {
      mass[k] += reach;
      if (options.order == exploration_order::most_probable_first) heap.emplace(mass[k], static_cast<std::uint32_t>(k));
    }
    return std::pair{static_cast<std::uint32_t>(k), found};
  };
  {
    const belief b0 = initial_belief(m);
    add(b0, 1.0, vector_in_key ? static_cast<std::uint32_t>(policy.best(b0)) : detail::belief_store::no_vector);
  }

  belief_updater<M> updater(m);
  std::vector<belief_successor> successors;
  std::vector<std::uint32_t> slot_of(m.num_observations(), 0), vectors(m.num_observations(), 0);
  std::vector<unsigned char> closed;
  std::vector<std::size_t> entries;
  constexpr std::size_t lumped_per_pair = 2;  // frontier targets of one pair: target and non-target classes
  // `entries` and `beliefs`: what the expansion being weighed would store (its successors, at most).
  auto estimate = [&](std::size_t pairs, std::size_t transitions, std::size_t entries = 0, std::size_t beliefs = 0) {
    const std::size_t per_belief = std::max(mass.capacity(), mass.size() + beliefs);
    return store.bytes(entries, beliefs) + per_belief * (sizeof(real) + sizeof(std::uint32_t) + sizeof(std::uint64_t)) +
           std::max(edges.capacity(), 2 * (edges.size() + beliefs)) * sizeof(edge) + (heap.size() + beliefs) * sizeof(queued) +
           pairs * options.product_bytes_per_state + transitions * options.product_bytes_per_transition;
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
    updater.successors(current, a, successors);
    // The product transitions this expansion adds, before merging equal targets: entries into
    // beliefs already expanded (or into this one) count one each; entries into beliefs still open
    // are lumped with the frontier (at most `lumped_per_pair` per pair) until those are expanded,
    // when the entries recorded for them (`incoming`) are added.
    closed.assign(successors.size(), 0);
    entries.assign(successors.size(), 0);
    for (std::size_t j = 0; j < successors.size(); ++j) {
      slot_of[successors[j].observation] = static_cast<std::uint32_t>(j);
      const std::uint32_t v = vector_in_key ? static_cast<std::uint32_t>(policy.best(successors[j].next))
                                            : detail::belief_store::no_vector;
      const auto found = store.find(successors[j].next, v);
      vectors[j] = v;
      closed[j] = found && (*found == k || expanded_as[*found] != none) ? 1 : 0;
    }
    std::size_t row = 0;
    for (auto [s, p] : current)
      for (auto [next, t] : m.transition(s, a))
        if (t > 0.0)
          for (auto [o, q] : m.observation(a, next))
            if (q > 0.0) {
              const std::uint32_t j = slot_of[o];
              if (closed[j]) ++row;
              else ++entries[j];
            }
    const std::size_t transitions = incoming[k] + row + lumped_per_pair * current.size();
    std::size_t new_entries = 0;
    for (std::size_t j = 0; j < successors.size(); ++j) new_entries += successors[j].next.size();
    if (options.max_memory_bytes != 0 && out.expanded > 0 &&
        estimate(out.product_pairs + current.size(), out.product_transitions + transitions, new_entries,
                 successors.size()) > options.max_memory_bytes) {
      out.stop = exploration_stop::memory;
      break;
    }
    const auto node = static_cast<std::uint32_t>(actions.size());
    expanded_as[k] = node;
    incoming[k] = 0;
    actions.push_back(a);
    ++out.expanded;
    out.product_pairs += current.size();
    out.product_transitions += transitions;
    const real reach = mass[k];
    for (std::size_t j = 0; j < successors.size(); ++j) {
      auto& s = successors[j];
      const auto [to, found] = add(s.next, reach * s.probability, vectors[j]);
      out.merged += found ? 1 : 0;
      if (!closed[j]) incoming[to] += entries[j];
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
