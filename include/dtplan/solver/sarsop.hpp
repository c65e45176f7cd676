#pragma once
/// \file
/// `solve(sarsop{...}, m)`: a point-based POMDP solver after SARSOP (Kurniawati, Hsu
/// and Lee, RSS 2008), with a sound lower and a sound upper bound at b0.
///
/// - Bounds: the lower bound is a set Γ of alpha vectors, started from the blind
///   policies; every vector added is the value of a conditional plan, so
///   L(b) = max_α α·b ≤ V*(b). The upper bound is the sawtooth over points backed up
///   from the FIB corner values (and min'ed with FIB itself).
/// - Sampling: trials descend from b0 in a belief tree, choosing the action with the
///   largest upper Q value and the observation with the largest weighted excess
///   uncertainty P(o|b,a)·[U(τ) − L(τ) − ε γ^{-(t+1)}]; a trial stops at depth t when
///   U(b) − L(b) ≤ ε γ^{-t} or by SARSOP's selective-deepening rule with the target
///   levels L′, U′ propagated down the path (predicted value V̂ = U(b): no binning
///   predictor). ε is `trial_improvement` × the current gap at b0 (as in APPL/ZMDP).
/// - Backups of both bounds at every node of the path, deepest first.
/// - Pruning: alpha vectors that are not the best at any expanded belief, nor at a child of one
///   under its best lower-bound action (with `delta` > 0: that are δ-dominated at every expanded
///   belief) are removed when Γ has grown by `prune_growth`; dominated sawtooth points likewise.
///   The children count because their best vectors are what the backups at their parents combine:
///   pruning by the expanded beliefs alone stalled the lower bound (aloha.10 at 531.99 where SARSOP
///   reaches 535.04); keeping every leaf's best vector too grew Γ and slowed RockSample.
/// - Mixed observability: when every observation pins down a slice of the states (the values of a
///   POMDPX file's fully observed variables, found from O alone by `observation_slices`), every
///   belief after the first step lies in one slice, and a vector backed up there is kept on that
///   slice only (worth min R / (1 − γ) off it, so still a lower bound everywhere), as are the
///   sawtooth points: a backup costs the slice's rows, not |S|, and Γ's memory falls by the number
///   of slices. Beliefs that span slices (b0 may) get vectors over every state.
/// - Undiscounted models (γ = 1) with an absorbing goal start from the bounds of
///   `undiscounted_pomdp.hpp` (blind policies that absorb, FIB iterated down from the MDP's V*);
///   the others are refused with the reason (`require_finite_total_reward`).
/// - Stops when U(b0) − L(b0) ≤ precision (`gap_reached`), or at the time or trial
///   limit with the best bounds so far (`time_limit`, `iteration_limit`).
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/state_slices.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/point_based_backup.hpp>
#include <dtplan/solver/point_based_result.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/sawtooth_bound.hpp>
#include <dtplan/solver/undiscounted_pomdp.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <deque>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace dtplan {

/// Options of the SARSOP-like solver.
struct sarsop {
  real precision = 1e-3;                  ///< target gap U(b0) − L(b0), SARSOP's default
  double timeout_s = std::numeric_limits<double>::infinity();  ///< time limit, initial bounds included
  bool cpu_time = false;                  ///< measure timeout_s, time_s and progress in process CPU time (std::clock), as SARSOP does; default wall clock
  stop_criteria stop{};                   ///< further limits (trials via iteration_limit); composes with the above
  real trial_improvement = 0.5;           ///< ε of a trial as a fraction of the current gap at b0
  real prune_growth = 1.5;                ///< prune Γ once it has grown by this factor since the last prune
  /// δ of SARSOP's δ-dominance pruning: a vector survives a prune when, at some sampled belief b, the
  /// vector best at b does not dominate it on the whole L1 ball of radius δ around b; 0 keeps only the
  /// vectors best at some sampled belief.
  real delta = 0.0;
  std::size_t max_depth = 2000;           ///< trials never go deeper
  /// With γ = 1 the trial's gap target ε γ^{-t} would not grow with depth, and trials would run to
  /// max_depth along beliefs that converge but never repeat; ε ρ^{-t} with this ρ stops them (a
  /// sampling heuristic only: the bounds stay sound whatever it is).
  real undiscounted_depth_factor = 0.95;
  /// Memory for the beliefs of nodes never expanded (most of the tree: |A|·|O| children per
  /// expanded node). Beyond it, the leaf beliefs a trial creates or recomputes are dropped when the
  /// trial ends and recomputed from their parent's when a backup needs them: memory stays near
  /// this plus the expanded beliefs, for the recomputation time. Infinity keeps every belief; the
  /// bounds do not depend on it.
  double leaf_belief_budget_mb = 64.0;
  double progress_interval_s = 1.0;       ///< seconds between progress reports (stage "sarsop")
  progress_callback progress{};
  bound_options bounds{};                 ///< for the blind, QMDP and FIB initial bounds
  /// `automatic`: vectors and points per slice when `observation_slices` finds more than one
  /// (discounted models); `off`: over every state, as on a model without such structure.
  enum class observability : std::uint8_t { automatic, off } mixed_observability = observability::automatic;
  /// Slices to use instead of those `automatic` finds (e.g. a POMDPX file's observed values, so
  /// that slice ids are APPL obsValues); checked against the model (`check_slices`).
  std::shared_ptr<const state_slices> slices{};
};

/// A SARSOP-style progress line: time, trials, backups, L, U, gap, #alpha vectors, #beliefs.
[[nodiscard]] inline std::string sarsop_progress_line(const progress_report& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, " %-8.2f %-8zu %-9zu %-12.6g %-12.6g %-12.6g %-8zu %-8zu", r.elapsed_s,
                r.iteration, r.backups, r.lower, r.upper, r.upper - r.lower, r.size, r.points);
  return buf;
}
/// The header above `sarsop_progress_line`s.
[[nodiscard]] inline std::string sarsop_progress_header() {
  return " Time     #Trial   #Backup   LBound       UBound       Precision    #Alphas  #Beliefs";
}

namespace detail {

/// Seconds since construction, of wall-clock or process CPU time.
class solver_clock {
 public:
  explicit solver_clock(bool cpu) : cpu_(cpu), start_cpu_(std::clock()) {}
  [[nodiscard]] double seconds() const {
    return cpu_ ? static_cast<double>(std::clock() - start_cpu_) / CLOCKS_PER_SEC : wall_.seconds();
  }

 private:
  bool cpu_;
  std::clock_t start_cpu_;
  stopwatch wall_;
};

/// The solver state of one SARSOP run: belief tree, Γ, sawtooth bound.
template <TabularPomdp M>
class sarsop_engine {
 public:
  sarsop_engine(const sarsop& opt, const M& m)
      : opt_(opt), m_(m), updater_(m), gamma_(m.discount()), w_(m.num_states()), alpha_for_obs_(m.num_observations()),
        qu_(m.num_actions()) {}

  point_based_result run() {
    const solver_clock clock(opt_.cpu_time);
    const stop_criteria stop = opt_.stop | time_limit{opt_.timeout_s};
    gamma_ = m_.discount();
    q_bound fib;
    if (gamma_ < 1.0) {
      alphas_ = blind_lower_bound(m_, opt_.bounds);
      fib = fib_upper_bound(m_, opt_.bounds);
    } else {
      const auto goal = require_finite_total_reward(m_, "SARSOP");
      alphas_ = undiscounted_blind_lower_bound(m_, goal);
      fib = undiscounted_fib_bound(m_, undiscounted_qmdp_bound(m_, goal, opt_.bounds.max_iterations), opt_.bounds);
      if (!fib.sound)
        throw error({.message = "SARSOP: the undiscounted QMDP bound's policy iteration stopped at its cap of " +
                                std::to_string(opt_.bounds.max_iterations) + " steps, so it is no upper bound",
                     .hint = "raise sarsop::bounds.max_iterations"});
    }
    auto corners = fib.state_values();
    upper_ = sawtooth_bound(std::move(corners), std::move(fib));
    setup_slices();
    for (std::uint32_t k = 0; k < alphas_.size(); ++k) file_alpha(k);
    root_ = node_for(initial_belief(m_));
    prune_at_ = std::max<std::size_t>(64, static_cast<std::size_t>(alphas_.size() * opt_.prune_growth));
    upper_prune_at_ = 256;

    point_based_result out;
    double next_report = 0.0;
    std::size_t stalled = 0;
    real last_l = lower(root_), last_u = upper(root_);
    while (true) {
      const real l = lower(root_), u = upper(root_);
      const double t = clock.seconds();
      if (opt_.progress && t >= next_report) {
        report(t, l, u);
        next_report = t + opt_.progress_interval_s;
      }
      if (u - l <= opt_.precision) {
        out.status = solver_status::gap_reached;
        break;
      }
      if (auto s = stop.reached(trials_, t, u - l)) {
        out.status = *s;
        break;
      }
      if (l > last_l || u < last_u) stalled = 0, last_l = l, last_u = u;
      // Round-off can leave a gap that no backup closes; stop rather than spin.
      if (++stalled > 20000) {
        out.status = solver_status::iteration_limit;
        break;
      }
      trial(u - l, clock);
      ++trials_;
      if (alphas_.size() >= prune_at_) prune_alphas();
      if (upper_.num_points() >= upper_prune_at_) {
        upper_.prune();
        upper_prune_at_ = std::max<std::size_t>(256, 2 * upper_.num_points());
      }
    }
    out.lower = lower(root_);
    out.upper = upper(root_);
    out.time_s = clock.seconds();
    if (opt_.progress) report(out.time_s, out.lower, out.upper);
    out.iterations = trials_;
    out.backups = backups_;
    out.beliefs = expanded_;
    out.upper_points = upper_.num_points();
    out.policy = sliced() ? alpha_vector_policy(std::move(alphas_), slices_, off_slice_)
                          : alpha_vector_policy(std::move(alphas_));
    out.slices = sliced() ? slices_->num_slices() : 1;
    return out;
  }

 private:
  struct child {
    observation_index observation;
    real probability;
    std::uint32_t node;
  };
  struct branch {
    real reward = 0.0;  ///< R(b, a)
    std::vector<child> children;
  };
  static constexpr std::uint32_t no_parent = ~std::uint32_t{0};
  struct node {
    belief b;                     ///< empty while dropped (past `leaf_belief_budget_mb`): see belief_of
    std::uint32_t parent = no_parent;  ///< the expanded node it was first reached from, by (action, observation)
    action_index via_action = 0;
    observation_index via_observation = 0;
    std::vector<branch> branches;  ///< per action, once expanded
    real lower = 0.0, upper = 0.0;
    std::uint32_t slice = no_slice;  ///< the slice holding the belief (no_slice: several, or unsliced)
    std::uint64_t lower_epoch = ~std::uint64_t{0};
    std::uint32_t lower_checked = 0;   ///< vectors of the node's slice scanned in this epoch
    std::uint32_t global_checked = 0;  ///< vectors over every state scanned in this epoch
    std::uint32_t best_alpha = 0;
    std::uint32_t best_global = 0;     ///< the best vector over every state (the backup's fallback)
    real global_lower = 0.0;           ///< its value here
    std::uint32_t lower_action = ~std::uint32_t{0};  ///< the action of the last lower backup here
    std::uint64_t upper_epoch = ~std::uint64_t{0};
    std::size_t upper_checked = 0;  ///< sawtooth points [0 .. upper_checked) folded in this epoch
  };

  void report(double t, real l, real u) {
    progress_report r;
    r.stage = "sarsop";
    r.iteration = trials_;
    r.elapsed_s = t;
    r.lower = l;
    r.upper = u;
    r.residual = u - l;
    r.size = alphas_.size();
    r.backups = backups_;
    r.points = expanded_;
    opt_.progress(r);
  }

  static std::uint64_t hash_belief(const belief& b) {
    std::uint64_t h = 1469598103934665603ull;
    for (auto [s, p] : b) {
      h = (h ^ s) * 1099511628211ull;
      h = (h ^ static_cast<std::uint64_t>(std::llround(p * 1e9))) * 1099511628211ull;
    }
    return h;
  }
  static bool same_belief(const belief& a, const belief& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a.index(k) != b.index(k) || std::abs(a.probability(k) - b.probability(k)) > 1e-12) return false;
    return true;
  }

  std::uint32_t node_for(belief b, std::uint32_t parent = no_parent, action_index a = 0, observation_index o = 0) {
    const auto h = hash_belief(b);
    auto& bucket = index_[h];
    for (auto id : bucket)
      if (same_belief(belief_of(id), b)) return id;
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(node{});
    nodes_.back().b = std::move(b);
    nodes_.back().parent = parent;
    nodes_.back().via_action = a;
    nodes_.back().via_observation = o;
    if (sliced()) nodes_.back().slice = slices_->slice_of_support(nodes_.back().b);
    note_materialised(id);
    bucket.push_back(id);
    return id;
  }

  /// The node's belief, recomputed from its parent's when it was dropped (parents are expanded
  /// nodes, whose beliefs are kept).
  const belief& belief_of(std::uint32_t id) {
    node& n = nodes_[id];
    if (!n.b.empty() || n.parent == no_parent) return n.b;
    auto b = updater_.try_update(nodes_[n.parent].b, n.via_action, n.via_observation);
    if (!b) throw error("SARSOP: a dropped belief could not be recomputed from its parent (rounding?)");
    n.b = std::move(*b);
    note_materialised(id);
    return n.b;
  }

  /// Recomputes, with one belief update of the parent, the dropped beliefs among a branch's children.
  void materialise_branch(std::uint32_t id, std::size_t a) {
    if (!dropping_) return;
    const branch& br = nodes_[id].branches[a];
    bool missing = false;
    for (const auto& c : br.children) missing = missing || nodes_[c.node].b.empty();
    if (!missing) return;
    updater_.successors(nodes_[id].b, static_cast<action_index>(a), successors_);
    std::size_t k = 0;
    for (const auto& c : br.children) {
      while (k < successors_.size() && successors_[k].observation < c.observation) ++k;
      node& n = nodes_[c.node];
      if (n.b.empty() && k < successors_.size() && successors_[k].observation == c.observation) {
        n.b = std::move(successors_[k].next);
        note_materialised(c.node);
      }
    }
  }

  static double belief_bytes(const belief& b) {
    return static_cast<double>(b.size() * (sizeof(state_index) + sizeof(real)));
  }
  void note_materialised(std::uint32_t id) {
    if (!std::isfinite(opt_.leaf_belief_budget_mb)) return;
    materialised_.push_back(id);
    held_bytes_ += belief_bytes(nodes_[id].b);
  }

  /// Once the leaf beliefs held exceed the budget (and from then on): drops those this trial
  /// created or recomputed, except the expanded nodes'. Before that, they are kept for good.
  void drop_leaf_beliefs() {
    if (!dropping_ && held_bytes_ > opt_.leaf_belief_budget_mb * 1048576.0) dropping_ = true;
    if (dropping_)
      for (std::uint32_t id : materialised_) {
        node& n = nodes_[id];
        if (n.branches.empty() && n.parent != no_parent && !n.b.empty()) {
          held_bytes_ -= belief_bytes(n.b);
          n.b = belief{};  // frees the storage
        }
      }
    materialised_.clear();
  }

  real lower(std::uint32_t id) {
    node& n = nodes_[id];
    if (n.lower_epoch != epoch_) {
      n.lower_epoch = epoch_;
      n.lower_checked = n.global_checked = 0;
      n.lower = -std::numeric_limits<real>::infinity();
    }
    const std::vector<std::uint32_t>* local = n.slice == no_slice ? nullptr : &slice_alphas_[n.slice];
    const bool stale = n.global_checked < global_alphas_.size() || (local && n.lower_checked < local->size());
    if (!stale) return n.lower;
    const belief& b = belief_of(id);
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
      for (std::size_t k = n.lower_checked; k < local->size(); ++k) {
        const std::uint32_t j = (*local)[k];
        const auto& values = alphas_[j].values;
        real v = 0.0;
        for (auto [s, p] : b) v += p * values[where[s]];
        if (v > n.lower) n.lower = v, n.best_alpha = j;
      }
      n.lower_checked = static_cast<std::uint32_t>(local->size());
    }
    return n.lower;
  }

  // Points are only appended between epochs, so a cached U(b) folds in the new ones only.
  real upper(std::uint32_t id) {
    node& n = nodes_[id];
    const std::size_t g = group_of(n);
    if (n.upper_epoch != upper_.epoch() || n.upper_checked < upper_.num_points(g)) (void)belief_of(id);
    if (n.upper_epoch != upper_.epoch()) {
      n.upper = upper_.base_value(n.b);
      n.upper_epoch = upper_.epoch();
      n.upper_checked = 0;
    }
    if (n.upper_checked < upper_.num_points(g)) {
      n.upper = std::min(n.upper, upper_.points_value(n.b, n.upper_checked, g));
      n.upper_checked = upper_.num_points(g);
    }
    return n.upper;
  }

  void expand(std::uint32_t id) {
    if (!nodes_[id].branches.empty()) return;
    (void)belief_of(id);
    ++expanded_;
    const std::size_t na = m_.num_actions();
    std::vector<branch> branches(na);
    for (std::size_t a = 0; a < na; ++a) {
      real r = 0.0;
      for (auto [s, p] : nodes_[id].b) r += p * m_.reward(s, static_cast<action_index>(a));
      branches[a].reward = r;
      updater_.successors(nodes_[id].b, static_cast<action_index>(a), successors_);
      for (auto& sc : successors_) {
        const auto c = node_for(std::move(sc.next), id, static_cast<action_index>(a), sc.observation);
        branches[a].children.push_back({sc.observation, sc.probability, c});
      }
    }
    nodes_[id].branches = std::move(branches);
  }

  /// Q(b, a) under one bound: the branch's reward plus γ times its children's bound values.
  template <class Bound>
  real q_value(std::uint32_t id, std::size_t a, Bound bound_of) {
    materialise_branch(id, a);
    const branch& br = nodes_[id].branches[a];
    real v = 0.0;
    for (const auto& c : br.children) v += c.probability * bound_of(c.node);
    return br.reward + gamma_ * v;
  }
  real q_lower(std::uint32_t id, std::size_t a) {
    return q_value(id, a, [this](std::uint32_t c) { return lower(c); });
  }
  real q_upper(std::uint32_t id, std::size_t a) {
    return q_value(id, a, [this](std::uint32_t c) { return upper(c); });
  }

  /// One trial; a long one stops descending, and backing up, at the time limit (a partial trial
  /// leaves both bounds sound).
  void trial(real root_gap, const solver_clock& clock) {
    const real eps = opt_.trial_improvement * root_gap;
    path_.clear();
    std::uint32_t id = root_;
    real target_l = lower(root_);
    real target_u = target_l + eps;
    real scale = 1.0;  // γ^{-t} (ρ^{-t} when γ = 1)
    for (std::size_t t = 0;; ++t) {
      const real l = lower(id), u = upper(id);
      if (u - l <= eps * scale) break;
      if (t > 0 && u <= target_l && u <= std::max(target_u, l + eps * scale)) break;
      if (t >= opt_.max_depth || (t % 8 == 7 && clock.seconds() >= opt_.timeout_s)) break;
      expand(id);
      const std::size_t na = m_.num_actions();
      std::size_t best_a = 0;
      real best_qu = -std::numeric_limits<real>::infinity();
      for (std::size_t a = 0; a < na; ++a) {
        const real qu = q_upper(id, a);
        qu_[a] = qu;
        if (qu > best_qu) best_qu = qu, best_a = a;
      }
      const real best_ql = best_q_lower(id).second;
      const real l2 = std::max(target_l, best_ql);
      const real u2 = std::max(target_u, best_ql + eps * scale);
      const branch& br = nodes_[id].branches[best_a];
      if (br.children.empty()) break;
      std::size_t best_o = 0;
      real best_excess = -std::numeric_limits<real>::infinity();
      for (std::size_t k = 0; k < br.children.size(); ++k) {
        const auto& c = br.children[k];
        const real x = c.probability * (upper(c.node) - lower(c.node) - eps * scale / gamma_);
        if (x > best_excess) best_excess = x, best_o = k;
      }
      path_.push_back(id);
      real others_l = 0.0, others_u = 0.0;
      for (std::size_t k = 0; k < br.children.size(); ++k)
        if (k != best_o) {
          others_l += br.children[k].probability * lower(br.children[k].node);
          others_u += br.children[k].probability * upper(br.children[k].node);
        }
      const real p = br.children[best_o].probability;
      target_l = (l2 - br.reward - gamma_ * others_l) / (gamma_ * p);
      target_u = (u2 - br.reward - gamma_ * others_u) / (gamma_ * p);
      id = br.children[best_o].node;
      scale /= gamma_ < 1.0 ? gamma_ : opt_.undiscounted_depth_factor;
    }
    for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
      if (backups_ % 8 == 7 && clock.seconds() >= opt_.timeout_s) break;
      backup_lower(*it);
      backup_upper(*it);
      ++backups_;
    }
    drop_leaf_beliefs();
  }

  /// max_a Q_L(b, a) and its action. Q_L(b, a) ≤ Q_U(b, a), so actions are tried by decreasing Q_U
  /// and the search stops at the first whose Q_U cannot beat the best Q_L: the children of the others
  /// are not brought up to date with Γ, which is most of the cost of a backup.
  /// Precondition: qu_ holds Q_U(b, ·) of this node.
  std::pair<std::size_t, real> best_q_lower(std::uint32_t id) {
    const std::size_t na = m_.num_actions();
    order_.resize(na);
    for (std::size_t a = 0; a < na; ++a) order_[a] = static_cast<std::uint32_t>(a);
    std::sort(order_.begin(), order_.end(), [&](std::uint32_t x, std::uint32_t y) { return qu_[x] > qu_[y]; });
    std::size_t best_a = order_[0];
    real best_v = -std::numeric_limits<real>::infinity();
    for (std::uint32_t a : order_) {
      if (qu_[a] <= best_v) break;
      const real v = q_lower(id, a);
      if (v > best_v) best_v = v, best_a = a;
    }
    return {best_a, best_v};
  }

  /// Adds the best one-step-lookahead alpha vector at the node when it raises L there.
  void backup_lower(std::uint32_t id) {
    expand(id);
    const std::size_t na = m_.num_actions();
    const real current = lower(id);
    for (std::size_t a = 0; a < na; ++a) qu_[a] = q_upper(id, a);
    const auto [best_a, best_v] = best_q_lower(id);
    nodes_[id].lower_action = static_cast<std::uint32_t>(best_a);
    if (!(best_v > current + 1e-12 * (1.0 + std::abs(current)))) return;
    // α_{a,o}: the best vector at each successor; at impossible observations any vector
    // will do (it weighs only states outside the support), so take the one best at b.
    const auto a = static_cast<action_index>(best_a);
    // Over slices, the vector best at b may hold values on b's slice only, so the fallback is the
    // best vector over every state.
    std::fill(alpha_for_obs_.begin(), alpha_for_obs_.end(), sliced() ? nodes_[id].best_global : nodes_[id].best_alpha);
    for (const auto& c : nodes_[id].branches[best_a].children) {
      (void)lower(c.node);
      alpha_for_obs_[c.observation] = nodes_[c.node].best_alpha;
    }
    alpha_vector alpha = sliced() ? backup_over_slice(a, nodes_[id].slice) : backup_alpha_vector(m_, a, alphas_, alpha_for_obs_, w_);
    alphas_.push_back(std::move(alpha));
    file_alpha(static_cast<std::uint32_t>(alphas_.size() - 1));
  }

  /// α_a over the states of `slice` (every state for no_slice): R(s, a) + γ Σ_s′ T(s′|s,a) Σ_o
  /// O(o|a,s′) α_{a,o}(s′). An observation's successors lie in one slice, where α_{a,o} holds
  /// values (or it is over every state), so off_slice_ is a safeguard, never a value used.
  alpha_vector backup_over_slice(action_index a, std::uint32_t slice) {
    alpha_vector alpha;
    alpha.action = a;
    alpha.observed_state = slice == no_slice ? no_observed_state : slice;
    const auto& slice_of = slices_->slice_of;
    const auto& local_of = slices_->local_of;
    const auto value_at = [&](std::uint32_t k, state_index s2) {
      const auto& v = alphas_[k];
      if (v.observed_state == no_observed_state) return v.values[s2];
      return slice_of[s2] == v.observed_state ? v.values[local_of[s2]] : off_slice_;
    };
    const auto entry = [&](state_index s) {
      real x = 0.0;
      for (auto [s2, t] : m_.transition(s, a)) {
        real y = 0.0;
        for (auto [o, q] : m_.observation(a, s2)) y += q * value_at(alpha_for_obs_[o], s2);
        x += t * y;
      }
      return m_.reward(s, a) + gamma_ * x;
    };
    if (slice == no_slice) {
      alpha.values.resize(m_.num_states());
      for (state_index s = 0; s < m_.num_states(); ++s) alpha.values[s] = entry(s);
    } else {
      const auto& members = slices_->members[slice];
      alpha.values.resize(members.size());
      for (std::size_t i = 0; i < members.size(); ++i) alpha.values[i] = entry(members[i]);
    }
    return alpha;
  }

  [[nodiscard]] bool sliced() const noexcept { return slices_ != nullptr; }
  [[nodiscard]] std::size_t group_of(const node& n) const noexcept { return n.slice == no_slice ? 0 : n.slice + 1; }

  /// Finds (or takes) the slices; keeps them when there is more than one and γ < 1 (off a slice a
  /// vector is worth min R / (1 − γ), which an undiscounted model does not bound).
  void setup_slices() {
    if (opt_.mixed_observability == sarsop::observability::off || !(gamma_ < 1.0)) return;
    std::shared_ptr<const state_slices> found = opt_.slices;
    if (found) check_slices(m_, *found);
    else found = std::make_shared<const state_slices>(observation_slices(m_));
    if (found->num_slices() < 2) return;
    slices_ = std::move(found);
    off_slice_ = worst_plan_value(m_);
    slice_alphas_.assign(slices_->num_slices(), {});
    upper_.set_groups(slices_->num_slices() + 1);
  }

  /// Lists vector k under its slice (or as over every state).
  void file_alpha(std::uint32_t k) {
    const auto c = alphas_[k].observed_state;
    if (c == no_observed_state) global_alphas_.push_back(k);
    else slice_alphas_[c].push_back(k);
  }

  /// Precondition: backup_lower(id) just ran, so qu_ holds Q_U(b, ·) (adding alpha vectors leaves U alone).
  void backup_upper(std::uint32_t id) {
    real best = -std::numeric_limits<real>::infinity();
    for (std::size_t a = 0; a < m_.num_actions(); ++a) best = std::max(best, qu_[a]);
    if (best < upper(id) - 1e-12 * (1.0 + std::abs(best)))
      (void)upper_.add(nodes_[id].b, best, 1e-12, group_of(nodes_[id]));
  }

  /// Keeps the vectors that are best at some expanded belief (and the root's) or, as last computed,
  /// at a child under its best lower-bound action, and with δ > 0 those
  /// not δ-dominated there: α_best dominates α on the ball {b′ : ‖b′ − b‖₁ ≤ δ} when
  /// (α_best − α)·b ≥ δ/2 · span(α_best − α), since moving δ/2 of mass changes the difference by at
  /// most that. span(α_best − α) ≤ span(α_best) + span(α) screens most pairs without an O(|S|) pass.
  void prune_alphas() {
    const std::size_t k = alphas_.size();
    std::vector<unsigned char> used(k, 0);
    const real delta = opt_.delta;
    std::vector<real> hi, lo;
    if (delta > 0.0) {
      hi.resize(k), lo.resize(k);
      for (std::size_t j = 0; j < k; ++j) {
        const auto [mn, mx] = std::minmax_element(alphas_[j].values.begin(), alphas_[j].values.end());
        lo[j] = *mn, hi[j] = *mx;
      }
    }
    for (std::uint32_t id = 0; id < nodes_.size(); ++id) {
      if (nodes_[id].branches.empty() && id != root_) continue;
      // The children's best vectors under the node's best action are what its backups combine:
      // keep them too (as last computed: valid in this epoch, best among the vectors each has seen).
      if (nodes_[id].lower_action < nodes_[id].branches.size())
        for (const auto& c : nodes_[id].branches[nodes_[id].lower_action].children) {
          const node& n = nodes_[c.node];
          if (n.lower_epoch == epoch_ && n.global_checked > 0) used[n.best_alpha] = 1;
        }
      const real l = lower(id);
      const std::uint32_t best = nodes_[id].best_alpha;
      used[best] = 1;
      used[nodes_[id].best_global] = 1;  // over slices, the backups' fallback: one such vector always stays
      if (!(delta > 0.0)) continue;
      const auto& vb = alphas_[best].values;
      for (std::size_t j = 0; j < k; ++j) {
        if (used[j] || alphas_[j].observed_state != alphas_[best].observed_state) continue;
        const real margin = l - alphas_[j].dot(nodes_[id].b);
        if (margin >= 0.5 * delta * ((hi[best] - lo[best]) + (hi[j] - lo[j]))) continue;
        const auto& vj = alphas_[j].values;
        real dmin = std::numeric_limits<real>::infinity(), dmax = -dmin;
        for (std::size_t s = 0; s < vj.size(); ++s) {
          const real d = vb[s] - vj[s];
          dmin = std::min(dmin, d), dmax = std::max(dmax, d);
        }
        if (margin < 0.5 * delta * (dmax - dmin)) used[j] = 1;
      }
    }
    std::vector<alpha_vector> kept;
    for (std::size_t j = 0; j < k; ++j)
      if (used[j]) kept.push_back(std::move(alphas_[j]));
    alphas_ = std::move(kept);
    global_alphas_.clear();
    for (auto& list : slice_alphas_) list.clear();
    for (std::uint32_t j = 0; j < alphas_.size(); ++j) file_alpha(j);
    ++epoch_;
    prune_at_ = std::max<std::size_t>(64, static_cast<std::size_t>(alphas_.size() * opt_.prune_growth));
  }

  const sarsop& opt_;
  const M& m_;
  belief_updater<M> updater_;
  real gamma_;
  std::vector<alpha_vector> alphas_;
  std::shared_ptr<const state_slices> slices_;      ///< null: vectors over every state
  real off_slice_ = 0.0;                            ///< a vector's worth off its slice: min R / (1 − γ)
  std::vector<std::vector<std::uint32_t>> slice_alphas_;  ///< per slice, the vectors kept on it
  std::vector<std::uint32_t> global_alphas_;        ///< the vectors over every state
  sawtooth_bound upper_;
  std::deque<node> nodes_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> index_;
  std::uint32_t root_ = 0;
  std::uint64_t epoch_ = 0;
  std::size_t trials_ = 0, backups_ = 0, expanded_ = 0, prune_at_ = 0, upper_prune_at_ = 0;
  std::vector<std::uint32_t> path_;
  std::vector<belief_successor> successors_;
  std::vector<real> w_;
  std::vector<std::uint32_t> alpha_for_obs_;
  std::vector<real> qu_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> materialised_;  ///< beliefs present now that drop_leaf_beliefs may drop
  double held_bytes_ = 0.0;  ///< bytes of the beliefs counted by note_materialised and not dropped
  bool dropping_ = false;
};

}  // namespace detail

/// Solves a discounted tabular POMDP from its start belief with SARSOP-like sampling.
/// \tparam M a `TabularPomdp` (e.g. `sparse_pomdp`).
/// \returns the alpha-vector policy, L(b0) ≤ V*(b0) ≤ U(b0), and why it stopped.
/// With γ = 1 it solves models whose absorbing goal makes the total reward finite, with the bounds
/// of `undiscounted_pomdp.hpp`, and throws `error` saying why for the others.
/// Complexity per trial step: O(|A|·|O|·(|Γ| + #points)·nnz(b)) for the bounds at the
/// children, plus O(nnz(T_a) + nnz(O_a)) per alpha vector built.
template <TabularPomdp M>
[[nodiscard]] point_based_result solve(const sarsop& opt, const M& m) {
  detail::sarsop_engine<M> engine(opt, m);
  return engine.run();
}

}  // namespace dtplan
