#pragma once
/// \file
/// `catch_factored_pomdpx(task)`: the catch task as a factored POMDPX document, composed from the
/// task's own transition, observation and reward functions.
///
/// State variables: the hand as `hand_x`, `hand_y`, `hand_z` (its grid digits, values x0 …, y0 …,
/// z0 …) when every transition and observation distribution factors over the axes (the grid
/// controller's moves do), else as one `hand` variable (the cell as the workspace grid numbers it,
/// c0 …; the POMDP's Gaussian over the nearest cells does not factor over the axes); then `grasp`
/// (g0, g1) and `ball` (the object sample, k0 … kK−1). Declared in that order, so a flat reader
/// numbers the joint value with the first variable slowest. A variable is marked observed
/// (fullyObs) when every observation reveals it exactly: all of them for an MDP (then one more
/// variable, `hidden`, with the single value h0, so that APPL takes its MOMDP path: see below); for
/// the POMDP (`pomdp<C>`, which senses the hand cell with Gaussian error) the grasp flag and the
/// ball sample, with the hand hidden and sensed through the observation variable `obs_hand`.
///
/// Tables, each over (action, the previous-state variables) (observations over action and the
/// current-state variables):
/// - per variable the marginal of the task's successor distribution T(· | s, a), checked to be a
///   product of the marginals for every (s, a) (else `error`: the file would not be the task);
/// - written compactly: a default row per value of a few parents (chosen among the subsets of
///   {action, hand, grasp, ball} as the one that writes fewest entries: e.g. the hand's move per
///   (action, cell), the ball's noise per sample), then the rows that differ from it (terminal
///   states, the inelastic contact) as overriding entries, merged over every action and both grasp
///   values where they agree;
/// - the reward R(s, a) = Σ T(s′|s, a) r(s, a, s′) of the task, one function over the action and
///   the previous-state variables, compressed the same way.
/// With `grasp_states::graspable` the product space also holds grasp-on values of pairs the task
/// does not have; they are written absorbing with reward 0 and are unreachable from the start.
///
/// Complexity: O(|S|·|A|·(successors + 16 parent subsets)) time, O(|S|·|A|) memory. Rows equal
/// within 1e-12 (relative) share an entry.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/factored_pomdpx.hpp>
#include <dtplan/problems/detail/factored_table_compression.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dtplan {

/// The catch task's parts a factored file is composed from: `mdp<C>` models it.
template <class M>
concept CatchStateParts = requires(const M& m, state_index s, action_index a, std::size_t i) {
  { m.num_cells() } -> std::convertible_to<std::size_t>;
  { m.num_samples() } -> std::convertible_to<std::size_t>;
  { m.decode(s).cell } -> std::convertible_to<std::size_t>;
  { m.decode(s).grasp } -> std::convertible_to<bool>;
  { m.decode(s).sample } -> std::convertible_to<std::size_t>;
  { *m.index_of(i, true, i) } -> std::convertible_to<state_index>;
  { m.transition_reward(s, a, s) } -> std::convertible_to<real>;
  { m.is_terminal(s) } -> std::convertible_to<bool>;
  { m.params().workspace.cell_of(i) };
  { m.params().workspace.count(i) } -> std::convertible_to<std::size_t>;
};

namespace catch_factored_detail {

/// How task states map to the file's state variables: the hand as x, y, z (grid digits) or as one
/// cell variable, then grasp and ball. A tuple is the joint value, the first variable slowest.
template <class M>
struct layout {
  const M* m;
  bool split = true;
  std::array<std::size_t, 3> counts{};
  std::size_t cells = 0, samples = 0;

  [[nodiscard]] std::size_t num_vars() const { return split ? 5 : 3; }
  [[nodiscard]] std::size_t hand_vars() const { return split ? 3 : 1; }
  /// The variables' values of a task state.
  [[nodiscard]] std::array<std::uint32_t, 5> values(std::size_t cell, bool grasp, std::size_t sample) const {
    std::array<std::uint32_t, 5> x{};
    std::size_t i = 0;
    if (split) {
      const auto d = m->params().workspace.cell_of(cell);
      for (std::size_t j = 0; j < 3; ++j) x[i++] = static_cast<std::uint32_t>(d[j]);
    } else {
      x[i++] = static_cast<std::uint32_t>(cell);
    }
    x[i++] = grasp ? 1u : 0u;
    x[i++] = static_cast<std::uint32_t>(sample);
    return x;
  }
  [[nodiscard]] std::array<std::uint32_t, 5> values_of(state_index s) const {
    const auto q = m->decode(s);
    return values(q.cell, q.grasp, q.sample);
  }
  [[nodiscard]] std::vector<std::uint32_t> sizes() const {
    std::vector<std::uint32_t> out;
    if (split) for (std::size_t c : counts) out.push_back(static_cast<std::uint32_t>(c));
    else out.push_back(static_cast<std::uint32_t>(cells));
    out.push_back(2);
    out.push_back(static_cast<std::uint32_t>(samples));
    return out;
  }
  [[nodiscard]] std::size_t tuples() const { return cells * 2 * samples; }
  [[nodiscard]] std::size_t tuple(const std::array<std::uint32_t, 5>& x) const {
    const auto n = sizes();
    std::size_t t = 0;
    for (std::size_t i = 0; i < n.size(); ++i) t = t * n[i] + x[i];
    return t;
  }
  /// (cell, grasp, sample) of a tuple.
  [[nodiscard]] std::tuple<std::size_t, bool, std::size_t> parts(std::size_t t) const {
    const std::size_t k = t % samples, g = (t / samples) % 2;
    std::size_t hand = t / (2 * samples);
    if (!split) return {hand, g == 1, k};
    typename std::decay_t<decltype(m->params().workspace)>::cell_type d{};
    for (std::size_t j = 3; j-- > 0;) d[j] = hand % counts[j], hand /= counts[j];
    return {m->params().workspace.index_of(d), g == 1, k};
  }
  /// Parent subsets that move together: the hand's variables are one group.
  [[nodiscard]] std::uint32_t physical_mask(std::uint32_t logical) const {
    // logical bits: action, hand, grasp, ball
    std::uint32_t out = 0, bit = 0, l = 0;
    const auto take = [&](std::size_t width) {
      if (logical & (1u << l))
        for (std::size_t j = 0; j < width; ++j) out |= 1u << (bit + j);
      bit += static_cast<std::uint32_t>(width);
      ++l;
    };
    take(1);
    take(hand_vars());
    take(1);
    take(1);
    return out;
  }
};

/// Per-variable marginals of a distribution over task states, and whether it is their product.
template <class L, class D>
bool marginals(const L& lay, const D& dist, std::array<std::vector<std::pair<std::uint32_t, real>>, 5>& out) {
  const std::size_t nv = lay.num_vars();
  for (auto& v : out) v.clear();
  std::size_t count = 0;
  for (auto [s, p] : dist) {
    if (p == 0.0) continue;
    ++count;
    const auto x = lay.values_of(s);
    for (std::size_t i = 0; i < nv; ++i) {
      auto it = std::find_if(out[i].begin(), out[i].end(), [&](const auto& e) { return e.first == x[i]; });
      if (it == out[i].end()) out[i].push_back({x[i], p});
      else it->second += p;
    }
  }
  std::size_t product_size = 1;
  for (std::size_t i = 0; i < nv; ++i) {
    std::sort(out[i].begin(), out[i].end());
    product_size *= out[i].size();
    for (auto& e : out[i]) e.second = std::min(e.second, 1.0);  // a sum of parts may round to 1 + 2^-52
  }
  if (count != product_size) return false;
  for (auto [s, p] : dist) {
    if (p == 0.0) continue;
    const auto x = lay.values_of(s);
    real product = 1.0;
    for (std::size_t i = 0; i < nv; ++i)
      product *= std::find_if(out[i].begin(), out[i].end(), [&](const auto& e) { return e.first == x[i]; })->second;
    if (!(std::abs(product - p) <= 1e-9 * (1.0 + p))) return false;
  }
  return true;
}

template <class T>
const auto& model_of(const T& task) {
  if constexpr (requires { task.underlying(); }) return task.underlying();
  else return task;
}

struct not_a_product {
  std::string what;
};

template <class Task, class M>
factored_pomdpx compose(const Task& task, const M& m, bool split) {
  constexpr bool partially_observable = requires { task.observation(action_index{0}, state_index{0}); };
  layout<M> lay{&m, split, {}, m.num_cells(), m.num_samples()};
  for (std::size_t j = 0; j < 3; ++j) lay.counts[j] = m.params().workspace.count(j);
  const std::size_t na = m.num_actions(), tuples = lay.tuples(), nv = lay.num_vars();
  std::vector<std::optional<state_index>> state_of(tuples);
  for (std::size_t t = 0; t < tuples; ++t) {
    const auto [c, g, k] = lay.parts(t);
    state_of[t] = m.index_of(c, g, k);
  }
  const auto values_of_tuple = [&](std::size_t t) {
    const auto [c, g, k] = lay.parts(t);
    return lay.values(c, g, k);
  };

  factored_pomdpx doc;
  doc.states.reserve(6);  // `names` points into the values: no reallocation
  doc.description = "the catch task, factored: written by dtplan";
  doc.discount = m.discount();
  if (split) {
    const char* axis[3] = {"x", "y", "z"};
    for (std::size_t j = 0; j < 3; ++j)
      doc.states.push_back({std::string("hand_") + axis[j], numbered(axis[j], lay.counts[j]), true});
  } else {
    doc.states.push_back({"hand", numbered("c", lay.cells), true});
  }
  doc.states.push_back({"grasp", {"g0", "g1"}, true});
  doc.states.push_back({"ball", numbered("k", lay.samples), true});
  pomdpx_variable action_variable;
  action_variable.name = "action";
  doc.actions.assign(1, action_variable);
  for (action_index a = 0; a < na; ++a) doc.actions[0].values.push_back(task.action_name(a));
  std::vector<std::string> prev{"action"}, curr{"action"};
  for (const auto& v : doc.states) prev.push_back(v.name + "_0"), curr.push_back(v.name + "_1");
  std::vector<std::uint32_t> sizes{static_cast<std::uint32_t>(na)};
  for (auto n : lay.sizes()) sizes.push_back(n);
  std::vector<const std::vector<std::string>*> names{&doc.actions[0].values};
  for (const auto& v : doc.states) names.push_back(&v.values);
  const std::size_t grasp_dim = 1 + lay.hand_vars();
  std::vector<std::uint32_t> masks;
  for (std::uint32_t l = 0; l < 16; ++l) masks.push_back(lay.physical_mask(l));

  // Transitions: a row per (action, state variables), the action slowest.
  std::array<rows, 5> next;
  std::array<std::vector<std::pair<std::uint32_t, real>>, 5> mg;
  for (action_index a = 0; a < na; ++a)
    for (std::size_t t = 0; t < tuples; ++t) {
      if (!state_of[t]) {  // a grasp-on value the task does not have: absorbing
        const auto x = values_of_tuple(t);
        for (std::size_t i = 0; i < nv; ++i) next[i].push(x[i], 1.0), next[i].end_row();
        continue;
      }
      if (!marginals(lay, m.transition(*state_of[t], a), mg))
        throw not_a_product{"transition from " + task.state_name(*state_of[t]) + " under " + task.action_name(a)};
      for (std::size_t i = 0; i < nv; ++i) {
        for (const auto& [v, p] : mg[i]) next[i].push(v, p);
        next[i].end_row();
      }
    }
  for (std::size_t i = 0; i < nv; ++i)
    doc.transitions.push_back(compress({sizes, names, &next[i], &doc.states[i].values, {0, grasp_dim}, masks},
                                       doc.states[i].name + "_1", prev));

  // Observations: which variables every observation reveals, then one observation variable per hidden one.
  std::array<bool, 5> observed{true, true, true, true, true};
  if constexpr (partially_observable) {
    for (action_index a = 0; a < na; ++a)
      for (std::size_t t = 0; t < tuples; ++t) {
        if (!state_of[t]) continue;
        const auto x = lay.values_of(*state_of[t]);
        for (auto [o, p] : task.observation(a, *state_of[t])) {
          if (p == 0.0) continue;
          const auto y = lay.values_of(o);
          for (std::size_t i = 0; i < nv; ++i) observed[i] = observed[i] && x[i] == y[i];
        }
      }
  }
  for (std::size_t i = 0; i < nv; ++i) doc.states[i].observed = observed[i];
  std::array<rows, 5> seen;
  std::array<std::vector<std::string>, 5> obs_values;
  for (std::size_t i = 0; i < nv; ++i) {
    if (observed[i]) continue;
    for (const auto& v : doc.states[i].values) obs_values[i].push_back("o_" + v);
    doc.observations.push_back({"obs_" + doc.states[i].name, obs_values[i], false});
  }
  if (doc.observations.empty()) {
    // Everything observed: one more state variable, hidden and constant, with a one-valued observation.
    // APPL takes a POMDPX whose every state variable is observed down its MDP path, which loaded the
    // 10,584-state Figure 6 MDP in 115 s and reports no bound; with this variable it takes its MOMDP
    // path (11 s, bounds at b0). A flat reader gets the same states (the product times 1).
    doc.states.push_back({"hidden", {"h0"}, false});
    doc.observations.push_back({"obs", {"none"}, false});
    doc.observation_tables.push_back({"obs", {"action", "hidden_1"}, {{{"*", "*", "none"}, {1.0}}}});
  } else if constexpr (partially_observable) {
    for (action_index a = 0; a < na; ++a)
      for (std::size_t t = 0; t < tuples; ++t) {
        if (!state_of[t]) {  // unreachable: it observes itself
          const auto x = values_of_tuple(t);
          for (std::size_t i = 0; i < nv; ++i) seen[i].push(x[i], 1.0), seen[i].end_row();
          continue;
        }
        if (!marginals(lay, task.observation(a, *state_of[t]), mg))
          throw not_a_product{"observation of " + task.state_name(*state_of[t])};
        for (std::size_t i = 0; i < nv; ++i) {
          for (const auto& [v, p] : mg[i]) seen[i].push(v, p);
          seen[i].end_row();
        }
      }
    for (std::size_t i = 0; i < nv; ++i)
      if (!observed[i])
        doc.observation_tables.push_back(compress({sizes, names, &seen[i], &obs_values[i], {0, grasp_dim}, masks},
                                                  "obs_" + doc.states[i].name, curr));
  }

  // The start: a product of per-variable beliefs.
  if (!marginals(lay, task.initial_distribution(), mg)) throw not_a_product{"start distribution"};
  for (std::size_t i = 0; i < nv; ++i) {
    pomdpx_table t{doc.states[i].name + "_0", {}, {}};
    for (const auto& [v, p] : mg[i]) t.entries.push_back({{doc.states[i].values[v]}, {p}});
    doc.initial.push_back(std::move(t));
  }
  if (doc.states.size() > nv) {  // the hidden constant
    doc.initial.push_back({"hidden_0", {}, {{{"h0"}, {1.0}}}});
    doc.transitions.push_back({"hidden_1", {"hidden_0"}, {{{"h0", "h0"}, {1.0}}}});
  }

  // The reward R(s, a) = Σ T(s′|s, a) r(s, a, s′) of the task, over the action and the previous-state
  // variables. (A reward over current-state variables would be smaller for dtplan's r(s′), but APPL
  // expands such a function over |S|·|A|·|S|: 650 MB for a 256-state task.)
  rows f;
  for (action_index a = 0; a < na; ++a)
    for (std::size_t t = 0; t < tuples; ++t) {
      f.push(0, state_of[t] ? m.reward(*state_of[t], a) : 0.0);  // the product's extra values: absorbing, 0
      f.end_row();
    }
  doc.rewards.push_back(compress({sizes, names, &f, nullptr, {0, grasp_dim}, masks}, "reward", prev));
  return doc;
}

}  // namespace catch_factored_detail

/// The catch task (`mdp<C>` or `pomdp<C>`) as a factored POMDPX document (see the file comment).
/// Throws `error` when a successor, observation or start distribution is not the product of its
/// per-variable marginals even with the hand as one variable (the factored file could not hold the task).
template <class Task>
  requires CatchStateParts<std::decay_t<decltype(catch_factored_detail::model_of(std::declval<const Task&>()))>>
[[nodiscard]] factored_pomdpx catch_factored_pomdpx(const Task& task) {
  const auto& m = catch_factored_detail::model_of(task);
  try {
    return catch_factored_detail::compose(task, m, true);
  } catch (const catch_factored_detail::not_a_product&) {
  }
  try {
    return catch_factored_detail::compose(task, m, false);
  } catch (const catch_factored_detail::not_a_product& e) {
    throw error({.message = "the catch task's " + e.what + " is not a product of per-variable distributions",
                 .expected = "independent hand, grasp and ball factors", .hint = "write the flat .pomdpx instead"});
  }
}

}  // namespace dtplan
