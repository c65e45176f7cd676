#pragma once
/// \file
/// `mdp<Config>`: the catch task composed at compile time from components, as an implicit MDP.
///
/// A task config is a struct whose member types name the components:
///
/// ```cpp
/// struct paper_task {
///   using workspace  = uniform_grid<3>;        // robot hand cells
///   using trajectory = line_trajectory;        // the object
///   using noise      = gaussian_neighbours;    // (mu, sigma) over neighbouring samples
///   using human      = forearm_cylinder;       // the human arm to keep clear of
///   using controller = ideal_controller;       // how a move is executed
///   using reward     = weighted_sum<distance_cost<l2>, unsafe_penalty, goal_bonus>;
/// };
/// mdp<paper_task> m{{.workspace = ws, .controller = ideal_controller(ws), .discount = 0.95}};
/// struct my_task : paper_task { using noise = no_noise; };   // one slot changed
/// ```
///
/// `TaskConfig<C>` checks every slot where the user writes `mdp<C>`. The values sit in
/// `mdp<C>::parameters`, an aggregate for designated initialisers; components are held by value.
///
/// States: (hand cell c, grasp g, object sample k), with the samples numbered backwards,
/// k̄ = K − 1 − k, so that the object's next samples have lower indices and one Gauss–Seidel
/// sweep in index order sees the successors' new values first. With `grasp_states::all`,
/// s = c + |cells|·(g + 2k̄) and |S| = |cells|·2·K; with `grasp_states::graspable` the
/// grasp-off states come first (s = c + |cells|·k̄) and a grasp-on state exists only for the
/// (c, k) pairs where the hand can grasp the object. Actions: a = m + |moves|·b, move m of the
/// hand in grid steps and grasp bit b (the paper's 8 moves of ±1 step per axis × grasp = 16).
///
/// Dynamics of a step from a non-terminal state (c, g, k) under (m, b):
/// - inelastic contact: if g = 0, the hand can grasp the object (c, k) and b = 1, the object
///   stays in the hand and the step ends in the catch (c, 1, k);
/// - otherwise the controller moves the hand to c′ (its distribution), the object advances to
///   k′ = k + 1 + o with o drawn from the noise offsets, offsets leaving the trajectory dropped
///   and the rest renormalised (a trajectory of one sample is a static object: k′ = k), and the
///   grasp flag becomes b (in `graspable` mode: b where (c′, k′) can grasp, else 0).
/// Terminal states are absorbing with reward 0: the catch (g = 1 and graspable, and not unsafe:
/// a grasp through the human's arm is no catch), unsafe termination (the human arm within its
/// radius of the robot: of the hand point, or of the robot's whole body in the cell when the
/// human model can measure the controller's bodies, e.g. `forearm_cylinder` with the iCub
/// Cartesian controller), and the end of the trajectory (the last sample of a moving object). The reward of a step is the reward component
/// r(s, a, s′) taken in expectation: R(s, a) = Σ T(s′|s, a) r(s, a, s′).
///
/// Optional slots (`model/task_layout.hpp`): `state_order`, `object_motion` and `terminal_reward`
/// change the numbering, the object's motion inside the model and what absorbing states earn;
/// their defaults are what this comment describes, and the authors' protocol is the other choice of each.
///
/// Complexity: construction O(|cells|·K) (per cell–sample flags and distances are computed
/// once) plus one controller call per cell and move (its outcomes are tabulated); `transition`
/// and `reward` O(outcomes · noise offsets) without allocation and without calling the controller.
///
/// Longer than the other headers (~560 lines) because it is the one class template that composes the
/// task: its parts live in the components' own headers (`controller/`, `trajectory/`, `reward/`,
/// `model/human_model.hpp`, `model/task_layout.hpp`, `model/task_state.hpp`), and what remains here is
/// the numbering and the one-step dynamics above, which read best in one place.
#include <dtplan/concepts/controller.hpp>
#include <dtplan/concepts/discretiser.hpp>
#include <dtplan/concepts/reward.hpp>
#include <dtplan/concepts/trajectory.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/model/human_model.hpp>
#include <dtplan/model/small_distribution.hpp>
#include <dtplan/model/task_layout.hpp>
#include <dtplan/model/task_state.hpp>

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// The paper's eight hand moves: ±1 grid step on every axis.
[[nodiscard]] inline std::vector<std::array<int, 3>> diagonal_moves() {
  std::vector<std::array<int, 3>> out;
  for (int z : {-1, 1})
    for (int y : {-1, 1})
      for (int x : {-1, 1}) out.push_back({x, y, z});
  return out;
}

/// A task config: named component slots, each modelling its concept.
template <class C>
concept TaskConfig =
    requires {
      typename C::workspace;
      typename C::trajectory;
      typename C::noise;
      typename C::human;
      typename C::controller;
      typename C::reward;
    } &&
    Discretiser<typename C::workspace> && std::same_as<typename C::workspace::point_type, point<3>> &&
    Trajectory<typename C::trajectory> && std::convertible_to<typename C::trajectory::point_type, point<3>> &&
    Noise<typename C::noise> && HumanModel<typename C::human> && Controller<typename C::controller> &&
    std::same_as<typename C::controller::action_type, std::array<int, 3>> &&
    std::convertible_to<std::size_t, typename C::controller::state_type> &&
    Reward<typename C::reward, task_state, task_action>;

namespace detail {
template <class Ctrl>
concept deterministic_grid_controller = requires(const Ctrl& c, std::size_t s, const std::array<int, 3>& m) {
  { c.next(s, m) } -> std::convertible_to<std::size_t>;
};
template <class X>
concept self_validating = requires(const X& x) { x.validate(); };
/// A human model that measures itself against the robot's whole body (one body per cell, from the
/// controller), rather than against the hand point: see `forearm_cylinder`.
template <class H, class Ctrl>
concept body_measuring_human = requires(const H& h, const Ctrl& c, const point<3>& ball, real progress) {
  { h.robot_bodies(c).size() } -> std::convertible_to<std::size_t>;
  { h.body_distance(h.robot_bodies(c)[0], h.shape_at(ball, progress)) } -> std::convertible_to<real>;
};
}  // namespace detail

template <TaskConfig C>
class mdp {
 public:
  using config_type = C;
  using workspace_type = typename C::workspace;
  using trajectory_type = typename C::trajectory;
  using noise_type = typename C::noise;
  using human_type = typename C::human;
  using controller_type = typename C::controller;
  using reward_type = typename C::reward;
  using distribution_type = small_distribution<64>;
  using state_order_type = typename detail::state_order_of<C>::type;
  using object_motion_type = typename detail::object_motion_of<C>::type;
  using terminal_reward_type = typename detail::terminal_reward_of<C>::type;
  static constexpr bool robot_major = std::same_as<state_order_type, robot_major_order>;
  static constexpr bool static_motion = std::same_as<object_motion_type, static_object>;
  static constexpr bool repeat_reward = std::same_as<terminal_reward_type, repeat_state_reward>;
  static_assert(robot_major || std::same_as<state_order_type, sample_major_order>, "unknown state_order slot");
  static_assert(static_motion || std::same_as<object_motion_type, advancing_object>, "unknown object_motion slot");
  static_assert(repeat_reward || std::same_as<terminal_reward_type, zero_after_terminal>, "unknown terminal_reward slot");

  /// The values of the components and of the task, for designated initialisers.
  struct parameters {
    workspace_type workspace{};
    trajectory_type trajectory{};
    noise_type noise{};
    human_type human{};
    controller_type controller{};
    reward_type reward{};
    catch_rule catching{};
    std::vector<std::array<int, 3>> moves = diagonal_moves();
    grasp_states grasp = grasp_states::all;
    point<3> start_hand{0.0, 0.60, 0.35};  ///< the hand starts in the cell holding this point
    real discount = 0.95;
  };

  /// A state's parts.
  struct parts {
    std::size_t cell;
    bool grasp;
    std::size_t sample;
  };

  /// Throws `error` for an inconsistent composition (empty workspace or moves, a discount outside
  /// (0, 1], a controller over another workspace, a start outside the workspace, too many states).
  explicit mdp(parameters p) : p_(std::move(p)) {
    validate();
    precompute();
  }

  [[nodiscard]] std::size_t num_states() const noexcept { return num_states_; }
  [[nodiscard]] std::size_t num_actions() const noexcept { return 2 * p_.moves.size(); }
  [[nodiscard]] real discount() const noexcept { return p_.discount; }
  [[nodiscard]] std::size_t num_cells() const noexcept { return cells_; }
  [[nodiscard]] std::size_t num_samples() const noexcept { return samples_; }
  [[nodiscard]] const parameters& params() const noexcept { return p_; }

  [[nodiscard]] state_index initial_state() const noexcept { return initial_; }
  [[nodiscard]] sparse_distribution initial_distribution() const { return sparse_distribution::point(initial_); }

  /// The state's (cell, grasp, sample). Precondition: s < num_states().
  [[nodiscard]] parts decode(state_index s) const noexcept {
    if constexpr (robot_major) {
      const std::size_t robot = s / samples_;
      return {cell_of_robot_[robot >> 1], (robot & 1u) != 0, s - robot * samples_};
    }
    if (p_.grasp == grasp_states::all) {  // 32-bit division: the hot path of every implicit sweep
      const auto n = static_cast<std::uint32_t>(cells_);
      const std::uint32_t rest = s / n;
      return {s - rest * n, (rest & 1u) != 0, samples_ - 1 - rest / 2};
    }
    if (s < cells_ * samples_) return {s % cells_, false, samples_ - 1 - s / cells_};
    const std::size_t pair = grasp_on_pair_[s - cells_ * samples_];
    return {pair % cells_, true, pair / cells_};
  }

  /// The index of (cell, grasp, sample), or nothing when that grasp-on state does not exist.
  [[nodiscard]] std::optional<state_index> index_of(std::size_t cell, bool grasp, std::size_t sample) const {
    if (cell >= cells_ || sample >= samples_) return std::nullopt;
    if constexpr (robot_major) return successor(cell, grasp, sample);
    if (p_.grasp == grasp_states::all)
      return static_cast<state_index>(cell + cells_ * ((grasp ? 1 : 0) + 2 * (samples_ - 1 - sample)));
    if (!grasp) return static_cast<state_index>(cell + cells_ * (samples_ - 1 - sample));
    const state_index s = grasp_on_index_[cell + cells_ * sample];
    if (s == no_state) return std::nullopt;
    return s;
  }

  /// The action's move and grasp bit. Precondition: a < num_actions().
  [[nodiscard]] task_action action(action_index a) const { return {p_.moves[move_of(a)], grasp_of(a)}; }

  /// The state spelled out (positions, distances, flags).
  [[nodiscard]] task_state state(state_index s) const { return state_of(decode(s)); }

  [[nodiscard]] bool is_goal(state_index s) const noexcept {
    const parts q = decode(s);
    return q.grasp && (flags_[q.cell + cells_ * q.sample] & (catchable_bit | unsafe_bit)) == catchable_bit;
  }
  [[nodiscard]] bool is_unsafe(state_index s) const noexcept {
    const parts q = decode(s);
    return (flags_[q.cell + cells_ * q.sample] & unsafe_bit) != 0;
  }
  [[nodiscard]] bool is_end(state_index s) const noexcept { return is_last_sample(decode(s).sample); }
  [[nodiscard]] bool is_terminal(state_index s) const noexcept { return terminal(decode(s)); }

  /// T(· | s, a), sorted by state index.
  [[nodiscard]] distribution_type transition(state_index s, action_index a) const {
    distribution_type d;  // the one return value, so that it is constructed in place (NRVO)
    const parts q = decode(s);
    if (terminal(q)) {
      d.add(s, 1.0);
      return d;
    }
    for_each_successor(q, a, [&d](state_index next, real p, const parts&) { d.add(next, p); });
    return d;
  }

  /// r(s, a, s′): the reward component on one transition (0 from a terminal state).
  [[nodiscard]] real transition_reward(state_index s, action_index a, state_index next) const {
    if (is_terminal(s)) return repeat_reward ? static_cast<real>(p_.reward(state(s), action(a), state(s))) : 0.0;
    return static_cast<real>(p_.reward(state(s), action(a), state(next)));
  }

  /// R(s, a) = Σ T(s′ | s, a) r(s, a, s′).
  [[nodiscard]] real reward(state_index s, action_index a) const {
    const parts q = decode(s);
    const task_state from = state_of(q);
    const task_action act = action(a);
    if (terminal(q)) return repeat_reward ? static_cast<real>(p_.reward(from, act, from)) : 0.0;
    real r = 0.0;
    for_each_successor(q, a, [&](state_index, real p, const parts& n) {
      r += p * static_cast<real>(p_.reward(from, act, state_of(n)));
    });
    return r;
  }

  /// One successor drawn by simulation, the paper's Algorithm 1: the robot by its controller,
  /// the object by its trajectory and noise. Its distribution is `transition(s, a)`.
  template <class Rng>
  [[nodiscard]] state_index sample_transition(state_index s, action_index a, Rng& rng) const {
    const parts q = decode(s);
    if (terminal(q)) return s;
    const bool grasp = grasp_of(a);
    if (!static_motion && grasp && !q.grasp && catchable(q.cell, q.sample)) return *index_of(q.cell, true, q.sample);
    std::uniform_real_distribution<real> u(0.0, 1.0);
    std::size_t cell = 0;
    if constexpr (detail::deterministic_grid_controller<controller_type>) {
      cell = next_cell_[q.cell * p_.moves.size() + move_of(a)];
    } else {
      const std::size_t row = q.cell * p_.moves.size() + move_of(a);
      real x = u(rng), acc = 0.0;
      for (std::size_t i = outcome_offsets_[row]; i < outcome_offsets_[row + 1]; ++i) {
        cell = outcome_cells_[i];  // rounding: the last outcome takes the remainder
        acc += outcome_probabilities_[i];
        if (x < acc) break;
      }
    }
    const auto& ks = next_samples_[q.sample];
    real x = u(rng), acc = 0.0;
    std::size_t k = ks.back().first;
    for (const auto& [kk, pk] : ks) {
      acc += pk;
      if (x < acc) {
        k = kk;
        break;
      }
    }
    if (static_motion && cell == q.cell) return s;  // a move left in place keeps the whole state
    return successor(cell, grasp, k);
  }

  /// "c<cell>_g<grasp>_k<sample>", a name for model files.
  [[nodiscard]] std::string state_name(state_index s) const {
    const parts q = decode(s);
    std::string name = "c";  // appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string
    name += std::to_string(q.cell);
    name += q.grasp ? "_g1_k" : "_g0_k";
    name += std::to_string(q.sample);
    return name;
  }
  /// "mv_<dx>_<dy>_<dz>_g<b>" with p/m for the signs, e.g. "mv_p1_m1_p1_g1".
  [[nodiscard]] std::string action_name(action_index a) const {
    const task_action t = action(a);
    std::string out = "mv";
    for (int d : t.move) out += std::string("_") + (d > 0 ? "p" : d < 0 ? "m" : "z") + std::to_string(d < 0 ? -d : d);
    return out + (t.grasp ? "_g1" : "_g0");
  }

 private:
  static constexpr std::uint8_t catchable_bit = 1, unsafe_bit = 2;
  static constexpr state_index no_state = std::numeric_limits<state_index>::max();

  /// The state from its parts.
  [[nodiscard]] task_state state_of(const parts& q) const {
    const std::size_t pair = q.cell + cells_ * q.sample;
    task_state t;
    t.hand = hand_[q.cell];
    t.grasp = q.grasp;
    t.sample = q.sample;
    t.ball = ball_[q.sample];
    t.target = target_[q.sample];
    t.human_distance = human_distance_.empty() ? std::numeric_limits<real>::infinity() : human_distance_[pair];
    t.catchable = (flags_[pair] & catchable_bit) != 0;
    t.unsafe = (flags_[pair] & unsafe_bit) != 0;
    t.goal = t.catchable && q.grasp && !t.unsafe;
    t.end = is_last_sample(q.sample);
    t.terminal = t.goal || t.unsafe || t.end;
    return t;
  }

  /// Calls f(next, probability, parts of next) for every successor of the non-terminal q under a.
  template <class F>
  void for_each_successor(const parts& q, action_index a, F&& f) const {
    const std::size_t m = move_of(a);
    const bool grasp = grasp_of(a);
    if constexpr (static_motion) {  // the hand moves, the grasp flag is set, the object stays
      for_each_hand_outcome(q.cell, m, [&](std::size_t cell, real pc) {
        if (cell == q.cell) f(successor(q.cell, q.grasp, q.sample), pc, q);
        else f(successor(cell, grasp, q.sample), pc, parts{cell, grasp, q.sample});
      });
      return;
    }
    if (grasp && !q.grasp && catchable(q.cell, q.sample)) {  // inelastic contact: grasp at this step
      f(*index_of(q.cell, true, q.sample), 1.0, parts{q.cell, true, q.sample});
      return;
    }
    for_each_hand_outcome(q.cell, m, [&](std::size_t cell, real pc) {
      for (const auto& [k, pk] : next_samples_[q.sample]) {
        const bool g = grasp && (p_.grasp == grasp_states::all || catchable(cell, k));
        f(successor(cell, g, k), pc * pk, parts{cell, g, k});
      }
    });
  }

  /// Calls f(cell′, probability) for the controller's outcomes of move m from `cell` (tabulated).
  template <class F>
  void for_each_hand_outcome(std::size_t cell, std::size_t m, F&& f) const {
    const std::size_t row = cell * p_.moves.size() + m;
    if constexpr (detail::deterministic_grid_controller<controller_type>) {
      f(static_cast<std::size_t>(next_cell_[row]), 1.0);
    } else {
      for (std::size_t i = outcome_offsets_[row]; i < outcome_offsets_[row + 1]; ++i)
        f(static_cast<std::size_t>(outcome_cells_[i]), outcome_probabilities_[i]);
    }
  }

  [[nodiscard]] bool catchable(std::size_t cell, std::size_t k) const noexcept {
    return (flags_[cell + cells_ * k] & catchable_bit) != 0;
  }
  [[nodiscard]] bool is_last_sample(std::size_t k) const noexcept {
    return !static_motion && samples_ > 1 && k + 1 == samples_;
  }
  [[nodiscard]] std::size_t move_of(action_index a) const noexcept {
    if constexpr (robot_major) return a / 2;
    return a % p_.moves.size();
  }
  [[nodiscard]] bool grasp_of(action_index a) const noexcept {
    if constexpr (robot_major) return (a & 1u) != 0;
    return a >= p_.moves.size();
  }
  [[nodiscard]] bool terminal(const parts& q) const noexcept {
    const std::uint8_t f = flags_[q.cell + cells_ * q.sample];
    return (q.grasp && (f & catchable_bit)) || (f & unsafe_bit) || is_last_sample(q.sample);
  }
  [[nodiscard]] state_index successor(std::size_t cell, bool grasp, std::size_t k) const noexcept {
    if constexpr (robot_major) return static_cast<state_index>((robot_of_cell_[cell] * 2 + (grasp ? 1 : 0)) * samples_ + k);
    if (p_.grasp == grasp_states::all)
      return static_cast<state_index>(cell + cells_ * ((grasp ? 1 : 0) + 2 * (samples_ - 1 - k)));
    if (grasp && catchable(cell, k)) return grasp_on_index_[cell + cells_ * k];
    return static_cast<state_index>(cell + cells_ * (samples_ - 1 - k));
  }

  void validate() const {
    if constexpr (detail::self_validating<trajectory_type>) p_.trajectory.validate();
    if constexpr (detail::self_validating<noise_type>) p_.noise.validate();
    if constexpr (detail::self_validating<human_type>) p_.human.validate();
    if (p_.workspace.size() == 0)
      throw error({.message = "the task's workspace has no cells", .expected = "a non-empty workspace grid"});
    if (p_.trajectory.num_samples() == 0)
      throw error({.message = "the task's trajectory has no samples", .expected = "at least one sample"});
    if (p_.moves.empty()) throw error({.message = "the task has no moves", .expected = "at least one hand move"});
    if (robot_major && p_.grasp != grasp_states::all)
      throw error({.message = "the robot-major state order numbers every grasp-on state",
                   .expected = "grasp_states::all", .found = "grasp_states::graspable"});
    if (!(p_.discount > 0.0 && p_.discount <= 1.0))
      throw error({.message = "invalid discount", .expected = "a discount in (0, 1]",
                   .found = std::to_string(p_.discount)});
    if (!(p_.catching.distance >= 0.0) || !(p_.catching.ball_radius >= 0.0))
      throw error({.message = "invalid catch rule", .expected = "a catch distance and ball radius >= 0",
                   .found = std::to_string(p_.catching.distance) + ", " + std::to_string(p_.catching.ball_radius)});
    if constexpr (requires { p_.controller.workspace().size(); })
      if (p_.controller.workspace().size() != p_.workspace.size())
        throw error({.message = "the controller works on another workspace",
                     .expected = std::to_string(p_.workspace.size()) + " cells",
                     .found = std::to_string(p_.controller.workspace().size()) + " cells",
                     .hint = "construct the controller with the task's workspace grid"});
    if (!p_.workspace.contains(p_.start_hand))
      throw error({.message = "the hand's start lies outside the workspace",
                   .expected = "a point inside the workspace box",
                   .found = "(" + std::to_string(p_.start_hand[0]) + ", " + std::to_string(p_.start_hand[1]) + ", " +
                            std::to_string(p_.start_hand[2]) + ")"});
  }

  void precompute() {
    cells_ = p_.workspace.size();
    samples_ = p_.trajectory.num_samples();
    const std::size_t pairs = cells_ * samples_;
    if (pairs / samples_ != cells_ || pairs > std::numeric_limits<state_index>::max() / 2)
      throw error({.message = "too many task states for 32-bit state indices",
                   .found = std::to_string(cells_) + " cells x " + std::to_string(samples_) + " samples",
                   .hint = "use a coarser workspace grid or fewer trajectory samples"});
    hand_.resize(cells_);
    for (std::size_t c = 0; c < cells_; ++c) hand_[c] = p_.workspace.representative(c);
    if constexpr (robot_major) {  // the authors' robot index: x slowest, z fastest
      robot_of_cell_.resize(cells_);
      cell_of_robot_.resize(cells_);
      for (std::size_t c = 0; c < cells_; ++c) {
        const auto d = p_.workspace.cell_of(c);
        const std::size_t r = (d[0] * p_.workspace.count(1) + d[1]) * p_.workspace.count(2) + d[2];
        robot_of_cell_[c] = static_cast<std::uint32_t>(r);
        cell_of_robot_[r] = static_cast<std::uint32_t>(c);
      }
    }
    ball_.resize(samples_);
    target_.resize(samples_);
    for (std::size_t k = 0; k < samples_; ++k) {
      ball_[k] = p_.trajectory.position(k);
      for (std::size_t i = 0; i < 3; ++i) target_[k][i] = ball_[k][i] + p_.catching.ball_radius * p_.catching.up[i];
    }
    flags_.assign(pairs, 0);
    const bool human = p_.human.enabled();
    if (human) human_distance_.assign(pairs, 0.0f);
    const real catch2 = p_.catching.distance * p_.catching.distance;
    for (std::size_t k = 0; k < samples_; ++k)
      for (std::size_t c = 0; c < cells_; ++c) {
        real d2 = 0.0;
        for (std::size_t i = 0; i < 3; ++i) d2 += (hand_[c][i] - target_[k][i]) * (hand_[c][i] - target_[k][i]);
        if (d2 <= catch2 * (1.0 + 1e-12)) flags_[c + cells_ * k] |= catchable_bit;
      }
    if (human) {
      const auto mark = [this](std::size_t pair, real d) {
        human_distance_[pair] = static_cast<float>(d);
        if (d <= static_cast<real>(p_.human.radius())) flags_[pair] |= unsafe_bit;
      };
      const auto progress_of = [this](std::size_t k) {
        return samples_ > 1 ? static_cast<real>(k) / static_cast<real>(samples_ - 1) : 0.0;
      };
      if constexpr (detail::body_measuring_human<human_type, controller_type>) {
        // The whole arm: one body per cell (its cached posture), one human pose per sample.
        const auto bodies = p_.human.robot_bodies(p_.controller);
        if (bodies.size() != cells_)
          throw error({.message = "the human model's robot bodies do not match the workspace",
                       .expected = std::to_string(cells_) + " bodies", .found = std::to_string(bodies.size())});
        for (std::size_t k = 0; k < samples_; ++k) {
          const auto arm = p_.human.shape_at(ball_[k], progress_of(k));
          for (std::size_t c = 0; c < cells_; ++c) mark(c + cells_ * k, static_cast<real>(p_.human.body_distance(bodies[c], arm)));
        }
      } else {
        for (std::size_t k = 0; k < samples_; ++k)
          for (std::size_t c = 0; c < cells_; ++c)
            mark(c + cells_ * k, static_cast<real>(p_.human.distance(hand_[c], ball_[k], progress_of(k))));
      }
    }
    if (p_.grasp == grasp_states::all) {
      num_states_ = 2 * pairs;
    } else {
      grasp_on_index_.assign(pairs, no_state);
      grasp_on_pair_.clear();
      for (std::size_t pair = 0; pair < pairs; ++pair)
        if (flags_[pair] & catchable_bit) {
          grasp_on_index_[pair] = static_cast<state_index>(pairs + grasp_on_pair_.size());
          grasp_on_pair_.push_back(static_cast<std::uint32_t>(pair));
        }
      num_states_ = pairs + grasp_on_pair_.size();
    }
    // Object successors per sample: k + 1 + offset, offsets leaving the trajectory dropped, renormalised.
    next_samples_.assign(samples_, {});
    for (std::size_t k = 0; k < samples_; ++k) {
      auto& out = next_samples_[k];
      if (samples_ == 1 || static_motion) {
        out.push_back({static_motion ? k : 0, 1.0});
        continue;
      }
      real total = 0.0;
      for (auto w : p_.noise.offsets()) {
        const offset_weight ow = w;
        const long long next = static_cast<long long>(k) + 1 + ow.offset;
        if (next < 0 || next >= static_cast<long long>(samples_) || !(ow.probability > 0.0)) continue;
        out.push_back({static_cast<std::size_t>(next), ow.probability});
        total += ow.probability;
      }
      if (out.empty()) {  // every offset leaves the trajectory: the object stops at the nearest end
        const long long nominal = static_cast<long long>(k) + 1;
        out.push_back({static_cast<std::size_t>(std::min<long long>(nominal, static_cast<long long>(samples_) - 1)), 1.0});
        total = 1.0;
      }
      for (auto& e : out) e.second /= total;
    }
    if constexpr (detail::deterministic_grid_controller<controller_type>) {
      // A deterministic controller's moves, tabulated once: the sweeps then never call it.
      next_cell_.resize(cells_ * p_.moves.size());
      for (std::size_t c = 0; c < cells_; ++c)
        for (std::size_t m = 0; m < p_.moves.size(); ++m)
          next_cell_[c * p_.moves.size() + m] = static_cast<std::uint32_t>(p_.controller.next(c, p_.moves[m]));
    } else {
      // Any other controller: its outcome distributions, asked once per cell and move (for the
      // Cartesian controller one IK solve each), then read from a table by every sweep.
      outcome_offsets_.assign(1, 0);
      for (std::size_t c = 0; c < cells_; ++c)
        for (std::size_t m = 0; m < p_.moves.size(); ++m) {
          real total = 0.0;
          for (auto [cell, pc] : p_.controller.apply(c, p_.moves[m])) {
            if (cell >= cells_ || !(pc >= 0.0))
              throw error({.message = "the controller returned an invalid outcome",
                           .expected = "cells below " + std::to_string(cells_) + " with probabilities >= 0",
                           .found = "cell " + std::to_string(cell) + " with probability " + std::to_string(pc)});
            if (pc == 0.0) continue;
            outcome_cells_.push_back(static_cast<std::uint32_t>(cell));
            outcome_probabilities_.push_back(pc);
            total += pc;
          }
          if (!(std::abs(total - 1.0) <= 1e-9))
            throw error({.message = "the controller's outcome distribution does not sum to one",
                         .expected = "1 within 1e-9", .found = std::to_string(total)});
          outcome_offsets_.push_back(outcome_cells_.size());
        }
    }
    initial_ = *index_of(p_.workspace.index(p_.start_hand), false, 0);
  }

  parameters p_;
  std::size_t cells_ = 0, samples_ = 0, num_states_ = 0;
  state_index initial_ = 0;
  std::vector<point<3>> hand_, ball_, target_;
  std::vector<std::uint8_t> flags_;
  std::vector<float> human_distance_;
  std::vector<std::uint32_t> robot_of_cell_, cell_of_robot_;  ///< robot-major order: cell ↔ the authors' index / 2
  std::vector<state_index> grasp_on_index_;
  std::vector<std::uint32_t> grasp_on_pair_;
  std::vector<std::vector<std::pair<std::size_t, real>>> next_samples_;
  std::vector<std::uint32_t> next_cell_;  ///< deterministic controllers: cell · |moves| + move → next cell
  std::vector<std::size_t> outcome_offsets_;  ///< other controllers: CSR of the outcomes per (cell, move)
  std::vector<std::uint32_t> outcome_cells_;
  std::vector<real> outcome_probabilities_;
};

}  // namespace dtplan
