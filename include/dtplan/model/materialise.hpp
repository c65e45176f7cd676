#pragma once
/// \file
/// `materialise(task)`: the paper's Domain Generator. Enumerates every state and action of an
/// implicit model and writes the explicit tables (`sparse_mdp`, or `sparse_pomdp` with the
/// observation table too).
///
/// Works on any `Mdp` / `Pomdp`. Every row is checked as it is written (indices in range and
/// strictly increasing, probabilities in [0, 1] summing to one within 1e-9, finite rewards) and
/// the first bad row is an `error` naming it: nothing wrong is written silently.
/// Complexity: O(|S|·|A|·successors), plus O(|A|·|S|·observations) for a POMDP.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <chrono>
#include <limits>
#include <cmath>
#include <string>
#include <vector>

namespace dtplan {

struct materialise_options {
  bool names = false;              ///< store state / action / observation names when the model has them
  progress_callback progress{};    ///< called every `report_every` states, stage "materialise"
  std::size_t report_every = 100000;
  std::string source = "dtplan materialise";
};

namespace detail {

/// Appends one row, checking it; `what()` names the row and is called only on an error.
template <class Row, class What>
void append_row(const Row& row, std::size_t num_columns, std::vector<std::uint32_t>& columns,
                std::vector<real>& values, const What& what) {
  real sum = 0.0;
  long long last = -1;
  for (auto [j, p] : row) {
    if (j >= num_columns || static_cast<long long>(j) <= last || !(p >= 0.0 && p <= 1.0))
      throw error({.message = "malformed " + what(),
                   .expected = "indices below " + std::to_string(num_columns) +
                               ", strictly increasing, probabilities in [0, 1]",
                   .found = "index " + std::to_string(j) + " with probability " + std::to_string(p)});
    last = j;
    if (p == 0.0) continue;
    columns.push_back(static_cast<std::uint32_t>(j));
    values.push_back(p);
    sum += p;
  }
  if (!(std::abs(sum - 1.0) <= default_sum_tolerance))
    throw error({.message = what() + " does not sum to one", .expected = "1 within 1e-9", .found = std::to_string(sum)});
}

template <class M>
sparse_mdp materialise_mdp(const M& m, const materialise_options& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t ns = m.num_states(), na = m.num_actions();
  if (ns == 0 || na == 0 || ns > std::numeric_limits<state_index>::max())
    throw error({.message = "cannot materialise a model of this size", .expected = "1 to 2^32 - 1 states, >= 1 action",
                 .found = std::to_string(ns) + " states, " + std::to_string(na) + " actions"});
  std::vector<nnz_index> offsets;
  offsets.reserve(ns * na + 1);
  offsets.push_back(0);
  std::vector<state_index> columns;
  std::vector<real> values, rewards(ns * na);
  {  // Reserve from a sample of rows spread over the states: regrowing ~10 MB arrays costs more than the rows.
    std::size_t sampled = 0, entries = 0;
    for (std::size_t s = 0; s < ns; s += std::max<std::size_t>(1, ns / 64), ++sampled)
      for (std::size_t a = 0; a < na; ++a)
        entries += m.transition(static_cast<state_index>(s), static_cast<action_index>(a)).size();
    const std::size_t estimate = ns * na * (entries + sampled * na - 1) / (sampled * na) * 5 / 4 + 16;
    columns.reserve(estimate);
    values.reserve(estimate);
  }
  for (std::size_t s = 0; s < ns; ++s) {
    for (std::size_t a = 0; a < na; ++a) {
      const auto si = static_cast<state_index>(s);
      const auto ai = static_cast<action_index>(a);
      append_row(m.transition(si, ai), ns, columns, values, [&] {
        return "transition row (state " + std::to_string(s) + ", action " + std::to_string(a) + ")";
      });
      const real r = m.reward(si, ai);
      if (!std::isfinite(r))
        throw error({.message = "reward R(" + std::to_string(s) + ", " + std::to_string(a) + ") is not finite",
                     .expected = "a finite reward", .found = std::to_string(r)});
      rewards[s * na + a] = r;
      offsets.push_back(columns.size());
    }
    if (o.progress && (s + 1) % o.report_every == 0) {
      progress_report rep;
      rep.stage = "materialise";
      rep.iteration = s + 1;
      rep.size = ns;
      rep.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      o.progress(rep);
    }
  }
  sparse_distribution initial;
  if constexpr (requires { m.initial_distribution(); }) {
    for (auto [s, p] : m.initial_distribution()) initial.add(s, p);
  } else {
    initial = sparse_distribution::point(m.initial_state());
  }
  model_metadata meta;
  meta.source = o.source;
  if (o.names) {
    if constexpr (requires { m.state_name(state_index{}); }) {
      meta.state_names.reserve(ns);
      for (std::size_t s = 0; s < ns; ++s) meta.state_names.push_back(m.state_name(static_cast<state_index>(s)));
    }
    if constexpr (requires { m.action_name(action_index{}); }) {
      for (std::size_t a = 0; a < na; ++a) meta.action_names.push_back(m.action_name(static_cast<action_index>(a)));
    }
  }
  return sparse_mdp(static_cast<state_index>(ns), static_cast<action_index>(na), std::move(offsets),
                    std::move(columns), std::move(values), std::move(rewards), m.discount(), std::move(initial),
                    std::move(meta));
}

}  // namespace detail

/// The explicit tables of an MDP (for a POMDP, the overload below also writes O).
template <Mdp M>
[[nodiscard]] sparse_mdp materialise(const M& m, const materialise_options& options = {}) {
  return detail::materialise_mdp(m, options);
}

/// The explicit tables of a POMDP: T, R, γ, b0 and O(· | a, s′) for every action and next state.
template <Pomdp M>
[[nodiscard]] sparse_pomdp materialise(const M& m, const materialise_options& options = {}) {
  sparse_mdp underlying = detail::materialise_mdp(m, options);
  const std::size_t ns = m.num_states(), na = m.num_actions(), no = m.num_observations();
  if (no == 0 || no > std::numeric_limits<observation_index>::max())
    throw error({.message = "cannot materialise this observation space", .expected = "1 to 2^32 - 1 observations",
                 .found = std::to_string(no)});
  std::vector<nnz_index> offsets;
  offsets.reserve(na * ns + 1);
  offsets.push_back(0);
  std::vector<observation_index> columns;
  std::vector<real> values;
  for (std::size_t a = 0; a < na; ++a)
    for (std::size_t s = 0; s < ns; ++s) {
      detail::append_row(m.observation(static_cast<action_index>(a), static_cast<state_index>(s)), no, columns, values,
                         [&] { return "observation row (action " + std::to_string(a) + ", next state " + std::to_string(s) + ")"; });
      offsets.push_back(columns.size());
    }
  if (options.names) {
    if constexpr (requires { m.observation_name(observation_index{}); }) {
      model_metadata meta = underlying.metadata();
      for (std::size_t o = 0; o < no; ++o) meta.observation_names.push_back(m.observation_name(static_cast<observation_index>(o)));
      // sparse_mdp is immutable: rebuild it around the same arrays with the extended metadata.
      underlying = sparse_mdp(underlying.num_states(), underlying.num_actions(),
                              {underlying.row_offsets().begin(), underlying.row_offsets().end()},
                              {underlying.columns().begin(), underlying.columns().end()},
                              {underlying.probabilities().begin(), underlying.probabilities().end()},
                              {underlying.rewards().begin(), underlying.rewards().end()}, underlying.discount(),
                              underlying.initial_distribution(), std::move(meta));
    }
  }
  return sparse_pomdp(std::move(underlying), static_cast<observation_index>(no), std::move(offsets), std::move(columns),
                      std::move(values));
}

}  // namespace dtplan

namespace dtplan {

/// The MDP as a POMDP with full observability: one observation per state, O(s′ | a, s′) = 1
/// (how the paper's DDL generator wrote its MDPs for a POMDP planner). Observation names are the
/// state names when the MDP has them. Complexity: O(|A|·|S|) on top of a copy of the tables.
[[nodiscard]] inline sparse_pomdp fully_observable(const sparse_mdp& m) {
  const std::size_t ns = m.num_states(), na = m.num_actions();
  std::vector<nnz_index> offsets(na * ns + 1);
  std::vector<observation_index> columns(na * ns);
  for (std::size_t r = 0; r <= na * ns; ++r) offsets[r] = r;
  for (std::size_t a = 0; a < na; ++a)
    for (std::size_t s = 0; s < ns; ++s) columns[a * ns + s] = static_cast<observation_index>(s);
  model_metadata meta = m.metadata();
  if (!meta.state_names.empty() && meta.observation_names.empty())
    for (const auto& n : meta.state_names) meta.observation_names.push_back("o_" + n);
  sparse_mdp copy(m.num_states(), m.num_actions(), {m.row_offsets().begin(), m.row_offsets().end()},
                  {m.columns().begin(), m.columns().end()}, {m.probabilities().begin(), m.probabilities().end()},
                  {m.rewards().begin(), m.rewards().end()}, m.discount(), m.initial_distribution(), std::move(meta));
  return sparse_pomdp(std::move(copy), static_cast<observation_index>(ns), std::move(offsets), std::move(columns),
                      std::vector<real>(na * ns, 1.0));
}

}  // namespace dtplan
