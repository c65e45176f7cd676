#pragma once
/// \file
/// `detail::sarsop_belief_tree`: the beliefs a SARSOP run has reached from b0, each once (a belief
/// reached along two paths is one node, found by hashing), with the branches of the expanded ones:
/// per action, R(b, a) and the successors τ(b, a, o) with P(o | b, a).
///
/// Memory is the solver's limit on large models, and most nodes are leaves (|A|·|O| children per
/// expanded node), so the layout is compact: nodes, branches, children and belief entries each
/// live in one pooled `chunked_vector` (32-bit indices, no allocation per node or per branch), and
/// the index is an open-addressing table of node ids. Past `leaf_belief_budget_mb` of beliefs, the
/// leaf beliefs a trial materialises are dropped when it ends (their pool space reused by the next
/// trial) and recomputed from their parent's, which expanded nodes keep, when needed again.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/state_slices.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/detail/chunked_vector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace dtplan::detail {

template <TabularPomdp M>
class sarsop_belief_tree {
 public:
  static constexpr std::uint32_t none = ~std::uint32_t{0};
  struct child {
    observation_index observation;
    std::uint32_t node;
    real probability;  ///< P(o | b, a)
  };
  struct branch {
    real reward;  ///< R(b, a)
    std::uint32_t first_child, num_children;
  };

  /// \param slices when not null, each node records the slice holding its belief (`slice`).
  sarsop_belief_tree(const M& m, double leaf_belief_budget_mb, const state_slices* slices)
      : m_(m), updater_(m), slices_(slices), budget_bytes_(leaf_belief_budget_mb * 1048576.0),
        track_(std::isfinite(leaf_belief_budget_mb)), branches_(m.num_actions()),
        children_(m.num_observations()), entry_index_(m.num_states(), 14), entry_probability_(m.num_states(), 14) {}

  [[nodiscard]] std::uint32_t size() const noexcept { return static_cast<std::uint32_t>(nodes_.size()); }
  [[nodiscard]] std::size_t num_expanded() const noexcept { return expanded_; }
  [[nodiscard]] bool expanded(std::uint32_t id) const noexcept { return nodes_[id].first_branch != none; }
  /// The slice holding the node's belief; `no_slice` when it spans several or there are no slices.
  [[nodiscard]] std::uint32_t slice(std::uint32_t id) const noexcept { return nodes_[id].slice; }

  /// The node of belief b, added (as reached from `parent` by (a, o)) when there is none yet.
  std::uint32_t node_for(const belief& b, std::uint32_t parent = none, action_index a = 0, observation_index o = 0) {
    const std::uint64_t h = hash_belief(b);
    if (2 * (std::size_t{size()} + 1) > slots_.size()) grow_index();
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = h & mask;
    // Linear probing without deletions keeps the nodes of one hash in creation order, so the first
    // match is the oldest, whatever the table's size.
    for (; slots_[i] != none; i = (i + 1) & mask) {
      const std::uint32_t id = slots_[i];
      if (nodes_[id].hash == h && same_belief(belief_of(id), b)) return id;
    }
    if (nodes_.size() >= none) throw error("SARSOP: more than 2^32 - 1 belief nodes");
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    const std::uint32_t slice = slices_ ? slices_->slice_of_support(b) : no_slice;
    nodes_.push_back(node{h, 0, 0, parent, none, slice, a, o});
    store_belief(id, b);
    slots_[i] = id;
    return id;
  }

  /// The node's belief, recomputed from its parent's when it was dropped (parents are expanded
  /// nodes, whose beliefs are kept). The view stays valid until the trial ends (`end_trial`).
  sparse_row_view belief_of(std::uint32_t id) {
    const node& n = nodes_[id];
    if (n.belief_size != 0 || n.parent == none) return view(n);
    auto b = updater_.try_update(copy_of(n.parent, parent_belief_), n.via_action, n.via_observation);
    if (!b) throw error("SARSOP: a dropped belief could not be recomputed from its parent (rounding?)");
    store_belief(id, *b);
    return view(nodes_[id]);
  }

  /// Adds the node's branches (once): R(b, a) and its successors for every action.
  void expand(std::uint32_t id) {
    if (expanded(id)) return;
    const sparse_row_view b = belief_of(id);
    ++expanded_;
    const std::size_t na = m_.num_actions();
    const std::size_t first = branches_.append(na);
    const belief& whole = copy_of(id, expanding_);
    for (std::size_t a = 0; a < na; ++a) {
      real r = 0.0;
      for (auto [s, p] : b) r += p * m_.reward(s, static_cast<action_index>(a));
      updater_.successors(whole, static_cast<action_index>(a), successors_);
      const std::size_t k0 = children_.append(successors_.size());
      for (std::size_t k = 0; k < successors_.size(); ++k) {
        const auto& sc = successors_[k];
        const auto c = node_for(sc.next, id, static_cast<action_index>(a), sc.observation);
        children_[k0 + k] = child{sc.observation, c, sc.probability};
      }
      branches_[first + a] = branch{r, index32(k0), static_cast<std::uint32_t>(successors_.size())};
    }
    nodes_[id].first_branch = index32(first);
  }

  /// Precondition: expanded(id).
  [[nodiscard]] const branch& branch_of(std::uint32_t id, std::size_t a) const {
    return branches_[nodes_[id].first_branch + a];
  }
  /// The successors under action a in increasing observation order. Precondition: expanded(id).
  [[nodiscard]] std::span<const child> children(std::uint32_t id, std::size_t a) const {
    const branch& br = branch_of(id, a);
    return children_.run(br.first_child, br.num_children);
  }

  /// Recomputes, with one belief update of the parent, the dropped beliefs among a branch's children.
  void materialise_branch(std::uint32_t id, std::size_t a) {
    if (!dropping_) return;
    const auto kids = children(id, a);
    bool missing = false;
    for (const auto& c : kids) missing = missing || nodes_[c.node].belief_size == 0;
    if (!missing) return;
    updater_.successors(copy_of(id, expanding_), static_cast<action_index>(a), successors_);
    std::size_t k = 0;
    for (const auto& c : kids) {
      while (k < successors_.size() && successors_[k].observation < c.observation) ++k;
      if (nodes_[c.node].belief_size == 0 && k < successors_.size() && successors_[k].observation == c.observation)
        store_belief(c.node, successors_[k].next);
    }
  }

  /// Once the beliefs held exceed the budget (and from then on): drops those this trial created or
  /// recomputed, except the expanded nodes' and b0's, and reuses their pool space. Before that, they
  /// are kept for good.
  void end_trial() {
    if (!dropping_ && held_bytes_ > budget_bytes_) dropping_ = true;
    if (dropping_) {
      for (std::uint32_t id : materialised_) {
        node& n = nodes_[id];
        if (n.first_branch == none && n.parent != none && n.belief_size != 0) {
          held_bytes_ -= belief_bytes(n.belief_size);
          n.belief_size = 0;
        }
      }
      // This trial's beliefs are the pool's tail, in materialised_'s order: move the kept ones down.
      // Each lands at or before where it was, so copying forward never overwrites one not yet moved.
      entry_index_.truncate(trial_start_);
      entry_probability_.truncate(trial_start_);
      for (std::uint32_t id : materialised_) {
        node& n = nodes_[id];
        if (n.belief_size == 0) continue;
        const std::size_t to = allocate_entries(n.belief_size);
        if (to == n.belief_first) continue;
        std::copy(&entry_index_[n.belief_first], &entry_index_[n.belief_first] + n.belief_size, &entry_index_[to]);
        std::copy(&entry_probability_[n.belief_first], &entry_probability_[n.belief_first] + n.belief_size,
                  &entry_probability_[to]);
        n.belief_first = index32(to);
      }
    }
    materialised_.clear();
    trial_start_ = entry_index_.size();
  }

 private:
  struct node {
    std::uint64_t hash;
    std::uint32_t belief_first;  ///< its entries in the pool
    std::uint32_t belief_size;   ///< 0 while dropped (past the budget): see belief_of
    std::uint32_t parent;        ///< the expanded node it was first reached from, by (action, observation)
    std::uint32_t first_branch;  ///< its |A| branches in branches_; none until expanded
    std::uint32_t slice;
    action_index via_action;
    observation_index via_observation;
  };

  static std::uint32_t index32(std::size_t i) {
    if (i >= none) throw error("SARSOP: a belief-tree pool outgrew 32-bit indices");
    return static_cast<std::uint32_t>(i);
  }
  static double belief_bytes(std::size_t n) { return static_cast<double>(n * (sizeof(state_index) + sizeof(real))); }

  template <Distribution B>
  static std::uint64_t hash_belief(const B& b) {
    std::uint64_t h = 1469598103934665603ull;
    for (auto [s, p] : b) {
      h = (h ^ s) * 1099511628211ull;
      h = (h ^ static_cast<std::uint64_t>(std::llround(p * 1e9))) * 1099511628211ull;
    }
    return h;
  }
  static bool same_belief(const sparse_row_view& a, const belief& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a.index(k) != b.index(k) || std::abs(a.probability(k) - b.probability(k)) > 1e-12) return false;
    return true;
  }

  void grow_index() {
    slots_.assign(std::max<std::size_t>(64, 2 * slots_.size()), none);
    const std::size_t mask = slots_.size() - 1;
    for (std::uint32_t id = 0; id < size(); ++id) {
      std::size_t i = nodes_[id].hash & mask;
      while (slots_[i] != none) i = (i + 1) & mask;
      slots_[i] = id;
    }
  }

  std::size_t allocate_entries(std::size_t n) {
    const std::size_t first = entry_index_.append(n);
    (void)entry_probability_.append(n);  // same chunk size, same runs: the same first index
    return first;
  }
  void store_belief(std::uint32_t id, const belief& b) {
    const std::size_t first = allocate_entries(b.size());
    std::copy(b.indices().begin(), b.indices().end(), &entry_index_[first]);
    std::copy(b.probabilities().begin(), b.probabilities().end(), &entry_probability_[first]);
    node& n = nodes_[id];
    n.belief_first = index32(first);
    n.belief_size = static_cast<std::uint32_t>(b.size());
    if (!track_) return;
    materialised_.push_back(id);
    held_bytes_ += belief_bytes(b.size());
  }
  [[nodiscard]] sparse_row_view view(const node& n) const {
    return {entry_index_.run(n.belief_first, n.belief_size), entry_probability_.run(n.belief_first, n.belief_size)};
  }
  /// The node's belief as a `belief`, which the updater takes, in `out`.
  const belief& copy_of(std::uint32_t id, belief& out) const {
    const sparse_row_view v = view(nodes_[id]);
    out = belief{};
    out.reserve(v.size());
    for (auto [s, p] : v) out.add(s, p);
    return out;
  }

  const M& m_;
  belief_updater<M> updater_;
  const state_slices* slices_;
  double budget_bytes_;
  bool track_;  ///< whether the budget is finite, so materialisations are counted
  chunked_vector<node> nodes_;
  chunked_vector<branch> branches_;
  chunked_vector<child> children_;
  chunked_vector<state_index> entry_index_;
  chunked_vector<real> entry_probability_;
  std::vector<std::uint32_t> slots_;  ///< open addressing by hash: node ids, `none` where empty
  std::size_t expanded_ = 0;
  std::vector<std::uint32_t> materialised_;  ///< nodes whose beliefs this trial stored, in pool order
  std::size_t trial_start_ = 0;              ///< the pool's size when the trial began
  double held_bytes_ = 0.0;                  ///< bytes of the beliefs stored and not dropped
  bool dropping_ = false;
  std::vector<belief_successor> successors_;
  belief expanding_, parent_belief_;
};

}  // namespace dtplan::detail
