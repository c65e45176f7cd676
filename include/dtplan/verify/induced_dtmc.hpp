#pragma once
/// \file
/// `induce(model, policy)`: the DTMC that a policy induces on an MDP (the paper's
/// section 6), as a view over the model and the policy, not a copy.
///
/// P(s, s') = Σ_a π(a | s) T(s' | s, a). The chain is a `Dtmc` and a Boost.Graph
/// (IncidenceGraph, VertexListGraph; see dtmc_graph.hpp): graph algorithms and the
/// checker walk the model's own transition rows through the policy.
///
/// To evaluate a policy under a model other than the one it was planned for (the
/// paper's case: plan with noise σ, check with σ′ or μ ≠ 0), induce on the other
/// model: `induce(model_sigma2, policy_planned_with_sigma1)`. The state spaces must
/// agree (same number of states and actions); that is checked.
///
/// Labels are `state_set` bitsets: those the model offers through a `labels()`
/// member (a range of {name, state_set}), `"init"` (the support of the start
/// distribution) unless the model names it, and any user predicate on states
/// passed as a `state_label`.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/concepts/policy.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/labels.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify/dtmc_graph.hpp>

#include <algorithm>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace dtplan {

/// A label by predicate: the states s with `holds(s)` carry `name`.
struct state_label {
  std::string name;
  std::function<bool(state_index)> holds;
};

namespace detail {
template <class P>
concept randomised_tabular_policy = requires(const P& p, state_index s) {
  { p.distribution(s) } -> Distribution;
  { p.num_states() } -> std::convertible_to<std::size_t>;
};
template <class M>
concept labelled_model = requires(const M& m) {
  { std::begin(m.labels()) };
  { std::get<0>(*std::begin(m.labels())) } -> std::convertible_to<std::string_view>;
  { std::get<1>(*std::begin(m.labels())) } -> std::convertible_to<const state_set&>;
};
}  // namespace detail

/// The chain induced by policy P on MDP M. Holds pointers: the model and the
/// policy must outlive it. Construction is O(|S|) (labels, rewards, checks); every
/// transition is read from the model when asked for.
///
/// \tparam M an `Mdp` (`TabularMdp` rows are read in place)
/// \tparam P `deterministic_policy`, `randomised_policy`, or any `PolicyFor<P, state_index>`
template <Mdp M, class P>
  requires PolicyFor<P, state_index> || detail::randomised_tabular_policy<P>
class induced_dtmc {
 public:
  static constexpr bool randomised = detail::randomised_tabular_policy<P>;
  using row_type = std::remove_cvref_t<decltype(std::declval<const M&>().transition(state_index{}, action_index{}))>;

  induced_dtmc(const M& model, const P& policy, std::span<const state_label> extra_labels = {})
      : model_(&model), policy_(&policy) {
    const std::size_t n = model.num_states();
    if constexpr (requires { policy.num_states(); }) {
      if (policy.num_states() != n)
        throw error({.message = "the policy does not fit the model",
                     .expected = "a policy over " + std::to_string(n) + " states",
                     .found = std::to_string(policy.num_states()) + " states",
                     .hint = "a policy can be checked under another model only if the state spaces agree"});
    }
    const std::size_t num_actions = model.num_actions();
    state_rewards_.assign(n, 0.0);
    for (state_index s = 0; s < n; ++s) {
      if constexpr (randomised) {
        const auto& d = policy.distribution(s);
        for (auto [a, q] : d) {
          if (a >= num_actions) throw bad_action(s, a, num_actions);
          state_rewards_[s] += q * model.reward(s, a);
        }
      } else {
        const action_index a = action(policy, s);
        if (a >= num_actions) throw bad_action(s, a, num_actions);
        state_rewards_[s] = model.reward(s, a);
      }
    }
    if constexpr (detail::labelled_model<M>)
      for (const auto& entry : model.labels()) add_label(std::string(std::get<0>(entry)), std::get<1>(entry));
    if constexpr (requires { model.initial_distribution(); }) {
      for (auto [s, p] : model.initial_distribution())
        if (p > 0.0) initial_.add(s, p);
    } else {
      initial_ = sparse_distribution::point(model.initial_state());
    }
    if (!has_label("init")) {
      state_set init(n);
      for (auto [s, p] : initial_) init.insert(s);
      labels_.emplace_back("init", std::move(init));
    }
    for (const auto& l : extra_labels) add_label(l);
  }

  /// Adds (or replaces) a label.
  induced_dtmc& add_label(std::string name, state_set states) {
    if (states.size() != num_states())
      throw error({.message = "label \"" + name + "\" has the wrong universe size",
                   .expected = std::to_string(num_states()), .found = std::to_string(states.size())});
    for (auto& [n, set] : labels_)
      if (n == name) {
        set = std::move(states);
        return *this;
      }
    labels_.emplace_back(std::move(name), std::move(states));
    return *this;
  }
  /// Adds the states satisfying a predicate as a label; O(|S|) calls of the predicate.
  induced_dtmc& add_label(const state_label& l) {
    state_set set(num_states());
    for (state_index s = 0; s < num_states(); ++s)
      if (l.holds(s)) set.insert(s);
    return add_label(l.name, std::move(set));
  }

  [[nodiscard]] std::size_t num_states() const { return model_->num_states(); }
  /// P(s, ·): the model's row for a deterministic policy, a merged distribution for a randomised one.
  [[nodiscard]] auto successors(state_index s) const {
    if constexpr (randomised) {
      sparse_distribution d;
      for (std::size_t j = 0; j < num_segments(s); ++j) {
        const auto [row, w] = segment(s, j);
        for (auto [t, p] : row) d.add(t, w * p);
      }
      return d;
    } else {
      return model_->transition(s, action(*policy_, s));
    }
  }
  /// The transitions of s as seen by the graph adapter: one row per action with positive probability.
  [[nodiscard]] std::size_t num_segments(state_index s) const {
    if constexpr (randomised)
      return policy_->distribution(s).size();
    else
      return 1;
  }
  [[nodiscard]] std::pair<row_type, real> segment(state_index s, std::size_t j) const {
    if constexpr (randomised) {
      const auto& d = policy_->distribution(s);
      return {model_->transition(s, d.index(j)), d.probability(j)};
    } else {
      return {model_->transition(s, action(*policy_, s)), real{1}};
    }
  }
  /// Transitions with positive probability (a pass over every row: O(non-zeros)).
  [[nodiscard]] std::size_t num_transitions() const {
    std::size_t n = 0;
    for (state_index s = 0; s < num_states(); ++s) for_each_successor(*this, s, [&](state_index, real) { ++n; });
    return n;
  }

  [[nodiscard]] const sparse_distribution& initial_distribution() const noexcept { return initial_; }
  [[nodiscard]] bool has_label(std::string_view name) const { return find_label(labels_, name) != nullptr; }
  [[nodiscard]] const state_set& label(std::string_view name) const {
    return label_or_throw(labels_, name, "pass a state_label to induce() to define it");
  }
  [[nodiscard]] const std::vector<std::pair<std::string, state_set>>& labels() const noexcept { return labels_; }
  /// R(s, π(s)) (expected under π for a randomised policy): the model's reward as a state reward.
  [[nodiscard]] std::span<const real> state_rewards() const noexcept { return state_rewards_; }
  [[nodiscard]] const M& model() const noexcept { return *model_; }
  [[nodiscard]] const P& policy() const noexcept { return *policy_; }

 private:
  static error bad_action(state_index s, std::size_t a, std::size_t num_actions) {
    return error({.message = "the policy chooses an action the model does not have in state " + std::to_string(s),
                  .expected = "an action below " + std::to_string(num_actions), .found = std::to_string(a)});
  }
  const M* model_;
  const P* policy_;
  std::vector<std::pair<std::string, state_set>> labels_;
  std::vector<real> state_rewards_;
  sparse_distribution initial_;
};

/// The DTMC induced by `policy` on `model` (see the file comment); labels from the
/// model, "init", and the given predicates. O(|S|); the model and policy must outlive it.
template <Mdp M, class P>
[[nodiscard]] induced_dtmc<M, P> induce(const M& model, const P& policy, std::span<const state_label> labels = {}) {
  return induced_dtmc<M, P>(model, policy, labels);
}
template <Mdp M, class P>
[[nodiscard]] induced_dtmc<M, P> induce(const M& model, const P& policy, std::initializer_list<state_label> labels) {
  return induced_dtmc<M, P>(model, policy, std::span<const state_label>(labels.begin(), labels.size()));
}
// A temporary policy would dangle.
template <Mdp M, class P>
void induce(const M&, P&&, std::span<const state_label> = {})
  requires(!std::is_lvalue_reference_v<P>)
= delete;

}  // namespace dtplan

template <class M, class P>
struct boost::graph_traits<dtplan::induced_dtmc<M, P>>
    : dtplan::detail::dtmc_graph_traits<dtplan::induced_dtmc<M, P>> {};
