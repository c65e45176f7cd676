#pragma once
/// \file
/// `Mdp<M>` and its refinement `TabularMdp<M>`.
///
/// `Mdp<M>`, for `const M& m`, `state_index s`, `action_index a`:
/// - `m.num_states()`, `m.num_actions()` → sizes; every action is available in every state;
/// - `m.discount()` → γ ∈ (0, 1];
/// - `m.reward(s, a)` → the expected immediate reward R(s, a);
/// - `m.transition(s, a)` → a `Distribution` over next states (may be computed on the fly);
/// - `m.initial_state()` → the start state (the most probable one when the start is a distribution).
///
/// `TabularMdp<M>` adds direct access to the row-grouped CSR arrays, for loops
/// that stream them: row r = s·|A| + a spans `columns()[row_offsets()[r] .. row_offsets()[r+1])`,
/// `rewards()[r]` is R(s, a), and `initial_distribution()` is the start distribution.
#include <dtplan/concepts/distribution.hpp>
#include <dtplan/fwd.hpp>

#include <concepts>
#include <cstddef>
#include <span>

namespace dtplan {

template <class M>
concept Mdp = requires(const M& m, state_index s, action_index a) {
  { m.num_states() } -> std::convertible_to<std::size_t>;
  { m.num_actions() } -> std::convertible_to<std::size_t>;
  { m.discount() } -> std::convertible_to<real>;
  { m.reward(s, a) } -> std::convertible_to<real>;
  { m.transition(s, a) } -> Distribution;
  { m.initial_state() } -> std::convertible_to<state_index>;
};

template <class M>
concept TabularMdp = Mdp<M> && requires(const M& m) {
  { m.row_offsets() } -> std::convertible_to<std::span<const nnz_index>>;
  { m.columns() } -> std::convertible_to<std::span<const state_index>>;
  { m.probabilities() } -> std::convertible_to<std::span<const real>>;
  { m.rewards() } -> std::convertible_to<std::span<const real>>;
  { m.initial_distribution() } -> Distribution;
};

}  // namespace dtplan
