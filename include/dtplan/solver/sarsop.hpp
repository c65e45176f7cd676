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
/// - Layout: the belief tree (nodes, beliefs, the index) is `sarsop/belief_tree.hpp`, Γ with its
///   backup and pruning `sarsop/lower_bound_set.hpp`; this file holds the options, the trial and the
///   upper bound's cache.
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
#include <dtplan/solver/point_based_result.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/sarsop/belief_tree.hpp>
#include <dtplan/solver/sarsop/lower_bound_set.hpp>
#include <dtplan/solver/sawtooth_bound.hpp>
#include <dtplan/solver/undiscounted_pomdp.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <optional>
#include <string>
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
  /// bounds do not depend on it. 16 MB: recomputing a dropped belief is one update of its parent's,
  /// cheap beside the bound evaluations a trial does at it (trials per CPU second within noise of
  /// 64 MB's on Hallway, TagAvoid and RockSample_5_5, at half the peak memory on Hallway).
  double leaf_belief_budget_mb = 16.0;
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

/// The solver state of one SARSOP run: the trials over the belief tree, with Γ below and the
/// sawtooth bound above.
template <TabularPomdp M>
class sarsop_engine {
 public:
  sarsop_engine(const sarsop& opt, const M& m) : opt_(opt), m_(m), gamma_(m.discount()), qu_(m.num_actions()) {}

  point_based_result run() {
    const solver_clock clock(opt_.cpu_time);
    const stop_criteria stop = opt_.stop | time_limit{opt_.timeout_s};
    gamma_ = m_.discount();
    std::vector<alpha_vector> blind;
    q_bound fib;
    if (gamma_ < 1.0) {
      blind = blind_lower_bound(m_, opt_.bounds);
      fib = fib_upper_bound(m_, opt_.bounds);
    } else {
      const auto goal = require_finite_total_reward(m_, "SARSOP");
      blind = undiscounted_blind_lower_bound(m_, goal);
      fib = undiscounted_fib_bound(m_, undiscounted_qmdp_bound(m_, goal, opt_.bounds.max_iterations), opt_.bounds);
      if (!fib.sound)
        throw error({.message = "SARSOP: the undiscounted QMDP bound's policy iteration stopped at its cap of " +
                                std::to_string(opt_.bounds.max_iterations) + " steps, so it is no upper bound",
                     .hint = "raise sarsop::bounds.max_iterations"});
    }
    auto corners = fib.state_values();
    upper_ = sawtooth_bound(std::move(corners), std::move(fib));
    slices_ = find_slices();
    if (slices_) upper_.set_groups(slices_->num_slices() + 1);
    tree_.emplace(m_, opt_.leaf_belief_budget_mb, slices_.get());
    lower_.emplace(m_, std::move(blind), slices_, opt_.delta, opt_.prune_growth);
    root_ = tree_->node_for(initial_belief(m_));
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
      // A prune that would not end before the time limit is put off: it gains a run near its end
      // nothing, and the sawtooth one (quadratic in the points) took seconds on TagAvoid.
      const double now = clock.seconds();
      if (lower_->grown() && lower_prune_.fits(now, static_cast<double>(tree_->size()), stop.seconds)) {
        lower_->prune(*tree_, root_);
        lower_prune_.record(clock.seconds() - now, static_cast<double>(tree_->size()));
      }
      const auto points = static_cast<double>(upper_.num_points());
      if (upper_.num_points() >= upper_prune_at_ && upper_prune_.fits(now, points * points, stop.seconds)) {
        const double start = clock.seconds();
        upper_.prune();
        upper_prune_.record(clock.seconds() - start, points * points);
        upper_prune_at_ = std::max<std::size_t>(256, 2 * upper_.num_points());
      }
    }
    out.lower = lower(root_);
    out.upper = upper(root_);
    out.time_s = clock.seconds();
    if (opt_.progress) report(out.time_s, out.lower, out.upper);
    out.iterations = trials_;
    out.backups = backups_;
    out.beliefs = tree_->num_expanded();
    out.upper_points = upper_.num_points();
    out.slices = lower_->num_slices();
    // Γ's continuations get their values back in take_policy: free the tree and the sawtooth points
    // first, so that the run's peak memory is not their sum.
    tree_.reset();
    upper_ = sawtooth_bound{};
    upper_cache_ = chunked_vector<upper_cache>{};
    out.policy = lower_->take_policy();
    return out;
  }

 private:
  using tree = sarsop_belief_tree<M>;

  void report(double t, real l, real u) {
    progress_report r;
    r.stage = "sarsop";
    r.iteration = trials_;
    r.elapsed_s = t;
    r.lower = l;
    r.upper = u;
    r.residual = u - l;
    r.size = lower_->size();
    r.backups = backups_;
    r.points = tree_->num_expanded();
    opt_.progress(r);
  }

  /// The slices to keep vectors and points on: those given, or found, when there is more than one
  /// and γ < 1 (off a slice a vector is worth min R / (1 − γ), which an undiscounted model does not
  /// bound); null otherwise.
  [[nodiscard]] std::shared_ptr<const state_slices> find_slices() const {
    if (opt_.mixed_observability == sarsop::observability::off || !(gamma_ < 1.0)) return nullptr;
    std::shared_ptr<const state_slices> found = opt_.slices;
    if (found) check_slices(m_, *found);
    else found = std::make_shared<const state_slices>(observation_slices(m_));
    if (found->num_slices() < 2) return nullptr;
    return found;
  }

  real lower(std::uint32_t id) { return lower_->value(*tree_, id); }

  /// The sawtooth group of a node's points: its slice's, or 0 for beliefs over several slices.
  [[nodiscard]] std::size_t group_of(std::uint32_t id) const noexcept {
    return tree_->slice(id) == no_slice ? 0 : tree_->slice(id) + 1;
  }

  // Points are only appended between epochs, so a cached U(b) folds in the new ones only.
  real upper(std::uint32_t id) {
    while (upper_cache_.size() < tree_->size()) (void)upper_cache_.push_back(upper_cache{0.0, ~std::uint64_t{0}, 0});
    upper_cache& n = upper_cache_[id];
    const std::size_t g = group_of(id);
    const bool new_epoch = n.epoch != upper_.epoch();
    if (!new_epoch && n.checked >= upper_.num_points(g)) return n.value;
    const sparse_row_view b = tree_->belief_of(id);
    if (new_epoch) {
      n.value = upper_.base_value(b);
      n.epoch = upper_.epoch();
      n.checked = 0;
    }
    if (n.checked < upper_.num_points(g)) {
      n.value = std::min(n.value, upper_.points_value(b, n.checked, g));
      n.checked = static_cast<std::uint32_t>(upper_.num_points(g));
    }
    return n.value;
  }

  /// Q(b, a) under one bound: the branch's reward plus γ times its children's bound values.
  template <class Bound>
  real q_value(std::uint32_t id, std::size_t a, Bound bound_of) {
    tree_->materialise_branch(id, a);
    real v = 0.0;
    for (const auto& c : tree_->children(id, a)) v += c.probability * bound_of(c.node);
    return tree_->branch_of(id, a).reward + gamma_ * v;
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
      tree_->expand(id);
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
      const auto kids = tree_->children(id, best_a);
      if (kids.empty()) break;
      std::size_t best_o = 0;
      real best_excess = -std::numeric_limits<real>::infinity();
      for (std::size_t k = 0; k < kids.size(); ++k) {
        const real x = kids[k].probability * (upper(kids[k].node) - lower(kids[k].node) - eps * scale / gamma_);
        if (x > best_excess) best_excess = x, best_o = k;
      }
      path_.push_back(id);
      real others_l = 0.0, others_u = 0.0;
      for (std::size_t k = 0; k < kids.size(); ++k)
        if (k != best_o) {
          others_l += kids[k].probability * lower(kids[k].node);
          others_u += kids[k].probability * upper(kids[k].node);
        }
      const real p = kids[best_o].probability;
      const real reward = tree_->branch_of(id, best_a).reward;
      target_l = (l2 - reward - gamma_ * others_l) / (gamma_ * p);
      target_u = (u2 - reward - gamma_ * others_u) / (gamma_ * p);
      id = kids[best_o].node;
      scale /= gamma_ < 1.0 ? gamma_ : opt_.undiscounted_depth_factor;
    }
    for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
      if (backups_ % 8 == 7 && clock.seconds() >= opt_.timeout_s) break;
      backup_lower(*it);
      backup_upper(*it);
      ++backups_;
    }
    tree_->end_trial();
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
    tree_->expand(id);
    const std::size_t na = m_.num_actions();
    const real current = lower(id);
    for (std::size_t a = 0; a < na; ++a) qu_[a] = q_upper(id, a);
    const auto [best_a, best_v] = best_q_lower(id);
    lower_->note_action(*tree_, id, best_a);
    if (!(best_v > current + 1e-12 * (1.0 + std::abs(current)))) return;
    lower_->add_backup(*tree_, id, best_a);
  }

  /// Precondition: backup_lower(id) just ran, so qu_ holds Q_U(b, ·) (adding alpha vectors leaves U alone).
  void backup_upper(std::uint32_t id) {
    real best = -std::numeric_limits<real>::infinity();
    for (std::size_t a = 0; a < m_.num_actions(); ++a) best = std::max(best, qu_[a]);
    if (best < upper(id) - 1e-12 * (1.0 + std::abs(best)))
      (void)upper_.add(tree_->belief_of(id), best, 1e-12, group_of(id));
  }

  struct upper_cache {
    real value;
    std::uint64_t epoch;    ///< the sawtooth's epoch it was computed in
    std::uint32_t checked;  ///< points [0 .. checked) of the node's group folded in
  };

  const sarsop& opt_;
  const M& m_;
  real gamma_;
  std::shared_ptr<const state_slices> slices_;  ///< null: vectors and points over every state
  std::optional<tree> tree_;
  std::optional<sarsop_lower_bound<M>> lower_;
  sawtooth_bound upper_;
  chunked_vector<upper_cache> upper_cache_;  ///< per tree node
  std::uint32_t root_ = 0;
  /// The last prune's seconds per unit of what it scans, to tell whether the next ends in time.
  struct prune_cost {
    double seconds_per_unit = 0.0;
    [[nodiscard]] bool fits(double now, double units, double limit) const { return now + seconds_per_unit * units < limit; }
    void record(double seconds, double units) { seconds_per_unit = units > 0.0 ? seconds / units : 0.0; }
  };
  prune_cost lower_prune_, upper_prune_;
  std::size_t trials_ = 0, backups_ = 0, upper_prune_at_ = 0;
  std::vector<std::uint32_t> path_;
  std::vector<real> qu_;
  std::vector<std::uint32_t> order_;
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
