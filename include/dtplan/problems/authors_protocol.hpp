#pragma once
/// \file
/// The paper's authors' experimental protocol (their code's `develop` branch), on a task of
/// their composition (`"protocol": "authors"`, `authors_configured_task`): the chain their model
/// checker was given (`authors_chain`, and the PRISM module in their shape,
/// `write_authors_module`) and their policy simulator replayed synchronously
/// (`simulate_authors`); `plan_authors`, the policy they were given.
///
/// The chain. A module over `s : [0..N+1] init i` (N the MDP's states, N a safe sink, N + 1 an
/// unsafe sink) and `f : bool init false`. From a collision state the chain goes to the unsafe
/// sink, from a goal state to the safe sink, both with f′ = false; the safe sink loops with
/// f′ = false, the unsafe sink with f′ = true. From any other state the policy's move is applied
/// to the hand (off the grid: the safe sink) with the grasp bit of the action, and the ball's
/// sample becomes k + μ + z for z ∈ {−2, …, 2} with weight φ_σ(z) (σ in samples), renormalised
/// over the offsets that stay on the trajectory: the ball does not advance. Entering a
/// collision state sets f′ = true, every other transition f′ = false. PRISM counts the (s, f)
/// pairs reachable from the initial one, and so does `authors_chain`: its DTMC is that
/// reachable product, state 0 the initial pair, label "unsafe" the pairs with f.
///
/// The simulator. The hand starts at the start state's cell (one move command: the move to the
/// start pose), the ball at sample 0. Each control step: if the hand is within the catch
/// distance of the ball's top (strictly, the authors' `dist < threshold`; the grasp flag is not
/// asked) the ball is reached; else the policy's action in (hand, grasp, the ball's nominal
/// sample) moves the hand (a move command when the cell changes), the hand is tested again
/// against the same ball position, and the ball advances one sample, back to sample 0 after the
/// last when `loop`. Steps count every move command, the first one included.
#include <dtplan/core/error.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/model/task_layout.hpp>
#include <dtplan/model/task_state.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>

#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan {

/// The authors' planner, as far as a policy can be recovered without their solver run: the
/// optimal values (value iteration to 1e-9), and in each state the lowest action index among
/// the actions whose Q is within 1e-6 of the best (the facts' tie rule, in their action order).
template <class M>
[[nodiscard]] mdp_solution plan_authors(const M& m) {
  mdp_solution sol = solve(value_iteration{.epsilon = 1e-9}, m);
  sol.policy = greedy_policy(m, std::span<const real>(sol.values), 1e-6);
  return sol;
}

/// The noise and start of the authors' chain.
struct authors_chain_options {
  state_index initial = 0;   ///< the module's `init` (the authors': 0)
  real mu = 0.0;             ///< shift of the ball's sample, in samples (an integer)
  real sigma = 1.0;          ///< spread, in samples (> 0)
  int half_width = 2;        ///< offsets −h … h (the authors': 2)
};

/// One update of a module command: to (s′, f′) with probability p.
struct authors_update {
  state_index next;
  bool flag;
  real probability;
  friend bool operator==(const authors_update&, const authors_update&) = default;
};

/// The reachable product of the authors' module: what PRISM builds from it.
struct authors_chain_result {
  sparse_dtmc chain;                                   ///< state 0 = (initial, false); label "unsafe" = f
  std::vector<std::pair<state_index, bool>> pairs;     ///< chain state → (module s, f)
  std::size_t states = 0;                              ///< reachable (s, f) pairs
  std::size_t transitions = 0;                         ///< their non-zero transitions
};

namespace detail {

template <class Task>
concept authors_protocol_task = Task::robot_major && Task::static_motion;

/// The hand's cell after a move, or nothing when the move leaves the grid.
template <class Task>
std::optional<std::size_t> moved_cell(const Task& task, std::size_t cell, const std::array<int, 3>& move) {
  const auto& ws = task.params().workspace;
  auto d = ws.cell_of(cell);
  for (std::size_t i = 0; i < 3; ++i) {
    const long long j = static_cast<long long>(d[i]) + move[i];
    if (j < 0 || j >= static_cast<long long>(ws.count(i))) return std::nullopt;
    d[i] = static_cast<std::size_t>(j);
  }
  return ws.index_of(d);
}

}  // namespace detail

/// The updates of the module's command for state s (s ≤ N + 1). O(h).
template <class Task, class Policy>
  requires detail::authors_protocol_task<Task>
[[nodiscard]] std::vector<authors_update> authors_module_row(const Task& task, const Policy& policy, state_index s,
                                                             const authors_chain_options& o) {
  const auto n = static_cast<state_index>(task.num_states());
  const state_index safe_sink = n, unsafe_sink = n + 1;
  if (s == safe_sink) return {{safe_sink, false, 1.0}};
  if (s == unsafe_sink) return {{unsafe_sink, true, 1.0}};
  if (task.is_unsafe(s)) return {{unsafe_sink, false, 1.0}};
  if (task.is_goal(s)) return {{safe_sink, false, 1.0}};
  const auto q = task.decode(s);
  const task_action a = task.action(static_cast<action_index>(action(policy, s)));
  const auto cell = detail::moved_cell(task, q.cell, a.move);
  if (!cell) return {{safe_sink, false, 1.0}};
  const auto samples = static_cast<long long>(task.num_samples());
  const long long shift = std::lround(o.mu);
  std::vector<authors_update> out;
  real total = 0.0;
  for (int z = -o.half_width; z <= o.half_width; ++z) {
    const long long k = static_cast<long long>(q.sample) + shift + z;
    if (k < 0 || k >= samples) continue;
    const real w = std::exp(-0.5 * (z / o.sigma) * (z / o.sigma));  // φ_σ(z); its constant cancels
    if (!(w > 0.0)) continue;
    const state_index next = *task.index_of(*cell, a.grasp, static_cast<std::size_t>(k));
    out.push_back({next, task.is_unsafe(next), w});
    total += w;
  }
  if (out.empty()) return {{safe_sink, false, 1.0}};  // every offset leaves the trajectory: nowhere to go
  for (auto& u : out) u.probability /= total;
  return out;
}

/// Throws `error` unless the options make the authors' chain: σ > 0, an integer μ, h ≥ 0, the
/// initial state a state of the task.
template <class Task>
void validate_authors_chain(const Task& task, const authors_chain_options& o) {
  if (!(o.sigma > 0.0) || !std::isfinite(o.sigma))
    throw error({.message = "the authors' chain needs a positive sigma", .expected = "sigma > 0 (in samples)",
                 .found = std::to_string(o.sigma)});
  if (!std::isfinite(o.mu) || std::abs(o.mu - std::round(o.mu)) > 1e-9)
    throw error({.message = "the authors' chain shifts the ball by whole samples", .expected = "an integer mu",
                 .found = std::to_string(o.mu)});
  if (o.half_width < 0) throw error("the authors' chain needs a half width >= 0");
  if (o.initial >= task.num_states())
    throw error({.message = "the authors' chain starts outside the task",
                 .expected = "an initial state below " + std::to_string(task.num_states()),
                 .found = std::to_string(o.initial)});
}

/// The reachable product of the authors' module for the task and a policy of it.
/// O(reachable pairs · h).
template <class Task, class Policy>
  requires detail::authors_protocol_task<Task>
[[nodiscard]] authors_chain_result authors_chain(const Task& task, const Policy& policy,
                                                 const authors_chain_options& o = {}) {
  validate_authors_chain(task, o);
  const std::size_t module_states = task.num_states() + 2;
  std::vector<std::uint32_t> id(2 * module_states, std::numeric_limits<std::uint32_t>::max());
  authors_chain_result r;
  std::vector<std::vector<std::pair<state_index, real>>> rows;
  const auto visit = [&](state_index s, bool f) {
    auto& slot = id[2 * s + (f ? 1 : 0)];
    if (slot == std::numeric_limits<std::uint32_t>::max()) {
      slot = static_cast<std::uint32_t>(r.pairs.size());
      r.pairs.emplace_back(s, f);
    }
    return static_cast<state_index>(slot);
  };
  visit(o.initial, false);
  for (std::size_t i = 0; i < r.pairs.size(); ++i) {  // breadth-first: r.pairs grows as pairs are found
    const auto [s, f] = r.pairs[i];
    std::vector<std::pair<state_index, real>> row;
    for (const authors_update& u : authors_module_row(task, policy, s, o)) row.emplace_back(visit(u.next, u.flag), u.probability);
    rows.push_back(std::move(row));
  }
  r.states = r.pairs.size();
  sparse_dtmc_builder b(static_cast<state_index>(r.states));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (auto [t, p] : rows[i]) {
      b.add_transition(static_cast<state_index>(i), t, p);
      ++r.transitions;
    }
  b.declare_label("unsafe");
  for (std::size_t i = 0; i < r.states; ++i)
    if (r.pairs[i].second) b.add_label("unsafe", static_cast<state_index>(i));
  b.set_initial_distribution(sparse_distribution::point(0));
  r.chain = std::move(b).build();
  return r;
}

/// P(F≤k unsafe) from the initial pair for k = 1 … max_steps (entry k − 1), by k matrix–vector
/// products. O(max_steps · transitions).
[[nodiscard]] inline std::vector<real> authors_bounded_curve(const authors_chain_result& r, std::size_t max_steps) {
  const std::size_t n = r.states;
  std::vector<real> x(n, 0.0), y(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) x[i] = r.pairs[i].second ? 1.0 : 0.0;
  std::vector<real> out;
  out.reserve(max_steps);
  for (std::size_t k = 1; k <= max_steps; ++k) {
    for (state_index i = 0; i < n; ++i) {
      if (r.pairs[i].second) {
        y[i] = 1.0;
        continue;
      }
      real acc = 0.0;
      for (auto [t, p] : r.chain.successors(i)) acc += p * x[t];
      y[i] = acc;
    }
    std::swap(x, y);
    out.push_back(x[0]);
  }
  return out;
}

/// The (μ, σ) of the paper's Figure 7b, in samples: the chains its authors checked one policy under.
inline constexpr std::array<std::pair<real, real>, 8> figure7b_noise{
    {{0.0, 0.01}, {0.0, 1.0}, {0.0, 2.0}, {0.0, 3.0}, {1.0, 1.0}, {-1.0, 1.0}, {2.0, 1.0}, {-2.0, 1.0}}};

/// One row of Figure 7b: the chain at (μ, σ), its size, P(F "unsafe") and the time to build it.
struct authors_chain_row {
  real mu = 0.0, sigma = 0.0;
  std::size_t states = 0, transitions = 0;
  real p_unsafe = 0.0;
  double build_time_s = 0.0;
};

/// The authors' chain of `policy` at every (μ, σ) of Figure 7b, from `base`'s initial state.
template <class Task, class Policy>
  requires detail::authors_protocol_task<Task>
[[nodiscard]] std::vector<authors_chain_row> authors_figure7b(const Task& task, const Policy& policy,
                                                              const authors_chain_options& base = {}) {
  std::vector<authors_chain_row> rows;
  for (const auto& [mu, sigma] : figure7b_noise) {
    authors_chain_options o = base;
    o.mu = mu;
    o.sigma = sigma;
    const auto start = std::chrono::steady_clock::now();
    const authors_chain_result r = authors_chain(task, policy, o);
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rows.push_back({mu, sigma, r.states, r.transitions, check(r.chain, "P=? [ F \"unsafe\" ]").value, build_s});
  }
  return rows;
}

/// Writes the authors' module: `dtmc`, one module with `s : [0..N+1] init i` and
/// `f : bool init false`, one command per value of s, and `label "unsafe" = f;`. What makes it
/// PRISM-valid: the `dtmc` keyword; identifiers (`module_name`, s, f) that are not PRISM
/// keywords; both variables declared with a range or type and an `init`; one guarded command
/// `[] s=i -> p1:(s'=j1)&(f'=b1) + …;` per value of s (no deadlock, no overlapping guards);
/// updates within the declared range; the probabilities of each command positive and summing
/// to one (written in the shortest form that reads back to the same double); the label's name
/// quoted and defined by a Boolean expression.
template <class Task, class Policy>
  requires detail::authors_protocol_task<Task>
void write_authors_module(std::ostream& out, const Task& task, const Policy& policy, const authors_chain_options& o,
                          std::string_view module_name = "authors_chain") {
  validate_authors_chain(task, o);
  const auto n = static_cast<state_index>(task.num_states());
  out << "// The chain of the authors' model checker: s < " << n << " the MDP's states, s = " << n
      << " a safe sink, s = " << (n + 1) << " an unsafe sink;\n// f is set on entering a collision state. Written by dtplan.\n"
      << "dtmc\n\nmodule " << module_name << "\n  s : [0.." << (n + 1) << "] init " << o.initial
      << ";\n  f : bool init false;\n";
  char buffer[32];
  for (state_index s = 0; s <= n + 1; ++s) {
    out << "  [] s=" << s << " -> ";
    bool first = true;
    for (const authors_update& u : authors_module_row(task, policy, s, o)) {
      const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, u.probability);
      out << (first ? "" : " + ");
      out.write(buffer, ptr - buffer);
      out << ":(s'=" << u.next << ")&(f'=" << (u.flag ? "true" : "false") << ")";
      first = false;
    }
    out << ";\n";
  }
  out << "endmodule\n\nlabel \"unsafe\" = f;\n";
}

/// Options of the authors' policy simulator.
struct authors_simulation_options {
  state_index start = 0;       ///< the start state (its hand cell and grasp flag; the ball starts at sample 0)
  bool loop = true;            ///< the ball wraps to sample 0 after the last (the authors' object controller)
  std::size_t max_steps = 200; ///< control steps before the episode is given up (censored)
  real sigma_m = 0.0;          ///< m: Gaussian noise on each coordinate of the ball the reach test sees
  std::uint64_t seed = 1;
};

/// One replay of the authors' simulator.
struct authors_simulation_result {
  bool reached = false;
  bool censored = false;          ///< stopped by max_steps, or by the trajectory's end without `loop`
  std::size_t steps = 0;          ///< move commands, the move to the start pose included
  std::size_t control_steps = 0;  ///< policy look-ups
  std::vector<state_index> states;  ///< the states looked up, in order
};

/// Replays the authors' policy simulator. O(max_steps).
template <class Task, class Policy>
  requires detail::authors_protocol_task<Task>
[[nodiscard]] authors_simulation_result simulate_authors(const Task& task, const Policy& policy,
                                                         const authors_simulation_options& o = {}) {
  if (o.start >= task.num_states())
    throw error({.message = "the simulator's start state is not a state of the task",
                 .expected = "a state below " + std::to_string(task.num_states()), .found = std::to_string(o.start)});
  const auto& p = task.params();
  const std::size_t samples = task.num_samples();
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<real> noise(0.0, o.sigma_m > 0.0 ? o.sigma_m : 1.0);
  const auto reached = [&](std::size_t cell, std::size_t k) {
    const point<3> hand = p.workspace.representative(cell);
    point<3> top = p.trajectory.position(k);
    real d2 = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      top[i] += p.catching.ball_radius * p.catching.up[i] + (o.sigma_m > 0.0 ? noise(rng) : 0.0);
      d2 += (hand[i] - top[i]) * (hand[i] - top[i]);
    }
    return std::sqrt(d2) < p.catching.distance;
  };
  authors_simulation_result r;
  auto q = task.decode(o.start);
  std::size_t k = 0;
  r.steps = 1;  // the move to the start pose
  while (r.control_steps < o.max_steps) {
    if (reached(q.cell, k)) {
      r.reached = true;
      return r;
    }
    const state_index s = *task.index_of(q.cell, q.grasp, k);
    r.states.push_back(s);
    ++r.control_steps;
    const state_index next = (*task.transition(s, static_cast<action_index>(action(policy, s))).begin()).index;
    const auto n = task.decode(next);
    if (n.cell != q.cell) ++r.steps;
    q.cell = n.cell;
    q.grasp = n.grasp;
    if (reached(q.cell, k)) {
      r.reached = true;
      return r;
    }
    if (++k == samples) {
      if (!o.loop) break;
      k = 0;
    }
  }
  r.censored = true;
  return r;
}

}  // namespace dtplan
