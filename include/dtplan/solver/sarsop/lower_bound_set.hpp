#pragma once
/// \file
/// `detail::sarsop_lower_bound`: SARSOP's lower bound, a set Γ of alpha vectors with L(b) = max_α α·b,
/// its value cached per belief-tree node, the point-based backup that adds to it, and its pruning.
///
/// Every vector is the value of a conditional plan, so L ≤ V* wherever it is evaluated. Over slices
/// (mixed observability: each belief after the first step lies in one slice of the states), a vector
/// backed up at a belief of one slice holds values there only and is worth min R / (1 − γ) elsewhere,
/// still a plan's lower bound; the vectors are filed per slice, so L(b) scans b's slice's vectors and
/// those over every state.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/state_slices.hpp>
#include <dtplan/solver/detail/all_states.hpp>
#include <dtplan/solver/detail/chunked_vector.hpp>
#include <dtplan/solver/point_based_backup.hpp>
#include <dtplan/solver/sarsop/belief_tree.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace dtplan::detail {

template <TabularPomdp M>
class sarsop_lower_bound {
  static constexpr std::uint32_t no_alpha = ~std::uint32_t{0};
  /// A backed-up vector's plan: its action, then per observation the plan of the vector it combined
  /// (`children`, the observations the belief it was backed up at could see; `fallback` the others).
  struct plan {
    std::uint32_t fallback = no_alpha;  ///< no_alpha: an initial vector, which has no plan to rebuild it from
    std::vector<std::pair<observation_index, std::uint32_t>> children;
  };

 public:
  using tree = sarsop_belief_tree<M>;

  /// \param initial Γ to start from (e.g. the blind policies' vectors), over every state.
  /// \param slices null: vectors over every state.
  /// \param delta, prune_growth as in `sarsop`.
  sarsop_lower_bound(const M& m, std::vector<alpha_vector> initial, std::shared_ptr<const state_slices> slices,
                     real delta, real prune_growth)
      : m_(m), alphas_(std::move(initial)), plans_(alphas_.size()), slices_(std::move(slices)), delta_(delta), prune_growth_(prune_growth),
        alpha_for_obs_(m.num_observations()) {
    if (slices_) {
      off_slice_ = worst_plan_value(m_);
      slice_alphas_.assign(slices_->num_slices(), {});
    }
    for (std::uint32_t k = 0; k < alphas_.size(); ++k) file_alpha(k);
    prune_at_ = std::max<std::size_t>(64, static_cast<std::size_t>(alphas_.size() * prune_growth_));
  }

  /// The vectors held: those L(b) scans, and the continuations kept for the policy (`keep_continuations`).
  [[nodiscard]] std::size_t size() const noexcept { return alphas_.size(); }
  /// Of `size()`, the vectors kept only as continuations of others' plans.
  [[nodiscard]] std::size_t continuations() const noexcept { return continuations_; }

  /// L(b) at a node. New vectors are only appended between prunes, so a cached value folds in the
  /// ones added since it was computed.
  real value(tree& t, std::uint32_t id) {
    cache& n = cache_of(t, id);
    if (n.epoch != epoch_) {
      n.epoch = epoch_;
      n.checked = n.global_checked = 0;
      n.lower = -std::numeric_limits<real>::infinity();
    }
    const std::vector<std::uint32_t>* local = t.slice(id) == no_slice ? nullptr : &slice_alphas_[t.slice(id)];
    const bool stale = n.global_checked < global_alphas_.size() || (local && n.checked < local->size());
    if (!stale) return n.lower;
    const sparse_row_view b = t.belief_of(id);
    real best_global = n.global_checked == 0 ? -std::numeric_limits<real>::infinity() : n.global_lower;
    for (std::size_t k = n.global_checked; k < global_alphas_.size(); ++k) {
      const std::uint32_t j = global_alphas_[k];
      const real v = alphas_[j].dot(b);
      if (v > best_global) best_global = v, n.best_global = j;
      if (v > n.lower) n.lower = v, n.best_alpha = j;
    }
    n.global_checked = static_cast<std::uint32_t>(global_alphas_.size());
    n.global_lower = best_global;
    if (local) {
      const auto& where = slices_->local_of;
      for (std::size_t k = n.checked; k < local->size(); ++k) {
        const std::uint32_t j = (*local)[k];
        const auto& values = alphas_[j].values;
        real v = 0.0;
        for (auto [s, p] : b) v += p * values[where[s]];
        if (v > n.lower) n.lower = v, n.best_alpha = j;
      }
      n.checked = static_cast<std::uint32_t>(local->size());
    }
    return n.lower;
  }

  /// Records the node's best lower-bound action, as its last backup found: the vectors best at
  /// its children under that action are what `prune` keeps.
  void note_action(tree& t, std::uint32_t id, std::size_t a) { cache_of(t, id).action = static_cast<std::uint32_t>(a); }

  /// Adds α_a backed up at the node: α_{a,o} is the best vector at each successor; at impossible
  /// observations any vector will do (it weighs only states outside the support), so the one best
  /// at b is taken (over slices, the best over every state: the best at b may hold values on b's
  /// slice only). Precondition: t.expanded(id), and value(t, id) computed in this epoch.
  void add_backup(tree& t, std::uint32_t id, std::size_t best_a) {
    const auto a = static_cast<action_index>(best_a);
    const cache& here = cache_of(t, id);
    plan p{.fallback = sliced() ? here.best_global : here.best_alpha, .children = {}};
    for (const auto& c : t.children(id, a)) {
      (void)value(t, c.node);
      p.children.push_back({c.observation, cache_of(t, c.node).best_alpha});
    }
    alphas_.push_back(backup(a, t.slice(id), p));
    plans_.push_back(std::move(p));
    file_alpha(static_cast<std::uint32_t>(alphas_.size() - 1));
  }

  /// Whether the vectors scanned have grown by `prune_growth` since the last prune.
  [[nodiscard]] bool grown() const noexcept { return alphas_.size() - continuations_ >= prune_at_; }

  /// Keeps the vectors that are best at some expanded belief (and the root's) or, as last computed,
  /// at a child under its best lower-bound action, and with δ > 0 those
  /// not δ-dominated there: α_best dominates α on the ball {b′ : ‖b′ − b‖₁ ≤ δ} when
  /// (α_best − α)·b ≥ δ/2 · span(α_best − α), since moving δ/2 of mass changes the difference by at
  /// most that. span(α_best − α) ≤ span(α_best) + span(α) screens most pairs without an O(|S|) pass.
  void prune(tree& t, std::uint32_t root) {
    const std::size_t k = alphas_.size();
    std::vector<unsigned char> used(k, 0);
    std::vector<real> hi, lo;
    if (delta_ > 0.0) {
      hi.resize(k), lo.resize(k);
      for (std::size_t j = 0; j < k; ++j) {
        if (alphas_[j].values.empty()) continue;  // a continuation, never scanned again
        const auto [mn, mx] = std::minmax_element(alphas_[j].values.begin(), alphas_[j].values.end());
        lo[j] = *mn, hi[j] = *mx;
      }
    }
    (void)cache_of(t, t.size() - 1);
    for (std::uint32_t id = 0; id < t.size(); ++id) {
      if (!t.expanded(id) && id != root) continue;
      // The children's best vectors under the node's best action are what its backups combine:
      // keep them too (as last computed: valid in this epoch, best among the vectors each has seen).
      if (caches_[id].action != no_action)
        for (const auto& c : t.children(id, caches_[id].action)) {
          const cache& n = caches_[c.node];
          if (n.epoch == epoch_ && n.global_checked > 0) used[n.best_alpha] = 1;
        }
      const real l = value(t, id);
      const std::uint32_t best = caches_[id].best_alpha;
      used[best] = 1;
      used[caches_[id].best_global] = 1;  // over slices, the backups' fallback: one such vector always stays
      if (!(delta_ > 0.0)) continue;
      const sparse_row_view b = t.belief_of(id);
      const auto& vb = alphas_[best].values;
      for (std::size_t j = 0; j < k; ++j) {
        if (used[j] || alphas_[j].values.empty() || alphas_[j].observed_state != alphas_[best].observed_state) continue;
        const real margin = l - alphas_[j].dot(b);
        if (margin >= 0.5 * delta_ * ((hi[best] - lo[best]) + (hi[j] - lo[j]))) continue;
        const auto& vj = alphas_[j].values;
        real dmin = std::numeric_limits<real>::infinity(), dmax = -dmin;
        for (std::size_t s = 0; s < vj.size(); ++s) {
          const real d = vb[s] - vj[s];
          dmin = std::min(dmin, d), dmax = std::max(dmax, d);
        }
        if (margin < 0.5 * delta_ * (dmax - dmin)) used[j] = 1;
      }
    }
    // The vectors the used ones were backed up from, and theirs, stay as continuations (see
    // `continuations`); only the used ones are scanned from now on.
    std::vector<unsigned char> kept = used;
    keep_continuations(kept);
    std::vector<std::uint32_t> renumbered(k, no_alpha);
    std::vector<alpha_vector> kept_alphas;
    std::vector<plan> kept_plans;
    std::vector<unsigned char> scanned;
    for (std::size_t j = 0; j < k; ++j) {
      if (!kept[j]) continue;
      renumbered[j] = static_cast<std::uint32_t>(kept_alphas.size());
      kept_alphas.push_back(std::move(alphas_[j]));
      kept_plans.push_back(std::move(plans_[j]));
      scanned.push_back(used[j]);
      // A continuation with a plan is rebuilt from it when the policy is taken: only the plan stays.
      if (!used[j] && kept_plans.back().fallback != no_alpha) kept_alphas.back().values = std::vector<real>{};
    }
    for (auto& p : kept_plans) {
      if (p.fallback == no_alpha) continue;
      p.fallback = renumbered[p.fallback];
      for (auto& c : p.children) c.second = renumbered[c.second];
    }
    alphas_ = std::move(kept_alphas);
    plans_ = std::move(kept_plans);
    global_alphas_.clear();
    for (auto& list : slice_alphas_) list.clear();
    for (std::uint32_t j = 0; j < alphas_.size(); ++j)
      if (scanned[j]) file_alpha(j);
    continuations_ = alphas_.size() - static_cast<std::size_t>(std::count(scanned.begin(), scanned.end(), 1));
    ++epoch_;
    prune_at_ = std::max<std::size_t>(64, static_cast<std::size_t>((alphas_.size() - continuations_) * prune_growth_));
  }

  [[nodiscard]] std::size_t num_slices() const noexcept { return slices_ ? slices_->num_slices() : 1; }

  /// Γ as a policy (over slices when there are slices). Leaves the set empty and the node caches freed.
  [[nodiscard]] alpha_vector_policy take_policy() {
    caches_ = chunked_vector<cache>{};
    // Plans only refer to older vectors, so one pass in order rebuilds every continuation.
    for (std::size_t j = 0; j < alphas_.size(); ++j)
      if (alphas_[j].values.empty())
        alphas_[j] = backup(alphas_[j].action, alphas_[j].observed_state == no_observed_state ? no_slice : alphas_[j].observed_state, plans_[j]);
    return slices_ ? alpha_vector_policy(std::move(alphas_), slices_, off_slice_) : alpha_vector_policy(std::move(alphas_));
  }

 private:
  static constexpr std::uint32_t no_action = ~std::uint32_t{0};
  static constexpr std::uint32_t no_epoch = ~std::uint32_t{0};
  struct cache {
    real lower;         ///< L(b) over the vectors scanned in this epoch
    real global_lower;  ///< the best over every state's value here
    std::uint32_t epoch;
    std::uint32_t checked;         ///< vectors of the node's slice scanned in this epoch
    std::uint32_t global_checked;  ///< vectors over every state scanned in this epoch
    std::uint32_t best_alpha;
    std::uint32_t best_global;  ///< the best vector over every state (the backup's fallback)
    std::uint32_t action;       ///< the action of the last lower backup here
  };

  cache& cache_of(const tree& t, std::uint32_t id) {
    while (caches_.size() < t.size()) (void)caches_.push_back(cache{0.0, 0.0, no_epoch, 0, 0, 0, 0, no_action});
    return caches_[id];
  }

  [[nodiscard]] bool sliced() const noexcept { return slices_ != nullptr; }

  /// Adds to `kept` every vector a kept one was backed up from, and theirs. A vector is the value of
  /// a plan (its action, then per observation the plan of the vector it combined); with those kept,
  /// Γ is closed under it, so every α ∈ Γ has α·b ≤ R(b, a) + γ Σ_o P(o|b, a) L(b_o) at every b:
  /// L is uniformly improvable, and both following the best vector's action and the one-step
  /// lookahead on L (APPL's simulators' rule) earn at least L(b0). Pruning them instead lost
  /// RockSample_7_8's plans their continuations: after 300 trials both rules earned about 18.9
  /// against L = 21.2. Continuations are not scanned for L(b) during the solve, and hold only their
  /// plan (a few indices) until `take_policy` rebuilds their values: they cost little memory and no time.
  void keep_continuations(std::vector<unsigned char>& kept) const {
    std::vector<std::uint32_t> stack;
    for (std::uint32_t j = 0; j < kept.size(); ++j)
      if (kept[j]) stack.push_back(j);
    while (!stack.empty()) {
      const std::uint32_t j = stack.back();
      stack.pop_back();
      const plan& p = plans_[j];
      if (p.fallback == no_alpha) continue;
      if (!kept[p.fallback]) kept[p.fallback] = 1, stack.push_back(p.fallback);
      for (const auto& c : p.children)
        if (!kept[c.second]) kept[c.second] = 1, stack.push_back(c.second);
    }
  }

  /// Lists vector k under its slice (or as over every state).
  void file_alpha(std::uint32_t k) {
    const auto c = alphas_[k].observed_state;
    if (c == no_observed_state) global_alphas_.push_back(k);
    else slice_alphas_[c].push_back(k);
  }

  /// α_a backed up from `p` (over `slice`'s states when there are slices, else over every state).
  alpha_vector backup(action_index a, std::uint32_t slice, const plan& p) {
    std::fill(alpha_for_obs_.begin(), alpha_for_obs_.end(), p.fallback);
    for (const auto& [o, j] : p.children) alpha_for_obs_[o] = j;
    return sliced() ? backup_over_slice(a, slice) : backup_alpha_vector(m_, a, alphas_, alpha_for_obs_, w_);
  }

  /// α_a over the states of `slice` (every state for no_slice). An observation's successors lie in
  /// one slice, where α_{a,o} holds values (or it is over every state), so off_slice_ is a safeguard,
  /// never a value used.
  alpha_vector backup_over_slice(action_index a, std::uint32_t slice) {
    alpha_vector alpha;
    alpha.action = a;
    alpha.observed_state = slice == no_slice ? no_observed_state : slice;
    const auto& slice_of = slices_->slice_of;
    const auto& local_of = slices_->local_of;
    const auto alpha_at = [&](observation_index o, state_index s2) {
      const auto& v = alphas_[alpha_for_obs_[o]];
      if (v.observed_state == no_observed_state) return v.values[s2];
      return slice_of[s2] == v.observed_state ? v.values[local_of[s2]] : off_slice_;
    };
    if (slice == no_slice)
      backup_alpha_values(m_, a, detail::all_states{m_.num_states()}, alpha_at, scratch_, alpha.values);
    else
      backup_alpha_values(m_, a, slices_->members[slice], alpha_at, scratch_, alpha.values);
    return alpha;
  }

  const M& m_;
  std::vector<alpha_vector> alphas_;
  std::vector<plan> plans_;  ///< per vector
  std::shared_ptr<const state_slices> slices_;  ///< null: vectors over every state
  real off_slice_ = 0.0;                        ///< a vector's worth off its slice: min R / (1 − γ)
  real delta_, prune_growth_;
  std::vector<std::vector<std::uint32_t>> slice_alphas_;  ///< per slice, the vectors kept on it
  std::vector<std::uint32_t> global_alphas_;              ///< the vectors over every state
  chunked_vector<cache> caches_;                          ///< per tree node
  std::uint32_t epoch_ = 0;                               ///< counts prunes: cached values older are stale
  std::size_t prune_at_ = 0;
  std::size_t continuations_ = 0;  ///< vectors kept for the plans of others, not scanned
  std::vector<std::uint32_t> alpha_for_obs_;
  std::vector<real> w_;
  alpha_backup_scratch scratch_;
};

}  // namespace dtplan::detail
