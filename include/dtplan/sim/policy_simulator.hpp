#pragma once
/// \file
/// `simulate(task, agent, policy, options)`: the paper's Policy Simulator in continuous space.
///
/// Each control step i:
/// 1. the continuous state (hand position, grasp flag, ball position) is discretised by the
///    task's D: the hand's workspace cell (the nearest cell when the hand is outside the box), the grasp flag, and the trajectory sample nearest
///    to the ball; the policy gives the action for that state;
/// 2. a grasp with the hand open while the hand is within the catch distance of the ball's
///    grasp point (the task's `catch_rule`, in continuous space) catches the ball at once (the
///    paper's inelastic contact, grasped at the next step);
/// 3. otherwise the task's controller says which cell the move asks for (its edge rule), and
///    the agent moves the hand towards that cell's centre (`grid_agent`: it arrives;
///    `icub_agent`: inverse kinematics, the hand goes where the arm reaches);
/// 4. the Object Controller moves the ball to its true position at step i + 1 plus
///    independent Gaussian noise N(μ, σ²) on each coordinate (metres), and the human elbow
///    follows: the forearm cylinder runs from the ball to the elbow at the angle the task's
///    human model gives for the trajectory progress (i + 1) / (K − 1);
/// 5. the step ends the episode with a collision when the agent's signed distance to the
///    forearm (geometry's `min_distance`) is ≤ 0, with a catch when the grasp flag is on and
///    the hand is within the catch distance of the ball's grasp point, and as a miss when the
///    trajectory is over (i + 1 = K − 1, the model's end states) or the step limit is reached.
///    With `loop` the ball starts its trajectory again after the last sample (the authors'
///    object controller) and only the step limit ends an episode without a catch.
///
/// The statistics are over all episodes: catch and collision rates, steps to catch over the
/// caught ones, and the misses split into those censored by the end of the trajectory and those
/// stopped by the step limit.
///
/// Episodes are reproducible: episode e draws from a `std::mt19937_64` seeded with a hash of
/// (seed, e), so any episode can be replayed alone and results do not depend on how many
/// episodes run.
///
/// \tparam Task an `mdp<Config>` (duck-typed: `params()` with workspace, trajectory, human,
///   controller and catching; `index_of`, `action`); the human model must offer
///   `elbow(ball, progress)`, `enabled()` and `radius()`.
/// \tparam Agent `grid_agent`, `icub_agent`, or a type with the same three members.
/// \tparam Policy `PolicyFor<Policy, state_index>`.
/// Complexity: O(episodes · steps · (K + agent move + one distance query)).
#include <dtplan/concepts/policy.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/geometry/shape.hpp>
#include <dtplan/sim/agent_pose.hpp>
#include <dtplan/sim/sim_statistics.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace dtplan {

/// How an episode ended.
enum class episode_outcome {
  caught,    ///< the ball is in the hand
  collided,  ///< the robot touched the human forearm
  missed,    ///< the trajectory ended (or the step limit was reached) without a catch
};

[[nodiscard]] constexpr std::string_view to_string(episode_outcome o) noexcept {
  switch (o) {
    case episode_outcome::caught: return "caught";
    case episode_outcome::collided: return "collided";
    case episode_outcome::missed: return "missed";
  }
  return "";
}

/// Options of `simulate`.
struct task_simulation_options {
  std::size_t episodes = 100;
  std::uint64_t seed = 1;
  real sigma = 0.0;                 ///< m, standard deviation of the ball noise on each coordinate
  point<3> mu{0.0, 0.0, 0.0};       ///< m, mean of that noise: a shifted trajectory
  std::size_t max_steps = 0;        ///< 0: to the end of the trajectory (K − 1 steps); a static ball or `loop`: 50 (10·K with loop)
  bool loop = false;                ///< the ball starts its trajectory again after the last sample
  std::size_t traces = 0;           ///< record the steps of the first `traces` episodes
  real time_step = 1.0;             ///< s per control step (the paper's Δ), for the traces' time column
  progress_callback progress{};     ///< stage "simulate", iteration = episodes done, every 10%
};

/// One control step of a recorded episode (after the step's move; step 0 is the start).
struct trace_row {
  std::size_t episode = 0;
  std::size_t step = 0;
  real time = 0.0;
  point<3> ball{};
  point<3> hand{};
  point<3> elbow{};                 ///< the human forearm's elbow end (NaN without a human)
  std::vector<real> joints{};       ///< the agent's joint vector (rad; empty for a point agent)
  std::vector<point<3>> skeleton{}; ///< an articulated agent's polyline, base to hand (its `skeleton(pose)`)
  state_index state = 0;            ///< the discretised state the action was chosen in
  action_index action = 0;          ///< the action taken in this step (the start row: none, 0)
  bool grasp = false;
  real human_distance = std::numeric_limits<real>::infinity();  ///< signed, m
  real reach_error = 0.0;           ///< m, how far the agent fell short of the target
};

/// One episode.
struct episode_result {
  episode_outcome outcome = episode_outcome::missed;
  bool censored = false;            ///< missed because the trajectory ended (not the step limit)
  std::size_t steps = 0;            ///< control steps taken
  real min_human_distance = std::numeric_limits<real>::infinity();
};

/// The Monte-Carlo result. `status`: converged when every episode ran.
struct task_simulation_result {
  std::size_t episodes = 0, catches = 0, collisions = 0, misses = 0;
  std::size_t censored = 0;             ///< misses that ran out of trajectory (the rest hit the step limit)
  real catch_rate = 0.0, collision_rate = 0.0;
  interval catch_95{}, collision_95{};  ///< Wilson 95%
  step_statistics steps_to_catch{};     ///< over the caught episodes
  std::vector<episode_result> outcomes; ///< per episode
  std::vector<trace_row> traces;        ///< the recorded episodes' steps
  double time_s = 0.0;
};

namespace detail {

[[nodiscard]] inline std::uint64_t episode_seed(std::uint64_t seed, std::uint64_t episode) noexcept {
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ull + episode + 0x632be59bd9b4e019ull;  // splitmix64
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

[[nodiscard]] inline real distance2(const point<3>& a, const point<3>& b) noexcept {
  real d = 0.0;
  for (std::size_t i = 0; i < 3; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return d;
}

}  // namespace detail

/// Runs one episode (see the file comment); appends its steps to `trace` when given.
template <class Task, class Agent, class Policy>
  requires PolicyFor<Policy, state_index>
[[nodiscard]] episode_result simulate_episode(const Task& task, const Agent& agent, const Policy& policy,
                                              const task_simulation_options& o, std::size_t episode,
                                              std::vector<trace_row>* trace = nullptr) {
  const auto& p = task.params();
  const auto& grid = p.workspace;
  const std::size_t samples = p.trajectory.num_samples();
  const bool moving = samples > 1;
  const std::size_t max_steps =
      o.max_steps ? o.max_steps : (o.loop && moving ? 10 * samples : (moving ? samples - 1 : 50));
  std::mt19937_64 rng(detail::episode_seed(o.seed, episode));
  std::normal_distribution<real> normal(0.0, 1.0);
  std::vector<point<3>> nominal(samples);
  for (std::size_t k = 0; k < samples; ++k) nominal[k] = p.trajectory.position(k);

  const auto ball_at = [&](std::size_t i) {
    point<3> b = nominal[o.loop ? i % samples : std::min(i, samples - 1)];
    for (std::size_t j = 0; j < 3; ++j) b[j] += o.mu[j] + (o.sigma > 0.0 ? o.sigma * normal(rng) : 0.0);
    return b;
  };
  const auto nearest_sample = [&](const point<3>& b) {
    std::size_t best = 0;
    real d = std::numeric_limits<real>::infinity();
    for (std::size_t k = 0; k < samples; ++k)
      if (const real e = detail::distance2(b, nominal[k]); e < d) d = e, best = k;
    return best;
  };
  const real catch2 = p.catching.distance * p.catching.distance * (1.0 + 1e-12);
  const auto catchable = [&](const point<3>& hand, const point<3>& ball) {
    point<3> top = ball;
    for (std::size_t j = 0; j < 3; ++j) top[j] += p.catching.ball_radius * p.catching.up[j];
    return detail::distance2(hand, top) <= catch2;
  };
  const bool human = p.human.enabled();
  const auto forearm = [&](const point<3>& ball, std::size_t i) {
    if (o.loop) i %= samples;
    const real progress = moving ? std::min<real>(1.0, static_cast<real>(i) / static_cast<real>(samples - 1)) : 0.0;
    const point<3> e = p.human.elbow(ball, progress);
    return cylinder{.a = vec3(ball[0], ball[1], ball[2]), .b = vec3(e[0], e[1], e[2]),
                    .radius = static_cast<real>(p.human.radius())};
  };
  const auto discretise = [&](const point<3>& hand, bool grasp, const point<3>& ball) -> state_index {
    const std::size_t cell = grid.index(grid.region().clamp(hand));  // an arm may end beyond the box: nearest cell
    const std::size_t k = nearest_sample(ball);
    if (auto s = task.index_of(cell, grasp, k)) return *s;
    return *task.index_of(cell, false, k);  // `graspable` mode: an empty grasp is the open hand
  };

  episode_result r;
  point<3> ball = ball_at(0);
  agent_pose pose = agent.reset(grid.representative(grid.index(p.start_hand)));
  bool grasp = false;
  const auto record = [&](std::size_t step, state_index s, action_index a, real d) {
    if (!trace) return;
    trace_row row{.episode = episode, .step = step, .time = static_cast<real>(step) * o.time_step, .ball = ball,
                  .hand = pose.hand, .elbow = {}, .joints = pose.joints, .state = s, .action = a, .grasp = grasp,
                  .human_distance = d, .reach_error = pose.reach_error};
    if constexpr (requires { agent.skeleton(pose); }) row.skeleton = agent.skeleton(pose);
    if (human) {
      const cylinder c = forearm(ball, step);
      row.elbow = {c.b.x(), c.b.y(), c.b.z()};
    } else {
      row.elbow.fill(std::numeric_limits<real>::quiet_NaN());
    }
    trace->push_back(std::move(row));
  };
  real d0 = human ? agent.human_distance(pose, forearm(ball, 0)) : std::numeric_limits<real>::infinity();
  r.min_human_distance = d0;
  record(0, discretise(pose.hand, grasp, ball), 0, d0);
  for (std::size_t i = 0; i < max_steps; ++i) {
    const state_index s = discretise(pose.hand, grasp, ball);
    const action_index a = action(policy, s);
    const auto act = task.action(a);
    r.steps = i + 1;
    if (act.grasp && !grasp && catchable(pose.hand, ball)) {  // inelastic contact: the ball is grasped
      grasp = true;
      record(i + 1, s, a, r.min_human_distance);
      r.outcome = episode_outcome::caught;
      return r;
    }
    std::size_t target = grid.index(grid.region().clamp(pose.hand));
    if constexpr (requires { p.controller.next(target, act.move); }) {
      target = static_cast<std::size_t>(p.controller.next(target, act.move));
    } else {
      auto c = grid.cell_of(target);
      for (std::size_t j = 0; j < 3; ++j)
        c[j] = static_cast<std::size_t>(std::clamp<long long>(static_cast<long long>(c[j]) + act.move[j], 0,
                                                              static_cast<long long>(grid.count(j)) - 1));
      target = grid.index_of(c);
    }
    pose = agent.move(pose, grid.representative(target));
    grasp = act.grasp;
    ball = ball_at(i + 1);
    const real d = human ? agent.human_distance(pose, forearm(ball, i + 1)) : std::numeric_limits<real>::infinity();
    r.min_human_distance = std::min(r.min_human_distance, d);
    record(i + 1, s, a, d);
    if (human && d <= 0.0) {
      r.outcome = episode_outcome::collided;
      return r;
    }
    if (grasp && catchable(pose.hand, ball)) {
      r.outcome = episode_outcome::caught;
      return r;
    }
    if (!o.loop && moving && i + 2 >= samples) {  // the ball has reached the end of its trajectory
      r.censored = true;
      break;
    }
  }
  r.outcome = episode_outcome::missed;
  return r;
}

/// Runs `options.episodes` episodes and summarises them. Throws `error` for σ < 0 or
/// non-finite noise parameters.
template <class Task, class Agent, class Policy>
  requires PolicyFor<Policy, state_index>
[[nodiscard]] task_simulation_result simulate(const Task& task, const Agent& agent, const Policy& policy,
                                         const task_simulation_options& o = {}) {
  if (!(o.sigma >= 0.0) || !std::isfinite(o.sigma) || !std::isfinite(o.mu[0]) || !std::isfinite(o.mu[1]) ||
      !std::isfinite(o.mu[2]))
    throw error({.message = "invalid simulation noise", .expected = "finite mu and sigma >= 0 (metres)",
                 .found = "sigma " + std::to_string(o.sigma)});
  if (!(o.time_step > 0.0))
    throw error({.message = "invalid simulation time step", .expected = "a positive time step (s)",
                 .found = std::to_string(o.time_step)});
  const auto start = std::chrono::steady_clock::now();
  task_simulation_result r;
  r.episodes = o.episodes;
  r.outcomes.reserve(o.episodes);
  std::vector<real> steps;
  const std::size_t report = std::max<std::size_t>(1, o.episodes / 10);
  for (std::size_t e = 0; e < o.episodes; ++e) {
    const episode_result er = simulate_episode(task, agent, policy, o, e, e < o.traces ? &r.traces : nullptr);
    r.outcomes.push_back(er);
    switch (er.outcome) {
      case episode_outcome::caught: ++r.catches, steps.push_back(static_cast<real>(er.steps)); break;
      case episode_outcome::collided: ++r.collisions; break;
      case episode_outcome::missed: ++r.misses, r.censored += er.censored ? 1 : 0; break;
    }
    if (o.progress && ((e + 1) % report == 0 || e + 1 == o.episodes))
      o.progress({.stage = "simulate", .iteration = e + 1,
                  .elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                  .size = o.episodes});
  }
  if (o.episodes) {
    r.catch_rate = static_cast<real>(r.catches) / static_cast<real>(o.episodes);
    r.collision_rate = static_cast<real>(r.collisions) / static_cast<real>(o.episodes);
  }
  r.catch_95 = wilson_interval(r.catches, o.episodes);
  r.collision_95 = wilson_interval(r.collisions, o.episodes);
  r.steps_to_catch = summarise_steps(steps);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace dtplan
