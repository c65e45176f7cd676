#pragma once
/// \file
/// `cartesian_controller<Chain>`: the paper's agent controller. A move asks for the
/// centre of the next workspace cell; inverse kinematics from the current joint vector
/// reaches for it; forward kinematics of the reached joint vector says which cell the
/// hand is in.
///
/// The controller's state is the workspace cell only, as the MDP needs. Each cell
/// carries one joint vector, computed once at construction (the reachability table):
/// IK towards the cell centre, warm-started from an already solved neighbour cell (so
/// neighbouring cells get neighbouring postures) and otherwise from `home`, with random
/// restarts. A cell is *reachable* when that IK reaches its centre within
/// `reach_tolerance`. A move from a cell starts from the cell's joint vector; when that
/// warm start fails on a reachable target, the target cell's posture is used instead,
/// so that a move to a reachable cell always arrives (as iKin's solver would).
///
/// Execution noise (optional): the reached hand position is perturbed by an isotropic
/// Gaussian of standard deviation `noise_sigma` (m), and the next-cell distribution is
/// its mass over the cells (integrated exactly per axis; the box's edge cells take the
/// tails beyond the box; offsets beyond `noise_cutoff` σ are dropped and the rest
/// renormalised).
#include <dtplan/controller/ideal_controller.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/discretise/uniform_grid.hpp>
#include <dtplan/kinematics/dh_chain.hpp>
#include <dtplan/kinematics/forward_kinematics.hpp>
#include <dtplan/kinematics/inverse_kinematics.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// Options of `cartesian_controller`.
struct cartesian_controller_options {
  edge_rule edge = edge_rule::clamp;  ///< what a move out of the workspace box does to the target cell
  real reach_tolerance = 1e-3;        ///< m: a cell is reachable when IK gets this close to its centre
  ik_options ik{.tolerance = 1e-5, .restarts = 0};  ///< the solve of one move (warm start, no restarts)
  std::size_t table_restarts = 10;    ///< random restarts when building the reachability table
  real noise_sigma = 0.0;             ///< m; 0 makes the controller deterministic
  real noise_cutoff = 3.0;            ///< in σ: the support of the noise per axis
};

/// What one move does (the deterministic part of `apply`).
template <std::size_t N>
struct cartesian_step {
  std::size_t target_cell = 0;           ///< the cell asked for (after the edge rule)
  typename dh_chain<N>::joint_vector q;  ///< the reached joint vector
  Eigen::Vector3d position;              ///< FK(q), root frame
  std::size_t reached_cell = 0;          ///< the cell of `position` (clamped into the box)
  bool converged = false;                ///< whether IK reached the target centre within reach_tolerance
};

/// The Cartesian controller over a kinematic chain.
///
/// \tparam Chain a `dh_chain<N>` (e.g. `icub_arm`), whose end effector moves the hand.
/// Construction: one IK solve per workspace cell. `apply`: one warm-started IK solve
/// (or a table look-up after `tabulate`). Thread-safe for concurrent `apply` calls
/// (const, no hidden caches) once constructed and tabulated.
template <class Chain>
  requires SerialChain<Chain>
class cartesian_controller {
 public:
  static constexpr std::size_t num_links = Chain::num_links;
  using state_type = std::size_t;
  using action_type = std::array<int, 3>;
  using joint_vector = typename Chain::joint_vector;

  /// Builds the reachability table. `workspace` is in the chain's root frame.
  /// Throws `error` for an empty workspace or invalid noise settings.
  cartesian_controller(Chain chain, uniform_grid<3> workspace, const joint_vector& home,
                       cartesian_controller_options options = {})
      : chain_(std::move(chain)), grid_(std::move(workspace)), edges_(grid_, options.edge), options_(options) {
    if (grid_.size() == 0)
      throw error({.message = "empty workspace", .expected = "a workspace grid with at least one cell"});
    if (!(options_.noise_sigma >= 0.0) || !(options_.noise_cutoff > 0.0) || !std::isfinite(options_.noise_sigma))
      throw error({.message = "invalid execution noise", .expected = "noise_sigma >= 0 and noise_cutoff > 0",
                   .found = std::to_string(options_.noise_sigma) + ", " + std::to_string(options_.noise_cutoff)});
    build_table(chain_.clamp(home));
  }

  [[nodiscard]] const Chain& chain() const noexcept { return chain_; }
  [[nodiscard]] const uniform_grid<3>& workspace() const noexcept { return grid_; }
  [[nodiscard]] const cartesian_controller_options& options() const noexcept { return options_; }
  [[nodiscard]] std::size_t num_states() const noexcept { return grid_.size(); }

  /// Whether IK reaches the centre of `cell` (within reach_tolerance).
  [[nodiscard]] bool reachable(state_type cell) const { return reachable_.at(cell); }
  /// The cells whose centre the arm cannot reach, in index order.
  [[nodiscard]] const std::vector<std::size_t>& unreachable_cells() const noexcept { return unreachable_; }
  /// The cached joint vector of `cell` (the closest found when unreachable).
  [[nodiscard]] const joint_vector& joints(state_type cell) const { return joints_.at(cell); }
  /// FK of the cached joint vector: where the hand is when the robot is "in" `cell`.
  [[nodiscard]] const Eigen::Vector3d& hand_position(state_type cell) const { return hand_.at(cell); }

  /// The deterministic part of a move: target cell, IK from the cell's joint vector, FK, reached cell.
  [[nodiscard]] cartesian_step<num_links> step(state_type cell, const action_type& move) const {
    const std::size_t target = edges_.next(cell, move);  // checks `cell`
    const auto c = grid_.representative(target);
    const Eigen::Vector3d x(c[0], c[1], c[2]);
    auto r = inverse_kinematics(chain_, x, joints_[cell], options_.ik);
    if (r.error > options_.reach_tolerance && reachable_[target]) {
      // The warm start fell into a local optimum (typically against a joint limit), but the
      // table knows a posture that reaches the target: a real Cartesian solver (iKin's
      // IPOPT with its rest posture) would find it, so the model does too.
      auto from_table = inverse_kinematics(chain_, x, joints_[target], options_.ik);
      if (from_table.error < r.error) r = from_table;
    }
    cartesian_step<num_links> s;
    s.target_cell = target;
    s.q = r.q;
    s.position = r.position;
    s.reached_cell = cell_of(r.position);
    s.converged = r.error <= options_.reach_tolerance;
    return s;
  }

  /// The distribution over next cells: one point (deterministic), or the Gaussian execution noise.
  [[nodiscard]] sparse_distribution apply(state_type cell, const action_type& move) const {
    if (auto it = table_.find(key(cell, move)); it != table_.end()) return it->second;
    return distribution_at(step(cell, move).position);
  }

  /// Precomputes `apply` for every cell and the given moves, so that later calls are
  /// look-ups. Complexity: |cells| · |moves| IK solves.
  void tabulate(std::span<const action_type> moves) {
    for (std::size_t cell = 0; cell < grid_.size(); ++cell)
      for (const auto& m : moves) table_[key(cell, m)] = distribution_at(step(cell, m).position);
  }

 private:
  using table_key = std::pair<std::size_t, action_type>;
  static table_key key(state_type cell, const action_type& m) { return {cell, m}; }

  [[nodiscard]] std::size_t cell_of(const Eigen::Vector3d& p) const {
    return grid_.index(grid_.region().clamp({p.x(), p.y(), p.z()}));
  }

  [[nodiscard]] sparse_distribution distribution_at(const Eigen::Vector3d& p) const {
    if (options_.noise_sigma == 0.0) return sparse_distribution::point(static_cast<std::uint32_t>(cell_of(p)));
    // Per axis: the Gaussian mass of each cell interval [x_j − step/2, x_j + step/2],
    // open-ended at the first and last cell.
    std::array<std::vector<std::pair<std::size_t, real>>, 3> axis;
    for (std::size_t k = 0; k < 3; ++k) {
      const real lo = grid_.region().lower[k], h = grid_.step()[k], s = options_.noise_sigma;
      const real mean = p[static_cast<int>(k)];
      const auto n = static_cast<long long>(grid_.count(k));
      auto cdf = [&](real x) { return 0.5 * std::erfc(-(x - mean) / (s * std::sqrt(2.0))); };
      const long long first = std::max(0LL, static_cast<long long>(std::floor((mean - options_.noise_cutoff * s - lo) / h + 0.5)));
      const long long last = std::min(n - 1, static_cast<long long>(std::floor((mean + options_.noise_cutoff * s - lo) / h + 0.5)));
      for (long long j = std::min(first, n - 1); j <= std::max(last, 0LL); ++j) {
        const real a = j == 0 ? 0.0 : cdf(lo + (static_cast<real>(j) - 0.5) * h);
        const real b = j == n - 1 ? 1.0 : cdf(lo + (static_cast<real>(j) + 0.5) * h);
        if (b - a > 0.0) axis[k].emplace_back(static_cast<std::size_t>(j), b - a);
      }
      if (axis[k].empty()) {  // the whole cut-off window lies beyond the box: the nearest edge cell
        const std::size_t j = mean < lo ? 0 : static_cast<std::size_t>(n - 1);
        axis[k].emplace_back(j, 1.0);
      }
    }
    sparse_distribution d;
    for (const auto& [z, pz] : axis[2])
      for (const auto& [y, py] : axis[1])
        for (const auto& [x, px] : axis[0])
          d.add(static_cast<std::uint32_t>(grid_.index_of({x, y, z})), px * py * pz);
    d.normalise();
    return d;
  }

  void build_table(const joint_vector& home) {
    const std::size_t n = grid_.size();
    joints_.resize(n);
    hand_.resize(n);
    reachable_.assign(n, false);
    unreachable_.clear();
    ik_options o = options_.ik;
    o.tolerance = std::min(o.tolerance, options_.reach_tolerance);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = grid_.representative(i);
      const Eigen::Vector3d x(c[0], c[1], c[2]);
      // Warm start from the lower neighbour on the fastest axis that was reached, else home.
      joint_vector start = home;
      for (std::size_t k = 0; k < 3; ++k)
        if (auto j = grid_.neighbour(i, k, -1); j && reachable_[*j]) {
          start = joints_[*j];
          break;
        }
      auto r = inverse_kinematics(chain_, x, start, o);
      if (r.error > options_.reach_tolerance) {
        ik_options retry = o;
        retry.restarts = options_.table_restarts;
        retry.seed = o.seed + i;
        auto from_home = inverse_kinematics(chain_, x, home, retry);
        if (from_home.error < r.error) r = from_home;
      }
      joints_[i] = r.q;
      hand_[i] = r.position;
      reachable_[i] = r.error <= options_.reach_tolerance;
      if (!reachable_[i]) unreachable_.push_back(i);
    }
  }

  Chain chain_;
  uniform_grid<3> grid_;
  ideal_controller edges_;
  cartesian_controller_options options_;
  std::vector<joint_vector> joints_;
  std::vector<Eigen::Vector3d> hand_;
  std::vector<bool> reachable_;
  std::vector<std::size_t> unreachable_;
  std::map<table_key, sparse_distribution> table_;
};

}  // namespace dtplan
