#pragma once
/// \file
/// `solve(pomcp{...}, m)`: POMCP (Silver and Veness, NeurIPS 2010), an online planner for
/// POMDPs too large to solve offline: Monte-Carlo tree search over action–observation
/// histories with UCB1 action selection, rollouts with a configurable policy beyond the
/// tree, and a particle-filter belief at the root.
///
/// `solve` returns a `pomcp_planner`. Use it in either of two ways:
/// - online with particles: `a = p.plan()`, execute a, observe o, `p.update(a, o)` (the
///   next root's particles come from the search, topped up by rejection sampling);
/// - as a belief policy: `action(p, b)` searches from an exact belief b (so
///   `simulate_policy(m, p)` works); the tree is rebuilt for every call.
/// The generative model is the explicit one: R(s, a), s′ ~ T(·|s,a), o ~ O(·|a,s′).
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

namespace dtplan {

/// A rollout policy: the action to take in (true, sampled) state s.
using rollout_policy = std::function<action_index(state_index s, std::mt19937_64& rng)>;

/// Options of POMCP.
struct pomcp {
  std::size_t simulations = 1000;     ///< tree simulations per decision
  double time_per_decision_s = std::numeric_limits<double>::infinity();  ///< also stop at this wall time
  real exploration = 0.0;             ///< UCB constant c; 0: the reward range R_max − R_min (times 1/(1−γ) capped by the depth)
  std::size_t max_depth = 0;          ///< 0: until γ^depth < 1e-2 (100 when γ = 1)
  std::size_t particles = 1000;       ///< root particles kept after `update`
  std::uint64_t seed = 1;
  rollout_policy rollout{};           ///< empty: uniformly random actions
};

template <Pomdp M>
class pomcp_planner {
 public:
  pomcp_planner(pomcp opt, const M& m) : opt_(std::move(opt)), m_(&m), rng_(opt_.seed) {
    depth_ = opt_.max_depth;
    if (depth_ == 0) {
      depth_ = 100;
      if (m.discount() < 1.0)
        depth_ = static_cast<std::size_t>(std::ceil(std::log(1e-2) / std::log(m.discount())));
    }
    if (opt_.exploration <= 0.0) {
      real rmin = std::numeric_limits<real>::infinity(), rmax = -rmin;
      for (std::size_t s = 0; s < m.num_states(); ++s)
        for (std::size_t a = 0; a < m.num_actions(); ++a) {
          const real r = m.reward(static_cast<state_index>(s), static_cast<action_index>(a));
          rmin = std::min(rmin, r), rmax = std::max(rmax, r);
        }
      opt_.exploration = std::max<real>(rmax - rmin, 1e-6);
    }
    const belief b0 = initial_belief(m);
    for (std::size_t k = 0; k < opt_.particles; ++k) root_particles_.push_back(detail::sample_index(b0, rng_));
  }

  /// Searches from the current root particles and returns the action with the largest value.
  [[nodiscard]] action_index plan() {
    reset_tree();
    search([&] { return root_particles_[rng_() % root_particles_.size()]; });
    return best_action(0);
  }

  /// Searches from an exact belief b (root states drawn from b).
  [[nodiscard]] action_index plan(const belief& b) const {
    reset_tree();
    search([&] { return detail::sample_index(b, rng_); });
    return best_action(0);
  }

  /// Advances the root belief after executing a and observing o: the particles that the search
  /// sent through (a, o), topped up to `particles` by rejection sampling from the old ones.
  /// Throws when no particle is consistent with o (particle deprivation).
  void update(action_index a, observation_index o) {
    std::vector<state_index> next;
    if (!nodes_.empty())
      if (auto it = nodes_[0].children.find(key(a, o)); it != nodes_[0].children.end()) next = nodes_[it->second].particles;
    std::size_t attempts = 0;
    const std::size_t max_attempts = 200 * opt_.particles;
    while (next.size() < opt_.particles && attempts++ < max_attempts && !root_particles_.empty()) {
      const state_index s = root_particles_[rng_() % root_particles_.size()];
      const state_index s2 = detail::sample_index(m_->transition(s, a), rng_);
      if (detail::sample_index(m_->observation(a, s2), rng_) == o) next.push_back(s2);
    }
    if (next.empty())
      throw error({.message = "POMCP: no particle is consistent with observation " + std::to_string(o) +
                              " after action " + std::to_string(a),
                   .hint = "raise pomcp::particles, or track the exact belief and call plan(b)"});
    root_particles_ = std::move(next);
    nodes_.clear();
  }

  [[nodiscard]] const std::vector<state_index>& particles() const noexcept { return root_particles_; }
  /// Q(root, a) and N(root, a) of the last search.
  [[nodiscard]] real root_value(action_index a) const { return nodes_.empty() ? 0.0 : nodes_[0].q[a]; }
  [[nodiscard]] std::size_t root_visits(action_index a) const { return nodes_.empty() ? 0 : nodes_[0].n[a]; }
  [[nodiscard]] std::size_t tree_size() const noexcept { return nodes_.size(); }

 private:
  struct node {
    std::size_t visits = 0;
    std::vector<std::size_t> n;  ///< per action; empty until expanded
    std::vector<real> q;
    std::unordered_map<std::uint64_t, std::uint32_t> children;  ///< (a, o) → node
    std::vector<state_index> particles;
  };
  static std::uint64_t key(action_index a, observation_index o) { return (std::uint64_t{a} << 32) | o; }

  void reset_tree() const {
    nodes_.clear();
    nodes_.emplace_back();
  }

  template <class Sampler>
  void search(Sampler&& sample_root) const {
    stopwatch clock;
    for (std::size_t k = 0; k < opt_.simulations; ++k) {
      simulate(sample_root(), 0, 0);
      if ((k & 63) == 63 && clock.seconds() >= opt_.time_per_decision_s) break;
    }
  }

  action_index best_action(std::uint32_t id) const {
    const node& n = nodes_[id];
    action_index best = 0;
    real v = -std::numeric_limits<real>::infinity();
    for (std::size_t a = 0; a < n.q.size(); ++a)
      if (n.n[a] > 0 && n.q[a] > v) v = n.q[a], best = static_cast<action_index>(a);
    return best;
  }

  action_index rollout_action(state_index s) const {
    if (opt_.rollout) return opt_.rollout(s, rng_);
    return static_cast<action_index>(rng_() % m_->num_actions());
  }

  real rollout(state_index s, std::size_t depth) const {
    real total = 0.0, discount = 1.0;
    for (std::size_t d = depth; d < depth_; ++d) {
      const action_index a = rollout_action(s);
      total += discount * m_->reward(s, a);
      discount *= m_->discount();
      s = detail::sample_index(m_->transition(s, a), rng_);
    }
    return total;
  }

  real simulate(state_index s, std::uint32_t id, std::size_t depth) const {
    if (depth >= depth_) return 0.0;
    const std::size_t na = m_->num_actions();
    if (nodes_[id].n.empty()) {
      nodes_[id].n.assign(na, 0);
      nodes_[id].q.assign(na, 0.0);
      return rollout(s, depth);
    }
    // UCB1; untried actions first.
    action_index a = 0;
    real best = -std::numeric_limits<real>::infinity();
    const real log_n = std::log(static_cast<real>(nodes_[id].visits + 1));
    for (std::size_t b = 0; b < na; ++b) {
      const std::size_t nb = nodes_[id].n[b];
      const real u = nb == 0 ? std::numeric_limits<real>::infinity()
                             : nodes_[id].q[b] + opt_.exploration * std::sqrt(log_n / static_cast<real>(nb));
      if (u > best) best = u, a = static_cast<action_index>(b);
    }
    const real r = m_->reward(s, a);
    const state_index s2 = detail::sample_index(m_->transition(s, a), rng_);
    const auto o = static_cast<observation_index>(detail::sample_index(m_->observation(a, s2), rng_));
    std::uint32_t child;
    if (auto it = nodes_[id].children.find(key(a, o)); it != nodes_[id].children.end()) {
      child = it->second;
    } else {
      child = static_cast<std::uint32_t>(nodes_.size());
      nodes_[id].children.emplace(key(a, o), child);
      nodes_.emplace_back();
    }
    if (depth == 0 && nodes_[child].particles.size() < opt_.particles) nodes_[child].particles.push_back(s2);
    const real total = r + m_->discount() * simulate(s2, child, depth + 1);
    node& n = nodes_[id];
    ++n.visits;
    ++n.n[a];
    n.q[a] += (total - n.q[a]) / static_cast<real>(n.n[a]);
    return total;
  }

  pomcp opt_;
  const M* m_;
  // The search tree and the generator are the planner's workspace: `plan(b)` is const.
  mutable std::mt19937_64 rng_;
  std::size_t depth_ = 0;
  std::vector<state_index> root_particles_;
  mutable std::vector<node> nodes_;
};

/// A POMCP planner on `m`, its root belief the particles of b0.
template <Pomdp M>
[[nodiscard]] pomcp_planner<M> solve(const pomcp& opt, const M& m) {
  return pomcp_planner<M>(opt, m);
}

/// POMCP as a belief policy: a fresh search from b (the planner's random state advances).
template <Pomdp M>
[[nodiscard]] action_index action(const pomcp_planner<M>& p, const belief& b) {
  return p.plan(b);
}

}  // namespace dtplan
