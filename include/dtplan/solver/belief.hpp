#pragma once
/// \file
/// Beliefs of a POMDP as sparse vectors, the belief update τ(b, a, o), the
/// observation probability P(o | b, a), and `belief_updater` (POMDPs.jl's
/// `update(updater, b, a, o)`).
///
/// b′(s′) = O(o | a, s′) Σ_s T(s′ | s, a) b(s) / P(o | b, a), with
/// P(o | b, a) = Σ_s′ O(o | a, s′) Σ_s T(s′ | s, a) b(s). An observation with
/// P(o | b, a) = 0 has no successor belief: `try_update` returns nothing and
/// `update` throws an error that says so.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dtplan {

/// A belief: a sparse distribution over states, entries sorted by state, summing to one.
using belief = sparse_distribution;

/// One successor of a belief under an action: the observation, its probability P(o | b, a), and τ(b, a, o).
struct belief_successor {
  observation_index observation = 0;
  real probability = 0.0;
  belief next;
};

/// The workspace of belief updates on model `M`: dense scratch vectors of |S| and |O| entries,
/// reused so that an update allocates only its result. The model must outlive the updater.
/// Not thread-safe: give each thread its own updater.
///
/// \tparam M a `Pomdp`; for `sparse_pomdp` the rows are views into the CSR arrays.
template <Pomdp M>
class belief_updater {
 public:
  explicit belief_updater(const M& m)
      : model_(&m),
        predicted_(m.num_states(), 0.0),
        in_support_(m.num_states(), 0),
        buckets_(m.num_observations()),
        bucket_used_(m.num_observations(), 0) {}

  [[nodiscard]] const M& model() const noexcept { return *model_; }

  /// The predicted next-state distribution Σ_s T(· | s, a) b(s) (sums to one when b does).
  /// Complexity: O(Σ_{s ∈ supp b} |T(·|s,a)| + k log k), k the size of the result.
  [[nodiscard]] belief predict(const belief& b, action_index a) {
    scatter_prediction(b, a);
    belief out;
    for (state_index s : support_) out.add(s, predicted_[s]);
    clear_prediction();
    return out;
  }

  /// P(o | b, a).
  [[nodiscard]] real observation_probability(const belief& b, action_index a, observation_index o) {
    scatter_prediction(b, a);
    real total = 0.0;
    for (state_index s : support_)
      for (auto [obs, q] : model_->observation(a, s))
        if (obs == o) total += q * predicted_[s];
    clear_prediction();
    return total;
  }

  /// τ(b, a, o), or nothing when P(o | b, a) = 0.
  [[nodiscard]] std::optional<belief> try_update(const belief& b, action_index a, observation_index o) {
    scatter_prediction(b, a);
    belief out;
    real total = 0.0;
    for (state_index s : support_)
      for (auto [obs, q] : model_->observation(a, s))
        if (obs == o && q * predicted_[s] > 0.0) {
          out.add(s, q * predicted_[s]);
          total += q * predicted_[s];
        }
    clear_prediction();
    if (!(total > 0.0)) return std::nullopt;
    return normalised(std::move(out), total);
  }

  /// Every successor with positive probability, in increasing observation order.
  /// Complexity: one prediction plus O(Σ_{s′} |O(·|a,s′)|) over the predicted support.
  void successors(const belief& b, action_index a, std::vector<belief_successor>& out) {
    out.clear();
    scatter_prediction(b, a);
    for (state_index s : support_)
      for (auto [o, q] : model_->observation(a, s)) {
        const real w = q * predicted_[s];
        if (!(w > 0.0)) continue;
        if (!bucket_used_[o]) bucket_used_[o] = 1, used_observations_.push_back(o);
        buckets_[o].push_back({s, w});
      }
    clear_prediction();
    std::sort(used_observations_.begin(), used_observations_.end());
    for (observation_index o : used_observations_) {
      auto& bucket = buckets_[o];
      real total = 0.0;
      for (const auto& e : bucket) total += e.probability;
      belief next;
      next.reserve(bucket.size());  // exact: the tree keeps these beliefs, so no growth slack
      for (const auto& e : bucket) next.add(e.index, e.probability / total);
      out.push_back({o, total, std::move(next)});
      bucket.clear();
      bucket_used_[o] = 0;
    }
    used_observations_.clear();
  }

 private:
  static belief normalised(belief unnormalised, real total) {
    belief out;
    for (auto [s, p] : unnormalised) out.add(s, p / total);
    return out;
  }

  void scatter_prediction(const belief& b, action_index a) {
    for (auto [s, p] : b) {
      if (p == 0.0) continue;
      for (auto [next, t] : model_->transition(s, a)) {
        if (!in_support_[next]) in_support_[next] = 1, support_.push_back(next);
        predicted_[next] += p * t;
      }
    }
    std::sort(support_.begin(), support_.end());
  }
  void clear_prediction() {
    for (state_index s : support_) predicted_[s] = 0.0, in_support_[s] = 0;
    support_.clear();
  }

  const M* model_;
  std::vector<real> predicted_;
  std::vector<unsigned char> in_support_;
  std::vector<state_index> support_;
  std::vector<std::vector<weighted_index>> buckets_;
  std::vector<unsigned char> bucket_used_;
  std::vector<observation_index> used_observations_;
};

/// τ(b, a, o). Throws `error` when P(o | b, a) = 0: the observation cannot follow
/// action a from this belief, so there is no successor to report.
template <Pomdp M>
[[nodiscard]] belief update(belief_updater<M>& u, const belief& b, action_index a, observation_index o) {
  if (a >= u.model().num_actions() || o >= u.model().num_observations())
    throw error({.message = "belief update with an index out of range",
                 .expected = "action < " + std::to_string(u.model().num_actions()) + " and observation < " +
                             std::to_string(u.model().num_observations()),
                 .found = "action " + std::to_string(a) + ", observation " + std::to_string(o)});
  auto next = u.try_update(b, a, o);
  if (!next)
    throw error({.message = "observation " + std::to_string(o) + " has probability zero after action " +
                            std::to_string(a) + " from this belief",
                 .hint = "check P(o | b, a) with observation_probability() first, or use try_update()"});
  return std::move(*next);
}

/// The start belief b0 of `m`, renormalised: model files round their start vectors
/// (0.333333 × 3), and the sawtooth bound needs beliefs that sum to one exactly.
template <Pomdp M>
[[nodiscard]] belief initial_belief(const M& m) {
  belief b;
  for (auto [s, p] : m.initial_belief())
    if (p > 0.0) b.add(s, p);
  b.normalise();
  return b;
}

}  // namespace dtplan
