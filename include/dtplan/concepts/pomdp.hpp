#pragma once
/// \file
/// `Pomdp<M>` and its refinement `TabularPomdp<M>`.
///
/// `Pomdp<M>` is an `Mdp<M>` plus, for `action_index a`, `state_index s2`:
/// - `m.num_observations()`;
/// - `m.observation(a, s2)` → a `Distribution` over observations, O(o | a, s′);
/// - `m.initial_belief()` → a `Distribution` over states, b0.
/// The reward is the expected immediate reward R(s, a) of `Mdp`.
///
/// `TabularPomdp<M>` is a `TabularMdp` whose observations are CSR too: row
/// a·|S| + s′ spans `observation_columns()[observation_row_offsets()[row] .. [row+1])`.
#include <dtplan/concepts/mdp.hpp>

namespace dtplan {

template <class M>
concept Pomdp = Mdp<M> && requires(const M& m, action_index a, state_index s2) {
  { m.num_observations() } -> std::convertible_to<std::size_t>;
  { m.observation(a, s2) } -> Distribution;
  { m.initial_belief() } -> Distribution;
};

template <class M>
concept TabularPomdp = Pomdp<M> && TabularMdp<M> && requires(const M& m) {
  { m.observation_row_offsets() } -> std::convertible_to<std::span<const nnz_index>>;
  { m.observation_columns() } -> std::convertible_to<std::span<const observation_index>>;
  { m.observation_probabilities() } -> std::convertible_to<std::span<const real>>;
};

}  // namespace dtplan
