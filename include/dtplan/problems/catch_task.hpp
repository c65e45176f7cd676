#pragma once
/// \file
/// The catch task built from a JSON configuration (`task_config`): the run-time face of the
/// compile-time composition.
///
/// A configuration chooses at run time what a `paper_task` fixes at compile time: the
/// trajectory type (`configured_trajectory`, a variant of the three), the norm of the
/// distance cost and MDP or POMDP. `with_task(config, f)` builds the matching
/// `mdp<configured_task<Norm, Controller>>` (or `pomdp<...>`) and calls f with it, so one
/// generic lambda serves every configuration. With `"controller": {"type": "cartesian"}` the
/// task is built in the iCub root frame (`config_in_root_frame`) with the Cartesian controller of
/// the configured arm (torso free, the simulator's home posture); f must then accept those types too.
/// With `"protocol": "authors"` it is `mdp<authors_configured_task<Norm>>`: the same components
/// with the authors' state order, static ball and state rewards (`model/task_layout.hpp`).
#include <dtplan/controller/ideal_controller.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/io/task_config.hpp>
#include <dtplan/model/task_mdp.hpp>
#include <dtplan/model/task_pomdp.hpp>
#include <dtplan/problems/forearm_cylinder.hpp>
#include <dtplan/problems/icub_task.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/reward.hpp>
#include <dtplan/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <unistd.h>

namespace dtplan {

/// One of the trajectory types, chosen at run time. Models `Trajectory`.
class configured_trajectory {
 public:
  using point_type = point<3>;
  using variant_type = std::variant<line_trajectory, ellipse_trajectory, polyline_trajectory>;

  configured_trajectory() = default;
  configured_trajectory(variant_type t) : t_(std::move(t)) {}  // NOLINT: implicit on purpose

  [[nodiscard]] std::size_t num_samples() const {
    return std::visit([](const auto& t) { return t.num_samples(); }, t_);
  }
  [[nodiscard]] point<3> position(std::size_t k) const {
    return std::visit([k](const auto& t) { return t.position(k); }, t_);
  }
  [[nodiscard]] const variant_type& get() const noexcept { return t_; }
  /// Validates the held trajectory where its type can.
  void validate() const {
    std::visit([](const auto& t) {
      if constexpr (requires { t.validate(); }) t.validate();
    }, t_);
  }

 private:
  variant_type t_{line_trajectory{}};
};

/// The composition a configuration file describes, for a norm and a controller: the paper's, with the
/// trajectory, the controller and the reward's norm the file chooses.
template <class Norm, class Controller>
struct configured_task : paper_task {
  using trajectory = configured_trajectory;
  using controller = Controller;
  using reward = weighted_sum<distance_cost<Norm>, unsafe_penalty, goal_bonus>;
};

/// The composition of the paper's authors' code (`"protocol": "authors"`): dtplan's components
/// with the authors' numbering, a ball that stays at its sample inside the MDP, and a reward
/// earned per state, kept in the absorbing collision and goal states.
template <class Norm>
struct authors_configured_task : configured_task<Norm, ideal_controller> {
  using reward = state_reward<Norm>;
  using state_order = robot_major_order;
  using object_motion = static_object;
  using terminal_reward = repeat_state_reward;
};

/// Whether T is the task of an authors'-protocol configuration.
template <class T>
inline constexpr bool is_authors_task = false;
template <class Norm>
inline constexpr bool is_authors_task<mdp<authors_configured_task<Norm>>> = true;

namespace detail {

[[noreturn]] inline void config_error(const task_config& c, const std::string& pointer, const std::string& what,
                                      const std::string& expected, const std::string& found,
                                      const std::string& hint = {}) {
  throw error({.message = "invalid configuration value at " + pointer + ": " + what,
               .where = source_location{.file = c.source}, .expected = expected, .found = found, .hint = hint});
}

inline std::string text_of(const point<3>& p) {
  std::string text = "[";  // appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string
  text += std::to_string(p[0]);
  text += ", ";
  text += std::to_string(p[1]);
  text += ", ";
  text += std::to_string(p[2]);
  text += ']';
  return text;
}

}  // namespace detail

/// The workspace grid of a configuration; throws `error` naming /workspace when the box is not
/// a whole number of steps.
[[nodiscard]] inline uniform_grid<3> configured_workspace(const task_config& c) {
  try {
    return uniform_grid<3>(box<3>{c.workspace.min, c.workspace.max}, c.workspace.step);
  } catch (const error& e) {
    detail::config_error(c, "/workspace", e.message(), e.expected(), e.found(), e.hint());
  }
}

/// The memory this machine has, in bytes (0 when it cannot be told).
[[nodiscard]] inline std::uint64_t physical_memory_bytes() noexcept {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
#endif
  return 0;
}

/// What a configuration's task holds, counted from the configuration alone.
struct task_size_estimate {
  std::uint64_t states = 0;   ///< hand cells × grasp flags × ball samples (an upper bound)
  std::uint64_t actions = 0;  ///< hand moves × grasp flags
  std::uint64_t bytes = 0;    ///< the least any solve needs: two value vectors and a policy per state
};

/// Counts the task of `c` on its workspace `ws` before anything is built, and refuses (an `error`
/// naming /workspace) a task whose states cannot be indexed or whose least memory exceeds
/// `budget_bytes` (0: the machine's memory), so that a mistyped step fails in a second instead of
/// ending in an out-of-memory kill.
inline task_size_estimate check_task_size(const task_config& c, const uniform_grid<3>& ws, std::uint64_t budget_bytes = 0) {
  task_size_estimate e;
  e.states = static_cast<std::uint64_t>(ws.size()) * 2 * static_cast<std::uint64_t>(c.trajectory.samples);
  e.actions = 2;
  for (std::size_t i = 0; i < 3; ++i)
    e.actions *= static_cast<std::uint64_t>(std::llround(std::max<real>(0.0, (c.action.max[i] - c.action.min[i]) / c.action.step[i]))) + 1;
  e.bytes = e.states * (2 * sizeof(real) + sizeof(action_index));
  const std::string counted = std::to_string(ws.size()) + " hand cells × 2 × " + std::to_string(c.trajectory.samples) +
                              " samples = " + std::to_string(e.states) + " states";
  const std::string coarser = "use a coarser /workspace/step or fewer /trajectory/samples";
  if (e.states + 2 > std::numeric_limits<state_index>::max())
    detail::config_error(c, "/workspace", "the task has more states than a state index holds",
                         "at most " + std::to_string(std::numeric_limits<state_index>::max() - 2) + " states", counted, coarser);
  const std::uint64_t budget = budget_bytes ? budget_bytes : physical_memory_bytes();
  if (budget && e.bytes > budget)
    detail::config_error(c, "/workspace", "the task needs more memory than the machine has",
                         "at most " + std::to_string(budget >> 20) + " MiB (" + std::to_string(2 * sizeof(real) + sizeof(action_index)) +
                             " bytes per state for the values and the policy alone)",
                         counted + ", at least " + std::to_string(e.bytes >> 20) + " MiB", coarser);
  return e;
}

/// The hand moves of a configuration in grid steps: per axis the values min, min + step, ...,
/// max of /action, each a whole number of workspace steps; all combinations, x fastest (z fastest,
/// x slowest for `"protocol": "authors"`, their action order).
[[nodiscard]] inline std::vector<std::array<int, 3>> configured_moves(const task_config& c) {
  std::array<std::vector<int>, 3> axis;
  for (std::size_t i = 0; i < 3; ++i) {
    const real span = (c.action.max[i] - c.action.min[i]) / c.action.step[i];
    const real n = std::round(span);
    if (std::abs(span - n) > 1e-9 * std::max<real>(1.0, n))
      detail::config_error(c, "/action/step/" + std::to_string(i), "the action range is not a whole number of steps",
                           "(max - min) / step an integer", std::to_string(span));
    for (long long j = 0; j <= static_cast<long long>(n); ++j) {
      const real value = c.action.min[i] + static_cast<real>(j) * c.action.step[i];
      const real grid = value / c.workspace.step[i];
      const real g = std::round(grid);
      if (std::abs(grid - g) > 1e-6)
        detail::config_error(c, "/action", "action value " + std::to_string(value) + " on axis " + std::to_string(i) +
                                               " is not a whole number of workspace steps",
                             "multiples of /workspace/step/" + std::to_string(i) + " (" +
                                 std::to_string(c.workspace.step[i]) + ")",
                             std::to_string(grid) + " steps");
      axis[i].push_back(static_cast<int>(g));
    }
  }
  std::vector<std::array<int, 3>> moves;
  if (c.protocol == "authors") {
    for (int x : axis[0])
      for (int y : axis[1])
        for (int z : axis[2]) moves.push_back({x, y, z});
    return moves;
  }
  for (int z : axis[2])
    for (int y : axis[1])
      for (int x : axis[0]) moves.push_back({x, y, z});
  return moves;
}

/// The trajectory of a configuration.
[[nodiscard]] inline configured_trajectory configured_trajectory_of(const task_config& c) {
  const auto& t = c.trajectory;
  if (t.type == "line")
    return configured_trajectory::variant_type(
        line_trajectory{.start = t.start, .direction = t.direction, .velocity = t.velocity, .samples = t.samples,
                        .bump_sigma = t.bump_sigma, .bump = t.bump});
  if (t.type == "ellipse")
    return configured_trajectory::variant_type(ellipse_trajectory{.centre = t.centre, .semi_axis_u = t.semi_axes[0], .semi_axis_v = t.semi_axes[1],
                              .u = t.u, .v = t.v, .start_angle = t.start_angle, .angle_step = t.angle_step,
                              .samples = t.samples});
  try {
    return configured_trajectory::variant_type(polyline_trajectory(t.points, t.samples));
  } catch (const error& e) {
    detail::config_error(c, "/trajectory/points", e.message(), e.expected(), e.found(), e.hint());
  }
}

/// The parameters of `mdp<configured_task<Norm, Controller>>` for a configuration and controller.
template <class Norm, class Controller, class Task = configured_task<Norm, Controller>>
[[nodiscard]] typename mdp<Task>::parameters configured_parameters(
    const task_config& c, const uniform_grid<3>& ws, Controller controller, const point<3>& up = {0.0, 1.0, 0.0},
    const point<3>& along = {1.0, 0.0, 0.0}) {
  typename mdp<Task>::parameters p{
      .workspace = ws,
      .trajectory = configured_trajectory_of(c),
      .noise = gaussian_neighbours{.mu = c.noise.mu, .sigma = c.noise.sigma, .neighbours = c.noise.neighbours,
                                   .metres_per_step = c.trajectory.type == "line" ? std::abs(c.trajectory.velocity) : 0.02},
      .human = forearm_cylinder{.considered = c.human.enabled, .length = c.human.length, .arm_radius = c.human.radius,
                                .phi_start = c.human.phi[0], .phi_end = c.human.phi[1]},
      .controller = std::move(controller),
      .reward = {},
      .catching = catch_rule{.distance = c.catch_distance, .ball_radius = c.ball_radius, .up = {0.0, 1.0, 0.0}},
      .moves = configured_moves(c),
      .grasp = c.workspace.grasp_states == "graspable" ? grasp_states::graspable : grasp_states::all,
      .start_hand = c.start_hand,
      .discount = c.discount,
  };
  p.catching.up = up;
  p.human.up = up;
  p.human.along = along;
  if (c.trajectory.type == "line") {
    const auto& d = c.trajectory.direction;
    p.human.along = d;  // the forearm's plane contains the line of motion
    if (std::abs(d[0] * up[0] + d[1] * up[1] + d[2] * up[2]) > 1e-9)
      detail::config_error(c, "/trajectory/direction", "the human arm's plane needs a horizontal line of motion",
                           "a direction with y = 0", detail::text_of(d));
  }
  const real scale = c.reward.distance_scale > 0.0 ? c.reward.distance_scale : diagonal<Norm>(ws.region());
  if constexpr (requires { p.reward.weights; }) {
    p.reward.weights = c.reward.weights;
    p.reward.template term<0>().scale = scale;
    p.reward.template term<1>().cost = c.reward.unsafe;
    p.reward.template term<2>().bonus = c.reward.goal;
  } else {
    p.reward = {.scale = scale, .unsafe = c.reward.unsafe, .goal = c.reward.goal, .digits = c.reward.digits};
  }
  if (!ws.contains(c.start_hand))
    detail::config_error(c, "/start/hand", "the hand's start lies outside the workspace", "a point inside /workspace",
                         detail::text_of(c.start_hand));
  if (c.start_state && c.protocol != "authors")
    detail::config_error(c, "/start/state", "a start state index belongs to the authors' numbering",
                         "\"protocol\": \"authors\", or /start/hand", std::to_string(*c.start_state));
  if (c.protocol == "authors") {
    if (c.model != "mdp" || c.controller.type != "ideal" || c.workspace.grasp_states != "all")
      detail::config_error(c, "/protocol", "the authors' protocol is an MDP on the grid with every grasp-on state",
                           "\"model\": \"mdp\", controller \"ideal\", grasp_states \"all\"",
                           c.model + ", " + c.controller.type + ", " + c.workspace.grasp_states);
    if (c.start_state && *c.start_state >= 2 * ws.size() * c.trajectory.samples)
      detail::config_error(c, "/start/state", "the start state index is past the last state",
                           "an index below " + std::to_string(2 * ws.size() * c.trajectory.samples),
                           std::to_string(*c.start_state));
    if (c.check.initial_state >= 2 * ws.size() * c.trajectory.samples)
      detail::config_error(c, "/check/initial_state", "the chain's initial state is past the last state",
                           "an index below " + std::to_string(2 * ws.size() * c.trajectory.samples),
                           std::to_string(c.check.initial_state));
  }
  return p;
}

/// The configuration with every position and direction moved from the simulator's world frame
/// to the iCub root frame (facts icub.md §2.3; the transform permutes the axes with signs, so a
/// world box stays a box with the same steps). What the Cartesian controller works in.
[[nodiscard]] inline task_config config_in_root_frame(const task_config& c) {
  task_config r = c;
  const auto rotate = [](const point<3>& v) { return point<3>{-v[2], -v[0], v[1]}; };
  const point<3> a = world_to_root(c.workspace.min), b = world_to_root(c.workspace.max);
  const point<3> step = rotate(c.workspace.step);
  for (std::size_t i = 0; i < 3; ++i) {
    r.workspace.min[i] = std::min(a[i], b[i]);
    r.workspace.max[i] = std::max(a[i], b[i]);
    r.workspace.step[i] = std::abs(step[i]);
  }
  // Moves are in grid steps: a world move (dx, dy, dz) is the root move (-dz, -dx, dy).
  const point<3> amin = rotate(c.action.min), amax = rotate(c.action.max), astep = rotate(c.action.step);
  for (std::size_t i = 0; i < 3; ++i) {
    r.action.min[i] = std::min(amin[i], amax[i]);
    r.action.max[i] = std::max(amin[i], amax[i]);
    r.action.step[i] = std::abs(astep[i]);
  }
  r.trajectory.start = world_to_root(c.trajectory.start);
  r.trajectory.direction = rotate(c.trajectory.direction);
  r.trajectory.centre = world_to_root(c.trajectory.centre);
  r.trajectory.u = rotate(c.trajectory.u);
  r.trajectory.v = rotate(c.trajectory.v);
  for (auto& q : r.trajectory.points) q = world_to_root(q);
  r.start_hand = world_to_root(c.start_hand);
  return r;
}

namespace detail {

template <bool MdpOnly, class Norm, class Controller, class F>
decltype(auto) with_composed_task(const task_config& c, const uniform_grid<3>& ws, Controller controller, F&& f) {
  using task = configured_task<Norm, Controller>;
  const bool root = c.controller.type == "cartesian";
  auto p = configured_parameters<Norm>(c, ws, std::move(controller), root ? point<3>{0.0, 0.0, 1.0} : point<3>{0.0, 1.0, 0.0},
                                       root ? point<3>{0.0, -1.0, 0.0} : point<3>{1.0, 0.0, 0.0});
  try {
    if constexpr (!MdpOnly) {
      if (c.model == "pomdp")
        return std::forward<F>(f)(pomdp<task>(std::move(p), observation_noise{.mu = c.observation.mu,
                                                                              .sigma = c.observation.sigma,
                                                                              .neighbours = c.observation.neighbours,
                                                                              .sample_sigma = c.observation.sample_sigma,
                                                                              .sample_neighbours = c.observation.sample_neighbours}));
    }
    return std::forward<F>(f)(mdp<task>(std::move(p)));
  } catch (const error& e) {
    if (!e.where().file.empty() || c.source.empty()) throw;
    throw error({.message = e.message(), .where = source_location{.file = c.source}, .expected = e.expected(), .found = e.found(),
                 .hint = e.hint()});
  }
}

template <class F>
decltype(auto) with_authors_task(const task_config& c, const uniform_grid<3>& ws, ideal_controller controller, F&& f) {
  // The authors' distance is L2 (their "l2norm" scheme).
  using task = authors_configured_task<l2>;
  auto p = configured_parameters<l2, ideal_controller, task>(c, ws, std::move(controller));
  try {
    return std::forward<F>(f)(mdp<task>(std::move(p)));
  } catch (const error& e) {
    if (!e.where().file.empty() || c.source.empty()) throw;
    throw error({.message = e.message(), .where = source_location{.file = c.source}, .expected = e.expected(), .found = e.found(),
                 .hint = e.hint()});
  }
}

template <bool MdpOnly, class Controller, class F>
decltype(auto) with_norm(const task_config& c, const uniform_grid<3>& ws, Controller controller, F&& f) {
  if (c.reward.norm == "l1") return with_composed_task<MdpOnly, l1>(c, ws, std::move(controller), std::forward<F>(f));
  return with_composed_task<MdpOnly, l2>(c, ws, std::move(controller), std::forward<F>(f));
}

template <bool MdpOnly, class F>
decltype(auto) with_configured(const task_config& c, F&& f) {
  const edge_rule edge = c.controller.edge == "clamp" ? edge_rule::clamp : edge_rule::stay;
  if (c.controller.type == "cartesian") {
    // The iCub arm works in its root frame: so does the whole task.
    const task_config r = config_in_root_frame(c);
    const uniform_grid<3> ws = configured_workspace(r);
    check_task_size(r, ws);
    icub_arm_options arm{.side = c.controller.arm == "right" ? arm_side::right : arm_side::left,
                         .version = parse_icub_version(c.controller.version), .free_torso = true};
    cartesian_controller<icub_arm> controller(make_icub_arm(arm), ws, icub_home_posture(),
                                              cartesian_controller_options{.edge = edge});
    controller.tabulate(configured_moves(r));
    return with_norm<MdpOnly>(r, ws, std::move(controller), std::forward<F>(f));
  }
  const uniform_grid<3> ws = configured_workspace(c);
  check_task_size(c, ws);
  if (c.protocol == "authors") return with_authors_task(c, ws, ideal_controller(ws, edge), std::forward<F>(f));
  return with_norm<MdpOnly>(c, ws, ideal_controller(ws, edge), std::forward<F>(f));
}

}  // namespace detail

/// Builds the task a configuration describes and returns f(task), with task an
/// `mdp<configured_task<Norm, Controller>>` or a `pomdp<...>`; f must return the same type for
/// all of them. Throws `error` (naming the configuration file and, where it can, the JSON
/// pointer) when the configuration does not make a task.
template <class F>
decltype(auto) with_task(const task_config& c, F&& f) {
  return detail::with_configured<false>(c, std::forward<F>(f));
}

/// As `with_task`, but always with the `mdp<...>` (for a POMDP configuration: its underlying MDP).
template <class F>
decltype(auto) with_task_mdp(const task_config& c, F&& f) {
  return detail::with_configured<true>(c, std::forward<F>(f));
}

}  // namespace dtplan
