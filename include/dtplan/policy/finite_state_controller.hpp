#pragma once
/// \file
/// `finite_state_controller`: a policy for a POMDP as a graph of memory nodes. Node n plays
/// `action(n)`; after observation o the controller moves to `successor(n, o)`.
///
/// A node may be *open*: its successors were never computed (a policy graph cut at its depth or
/// size limit, or a belief exploration's frontier). Checking treats what happens after an open
/// node as unknown, which is how sound bounds come out of a partial controller
/// (verify/controller_product.hpp). A closed node without an edge for an observation that can
/// occur is an incomplete controller, reported when the product reaches it.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dtplan {

using controller_node = std::uint32_t;

/// One transition of a controller: on `observation`, go to `next`.
struct controller_edge {
  observation_index observation = 0;
  controller_node next = 0;
};

class finite_state_controller {
 public:
  finite_state_controller() = default;

  /// Adds a node playing `a`; returns its index. Node 0 is the initial node unless `set_initial` says otherwise.
  controller_node add_node(action_index a, bool open = false) {
    actions_.push_back(a);
    open_.push_back(open ? 1 : 0);
    edges_.emplace_back();
    return static_cast<controller_node>(actions_.size() - 1);
  }

  /// δ(from, o) = next. Throws when either node does not exist or δ(from, o) is already defined.
  void add_edge(controller_node from, observation_index o, controller_node next) {
    require_node(from, "edge source");
    require_node(next, "edge target");
    auto& row = edges_[from];
    const auto it = std::lower_bound(row.begin(), row.end(), o,
                                     [](const controller_edge& e, observation_index x) { return e.observation < x; });
    if (it != row.end() && it->observation == o)
      throw error({.message = "node " + std::to_string(from) + " has two edges for observation " + std::to_string(o),
                   .hint = "a controller moves to one node per observation"});
    row.insert(it, {o, next});
  }

  void set_initial(controller_node n) {
    require_node(n, "initial node");
    initial_ = n;
  }
  void set_open(controller_node n, bool open) {
    require_node(n, "node");
    open_[n] = open ? 1 : 0;
  }

  [[nodiscard]] std::size_t num_nodes() const noexcept { return actions_.size(); }
  [[nodiscard]] std::size_t num_edges() const noexcept {
    std::size_t n = 0;
    for (const auto& row : edges_) n += row.size();
    return n;
  }
  [[nodiscard]] controller_node initial() const noexcept { return initial_; }
  [[nodiscard]] action_index action(controller_node n) const { return actions_[n]; }
  [[nodiscard]] bool is_open(controller_node n) const { return open_[n] != 0; }
  /// The edges of `n`, sorted by observation.
  [[nodiscard]] const std::vector<controller_edge>& edges(controller_node n) const { return edges_[n]; }
  /// δ(n, o), or nothing when the controller does not say. O(log |edges(n)|).
  [[nodiscard]] std::optional<controller_node> successor(controller_node n, observation_index o) const {
    const auto& row = edges_[n];
    const auto it = std::lower_bound(row.begin(), row.end(), o,
                                     [](const controller_edge& e, observation_index x) { return e.observation < x; });
    if (it == row.end() || it->observation != o) return std::nullopt;
    return it->next;
  }

 private:
  void require_node(controller_node n, const char* what) const {
    if (n >= actions_.size())
      throw error({.message = std::string("controller ") + what + " out of range",
                   .expected = "a node below " + std::to_string(actions_.size()), .found = std::to_string(n)});
  }

  std::vector<action_index> actions_;
  std::vector<unsigned char> open_;
  std::vector<std::vector<controller_edge>> edges_;
  controller_node initial_ = 0;
};

}  // namespace dtplan
