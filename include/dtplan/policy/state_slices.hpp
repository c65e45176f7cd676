#pragma once
/// \file
/// `state_slices`: a partition of a POMDP's states that every observation pins down, so that a
/// belief reached after one step lies in one slice, and what a point-based solver and an
/// alpha-vector policy need to keep values per slice (a MOMDP's observed part).
///
/// Slices are what mixed observability buys without knowing the model's variables: when an
/// observation tells the agent the value x of some state variables exactly (a POMDPX
/// `fullyObs` variable, a robot's position), every belief after a step is a belief over the other,
/// hidden, variables at one x. An alpha vector backed up at such a belief needs values on that
/// slice only: |S|/|X| numbers instead of |S|, and a backup that visits the slice's rows only.
///
/// - `observation_slices(m)` finds the finest such partition of any `Pomdp` from its observation
///   function alone: states that can emit the same observation after the same action are merged
///   (union-find over the non-zeros of O, O(nnz(O) α(|S|))). A model with no such structure gives
///   one slice.
/// - `slices_from_labels(labels)` takes a given labelling (for a POMDPX file, the joint value of its
///   observed variables, so that slice ids are APPL's `obsValue`s); `check_slices` verifies it.
///
/// Within a slice, states are numbered in increasing order: for a POMDPX file flattened with the
/// first declared variable slowest, that is the joint value of the hidden variables, which is the
/// index APPL's MOMDP policies use.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace dtplan {

inline constexpr std::uint32_t no_slice = std::numeric_limits<std::uint32_t>::max();

struct state_slices {
  std::vector<std::uint32_t> slice_of;            ///< per state: its slice
  std::vector<std::uint32_t> local_of;            ///< per state: its position within its slice
  std::vector<std::vector<state_index>> members;  ///< per slice: its states, increasing

  [[nodiscard]] std::size_t num_states() const noexcept { return slice_of.size(); }
  [[nodiscard]] std::size_t num_slices() const noexcept { return members.size(); }

  /// The slice holding every state of the distribution's support, or `no_slice` when it spans several.
  template <Distribution B>
  [[nodiscard]] std::uint32_t slice_of_support(const B& b) const {
    std::uint32_t c = no_slice;
    for (auto [s, p] : b) {
      if (c == no_slice) c = slice_of[s];
      else if (slice_of[s] != c) return no_slice;
    }
    return c;
  }
};

/// Slices from a label per state (labels need not be contiguous: an unused label is an empty slice).
[[nodiscard]] inline state_slices slices_from_labels(std::vector<std::uint32_t> labels) {
  state_slices out;
  std::uint32_t count = 0;
  for (auto c : labels) {
    if (c == no_slice) throw error("slices_from_labels: a state without a slice");
    count = std::max(count, c + 1);
  }
  out.members.resize(count);
  out.local_of.resize(labels.size());
  for (std::size_t s = 0; s < labels.size(); ++s) {
    auto& m = out.members[labels[s]];
    out.local_of[s] = static_cast<std::uint32_t>(m.size());
    m.push_back(static_cast<state_index>(s));
  }
  out.slice_of = std::move(labels);
  return out;
}

/// The finest partition in which every (action, observation) pair's possible next states share a slice.
template <Pomdp M>
[[nodiscard]] state_slices observation_slices(const M& m) {
  const std::size_t n = m.num_states(), no = m.num_observations();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  constexpr std::uint32_t unseen = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> first(no);
  for (action_index a = 0; a < m.num_actions(); ++a) {
    std::fill(first.begin(), first.end(), unseen);
    for (std::size_t s2 = 0; s2 < n; ++s2)
      for (auto [o, q] : m.observation(a, static_cast<state_index>(s2))) {
        if (!(q > 0.0)) continue;
        if (first[o] == unseen) {
          first[o] = static_cast<std::uint32_t>(s2);
          continue;
        }
        const auto x = find(first[o]), y = find(static_cast<std::uint32_t>(s2));
        if (x != y) parent[std::max(x, y)] = std::min(x, y);
      }
  }
  // Number the slices by their smallest state.
  std::vector<std::uint32_t> id(n, unseen), labels(n);
  std::uint32_t next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const auto r = find(static_cast<std::uint32_t>(s));
    if (id[r] == unseen) id[r] = next++;
    labels[s] = id[r];
  }
  return slices_from_labels(std::move(labels));
}

/// min R(s, a) / (1 − γ): no plan from any state earns less, so a vector may take it off its slice
/// and stay a lower bound (−∞ when γ = 1).
template <Mdp M>
[[nodiscard]] real worst_plan_value(const M& m) {
  if (!(m.discount() < 1.0)) return -std::numeric_limits<real>::infinity();
  real r_min = std::numeric_limits<real>::infinity();
  for (state_index s = 0; s < m.num_states(); ++s)
    for (action_index a = 0; a < m.num_actions(); ++a) r_min = std::min(r_min, m.reward(s, a));
  return r_min / (1.0 - m.discount());
}

/// Throws `error` unless every observation after every action comes from states of one slice.
template <Pomdp M>
void check_slices(const M& m, const state_slices& slices) {
  const std::size_t n = m.num_states();
  if (slices.num_states() != n)
    throw error({.message = "state slices of another model", .expected = std::to_string(n) + " states",
                 .found = std::to_string(slices.num_states())});
  std::vector<std::uint32_t> slice_of_obs(m.num_observations());
  for (action_index a = 0; a < m.num_actions(); ++a) {
    std::fill(slice_of_obs.begin(), slice_of_obs.end(), no_slice);
    for (std::size_t s2 = 0; s2 < n; ++s2)
      for (auto [o, q] : m.observation(a, static_cast<state_index>(s2))) {
        if (!(q > 0.0)) continue;
        auto& c = slice_of_obs[o];
        if (c == no_slice) c = slices.slice_of[s2];
        else if (c != slices.slice_of[s2])
          throw error({.message = "observation " + std::to_string(o) + " after action " + std::to_string(a) +
                                  " comes from states of two slices (" + std::to_string(c) + " and " +
                                  std::to_string(slices.slice_of[s2]) + ")",
                       .expected = "slices that every observation pins down",
                       .hint = "use observation_slices(m), or mark only the variables every observation reveals"});
      }
  }
}

}  // namespace dtplan
