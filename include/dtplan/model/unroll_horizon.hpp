#pragma once
/// \file
/// `unroll_horizon(m, H)`: the H-step problem of a POMDP as a POMDP with an absorbing end, so
/// that the infinite-horizon solvers (SARSOP's, with γ = 1 by its absorbing-goal analysis) solve
/// a finite horizon given by the user.
///
/// State (s, t) for steps t = 0 .. H−1 is t·|S| + s; the end state H·|S| is absorbing with reward
/// 0 under every action. (s, t) moves as s does, to (s′, t+1), and from the last step t = H−1 to
/// the end; rewards R(s, a) and observations O(· | a, s′) are those of m (the end emits
/// observation 0: nothing is decided after it). The start belief is b0 on the slice t = 0, and
/// the discount is m's. So V_unrolled(b0 at t = 0) = the H-step value of m at b0, and every
/// history-dependent policy of one is one of the other. Size: H·|S| + 1 states, H·nnz(T) + |A|
/// transitions.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace dtplan {

[[nodiscard]] inline sparse_pomdp unroll_horizon(const sparse_pomdp& m, std::size_t horizon) {
  const std::size_t ns = m.num_states(), na = m.num_actions();
  if (horizon == 0)
    throw error({.message = "invalid horizon", .expected = "at least one step", .found = "0"});
  if (horizon > (std::numeric_limits<state_index>::max() - 1) / std::max<std::size_t>(ns, 1))
    throw error({.message = "horizon too long to unroll",
                 .expected = "horizon * states < 2^32",
                 .found = std::to_string(horizon) + " steps of " + std::to_string(ns) + " states"});
  const std::size_t unrolled = horizon * ns + 1;
  const auto end = static_cast<state_index>(unrolled - 1);

  std::vector<nnz_index> offsets{0};
  std::vector<state_index> columns;
  std::vector<real> probabilities, rewards;
  offsets.reserve(unrolled * na + 1);
  columns.reserve(horizon * m.num_transitions() + na);
  probabilities.reserve(columns.capacity());
  rewards.reserve(unrolled * na);
  for (std::size_t t = 0; t < horizon; ++t)
    for (std::size_t s = 0; s < ns; ++s)
      for (std::size_t a = 0; a < na; ++a) {
        if (t + 1 < horizon) {
          for (auto [s2, p] : m.transition(static_cast<state_index>(s), static_cast<action_index>(a))) {
            columns.push_back(static_cast<state_index>((t + 1) * ns + s2));
            probabilities.push_back(p);
          }
        } else {
          columns.push_back(end);
          probabilities.push_back(1.0);
        }
        offsets.push_back(columns.size());
        rewards.push_back(m.reward(static_cast<state_index>(s), static_cast<action_index>(a)));
      }
  for (std::size_t a = 0; a < na; ++a) {
    columns.push_back(end);
    probabilities.push_back(1.0);
    offsets.push_back(columns.size());
    rewards.push_back(0.0);
  }

  // O(· | a, (s′, t)) = O(· | a, s′); the end emits observation 0.
  std::vector<nnz_index> obs_offsets{0};
  std::vector<observation_index> obs_columns;
  std::vector<real> obs_probabilities;
  obs_offsets.reserve(na * unrolled + 1);
  for (std::size_t a = 0; a < na; ++a) {
    for (std::size_t t = 0; t < horizon; ++t)
      for (std::size_t s = 0; s < ns; ++s) {
        for (auto [o, q] : m.observation(static_cast<action_index>(a), static_cast<state_index>(s))) {
          obs_columns.push_back(o);
          obs_probabilities.push_back(q);
        }
        obs_offsets.push_back(obs_columns.size());
      }
    obs_columns.push_back(0);
    obs_probabilities.push_back(1.0);
    obs_offsets.push_back(obs_columns.size());
  }

  model_metadata meta = m.metadata();
  if (!meta.state_names.empty()) {
    std::vector<std::string> names;
    names.reserve(unrolled);
    for (std::size_t t = 0; t < horizon; ++t)
      for (std::size_t s = 0; s < ns; ++s) names.push_back(meta.state_names[s] + "@" + std::to_string(t));
    names.emplace_back("end");
    meta.state_names = std::move(names);
  }
  sparse_mdp mdp(static_cast<state_index>(unrolled), m.num_actions(), std::move(offsets), std::move(columns),
                 std::move(probabilities), std::move(rewards), m.discount(), m.initial_belief()  /* slice t = 0 keeps the indices */,
                 std::move(meta));
  return sparse_pomdp(std::move(mdp), m.num_observations(), std::move(obs_offsets), std::move(obs_columns),
                      std::move(obs_probabilities));
}

}  // namespace dtplan
