#pragma once
/// \file
/// `Dtmc<M>` and its refinement `TabularDtmc<M>`.
///
/// `Dtmc<M>`, for `const M& m`, `state_index s`, `std::string_view name`:
/// - `m.num_states()`;
/// - `m.successors(s)` → a `Distribution` over next states;
/// - `m.initial_distribution()` → a `Distribution` over states;
/// - `m.has_label(name)` → bool; `m.label(name)` → the `state_set` of states carrying it
///   (throws `error` for an unknown label);
/// - `m.state_rewards()` → per-state rewards (empty when the chain has none).
///
/// `TabularDtmc<M>` adds the CSR arrays: row s spans `columns()[row_offsets()[s] .. [s+1])`.
#include <dtplan/concepts/distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>

#include <concepts>
#include <span>
#include <string_view>

namespace dtplan {

template <class M>
concept Dtmc = requires(const M& m, state_index s, std::string_view name) {
  { m.num_states() } -> std::convertible_to<std::size_t>;
  { m.successors(s) } -> Distribution;
  { m.initial_distribution() } -> Distribution;
  { m.has_label(name) } -> std::convertible_to<bool>;
  { m.label(name) } -> std::convertible_to<const state_set&>;
  { m.state_rewards() } -> std::convertible_to<std::span<const real>>;
};

template <class M>
concept TabularDtmc = Dtmc<M> && requires(const M& m) {
  { m.row_offsets() } -> std::convertible_to<std::span<const nnz_index>>;
  { m.columns() } -> std::convertible_to<std::span<const state_index>>;
  { m.probabilities() } -> std::convertible_to<std::span<const real>>;
};

}  // namespace dtplan
