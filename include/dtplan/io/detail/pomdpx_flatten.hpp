#pragma once
/// \file
/// Internal: the last step of reading POMDPX, a compiled document enumerated into a `sparse_pomdp`
/// (the flattening of io/pomdpx.hpp's file comment). Each row is the product of the per-variable
/// distributions, counted before it is built, so the cell limit holds before anything is allocated.
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/pomdpx_compile.hpp>
#include <dtplan/io/detail/pomdpx_diagnostics.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::io_detail {

/// The values of `vars` in the joint value `x` (the first variable most significant).
inline void decode_joint(std::uint32_t x, const std::vector<pomdpx_compiled::variable>& vars,
                         std::vector<std::uint32_t>& out) {
  out.resize(vars.size());
  for (std::size_t i = vars.size(); i-- > 0;) {
    const auto n = static_cast<std::uint32_t>(vars[i].values.size());
    out[i] = x % n;
    x /= n;
  }
}

/// Π of per-variable sparse distributions, as a sorted joint distribution.
inline void joint_product(const std::vector<const std::vector<weighted_index>*>& factors,
                          const std::vector<std::uint32_t>& radix, std::vector<weighted_index>& out) {
  out.assign(1, {0, 1.0});
  std::vector<weighted_index> next;
  for (std::size_t i = 0; i < factors.size(); ++i) {
    next.clear();
    for (const auto& x : out)
      for (const auto& y : *factors[i]) next.push_back({x.index * radix[i] + y.index, x.probability * y.probability});
    out.swap(next);
  }
}

/// Names of joint values: the values joined by '-' (the single value for one variable).
inline std::vector<std::string> joint_names_of(const std::vector<const pomdpx_compiled::variable*>& vars) {
  if (std::all_of(vars.begin(), vars.end(), [](const pomdpx_compiled::variable* v) { return v->anonymous; })) return {};
  std::vector<std::string> names{""};
  for (const pomdpx_compiled::variable* v : vars) {
    std::vector<std::string> next;
    next.reserve(names.size() * v->values.size());
    for (const auto& prefix : names)
      for (const auto& w : v->values) next.push_back(prefix.empty() ? w : prefix + "-" + w);
    names.swap(next);
  }
  return names;
}
/// The same for every variable of `vars`.
inline std::vector<std::string> joint_names(const std::vector<pomdpx_compiled::variable>& vars) {
  std::vector<const pomdpx_compiled::variable*> p;
  for (const auto& v : vars) p.push_back(&v);
  return joint_names_of(p);
}

/// The enumerated POMDP of a compiled document (the flattening of io/pomdpx.hpp's file comment).
inline sparse_pomdp flatten_compiled(const pomdpx_compiled& m, pomdpx_diagnostics& d) {
  using role = pomdpx_compiled::role;
  using table = pomdpx_compiled::table;
  using variable = pomdpx_compiled::variable;
  const std::uint32_t n = m.num_states, na = m.num_actions;
  std::vector<std::uint32_t> s_radix, o_radix;
  for (const auto& v : m.states) s_radix.push_back(static_cast<std::uint32_t>(v.values.size()));
  for (const auto& v : m.observations) o_radix.push_back(static_cast<std::uint32_t>(v.values.size()));
  for (const auto& v : m.states)
    if (v.fully_observed) o_radix.push_back(static_cast<std::uint32_t>(v.values.size()));

  // Transitions, row s·|A| + a. Counted first (a row's non-zeros are the product of its factors'),
  // so that the limit is checked before anything is allocated and the arrays are allocated once:
  // growing them by doubling held up to twice RockSample_11_11's 4 M + 6.7 M non-zeros at the end.
  std::vector<std::uint32_t> s, a, s2;
  std::size_t t_total = 0, o_total = 0;
  for (std::uint32_t x = 0; x < n; ++x) {
    decode_joint(x, m.states, s);
    for (std::uint32_t y = 0; y < na; ++y) {
      decode_joint(y, m.actions, a);
      std::size_t row = 1, obs = 1;
      for (const table& t : m.transitions) row *= t.row_given(s, a, s).size();
      for (const table& t : m.observation_tables) obs *= t.row_given(s, a, s).size();
      t_total += row, o_total += obs;
    }
    if (t_total + o_total > 4 * d.options.max_entries) break;
  }
  d.charge(t_total, "<StateTransitionFunction>");
  d.charge(o_total, "<ObsFunction>");
  std::vector<nnz_index> offsets(std::size_t{n} * na + 1, 0);
  std::vector<state_index> columns;
  std::vector<real> probabilities;
  columns.reserve(t_total);
  probabilities.reserve(t_total);
  std::vector<real> rewards(std::size_t{n} * na, 0.0);
  std::vector<const std::vector<weighted_index>*> factors(m.states.size());
  std::vector<weighted_index> joint;
  for (std::uint32_t x = 0; x < n; ++x) {
    decode_joint(x, m.states, s);
    for (std::uint32_t y = 0; y < na; ++y) {
      decode_joint(y, m.actions, a);
      for (std::size_t i = 0; i < m.states.size(); ++i) factors[i] = &m.transitions[i].row_given(s, a, s);
      joint_product(factors, s_radix, joint);
      const std::size_t row = std::size_t{x} * na + y;
      real reward = 0.0;
      for (const table& r : m.rewards) {
        bool uses_next = false;
        for (const auto& d : r.dims) uses_next |= d.kind == role::curr;
        if (!uses_next) {
          reward += r.values[r.offset(r.dims.size(), s, a, s)];
          continue;
        }
        for (const auto& [z, p] : joint) {
          decode_joint(z, m.states, s2);
          reward += p * r.values[r.offset(r.dims.size(), s, a, s2)];
        }
      }
      rewards[row] = reward;
      for (const auto& [z, p] : joint) {
        columns.push_back(z);
        probabilities.push_back(p);
      }
      offsets[row + 1] = columns.size();
    }
  }
  // Observations, row a·|S| + s′: the observation variables, then the fully observed state variables.
  std::vector<nnz_index> obs_offsets(std::size_t{na} * n + 1, 0);
  std::vector<observation_index> obs_columns;
  std::vector<real> obs_probabilities;
  obs_columns.reserve(o_total);
  obs_probabilities.reserve(o_total);
  std::vector<const std::vector<weighted_index>*> ofactors(o_radix.size());
  std::vector<std::vector<weighted_index>> observed(m.states.size());
  for (std::uint32_t y = 0; y < na; ++y) {
    decode_joint(y, m.actions, a);
    for (std::uint32_t z = 0; z < n; ++z) {
      decode_joint(z, m.states, s2);
      for (std::size_t i = 0; i < m.observations.size(); ++i) ofactors[i] = &m.observation_tables[i].row_given(s2, a, s2);
      std::size_t k = m.observations.size();
      for (std::size_t i = 0; i < m.states.size(); ++i)
        if (m.states[i].fully_observed) {
          observed[i].assign(1, {s2[i], 1.0});
          ofactors[k++] = &observed[i];
        }
      joint_product(ofactors, o_radix, joint);
      for (const auto& [o, p] : joint) {
        obs_columns.push_back(o);
        obs_probabilities.push_back(p);
      }
      obs_offsets[std::size_t{y} * n + z + 1] = obs_columns.size();
    }
  }
  // Initial belief: the product of the per-variable beliefs.
  std::vector<const std::vector<weighted_index>*> ifactors(m.states.size());
  for (std::size_t i = 0; i < m.states.size(); ++i) ifactors[i] = &m.initial[i];
  joint_product(ifactors, s_radix, joint);
  sparse_distribution start;
  for (const auto& [z, p] : joint) start.add(z, p);

  model_metadata meta;
  meta.state_names = joint_names(m.states);
  meta.action_names = joint_names(m.actions);
  std::vector<const variable*> obs_vars;
  for (const auto& v : m.observations) obs_vars.push_back(&v);
  for (const auto& v : m.states)
    if (v.fully_observed) obs_vars.push_back(&v);
  meta.observation_names = joint_names_of(obs_vars);
  meta.source = d.file;
  sparse_mdp mdp(n, na, std::move(offsets), std::move(columns), std::move(probabilities), std::move(rewards),
                 m.discount, std::move(start), std::move(meta));
  return sparse_pomdp(std::move(mdp), m.num_observations, std::move(obs_offsets), std::move(obs_columns),
                      std::move(obs_probabilities));
}

}  // namespace dtplan::io_detail
