#pragma once
/// \file
/// `pomdp<Config>`: the composed task of `mdp<Config>` with the paper's observation model.
///
/// Observations are the task's states as the robot senses them (|O| = |S|). For each state s′,
/// O(· | a, s′) is a Gaussian over the `neighbours` states nearest to s′: the states with the
/// same grasp flag and object sample whose hand cells are nearest to s′'s hand cell (Euclidean
/// distance in grid steps, ties broken by the lower index; s′ itself at distance 0 is one of
/// them), weighted by exp(−(d − μ)² / 2σ²) and normalised (the paper's construction, section
/// 5.3). σ = 0 is full observability. Sensing the hand relative to a static ball this way is
/// the same as sensing the ball's position relative to the hand with Gaussian error.
/// The start belief b0 is the observation model around the start state, O(· | s0) read as a
/// distribution over states: the robot's first sensing of where it is.
///
/// The ball's sample may be sensed with noise too (`sample_sigma` > 0 and `sample_neighbours` > 1,
/// for a moving ball): the sensed sample is then one of the `sample_neighbours` samples nearest to
/// the true one (by |k′ − k|, ties to the lower sample), weighted by exp(−(k′ − k)² / 2σ_k²),
/// independently of the hand's error; O(o | a, s′) is the product of the two weights over the
/// states (hand cell, grasp, sensed sample) that exist, renormalised. With the default (σ_k 0, one
/// sample) the sample is seen exactly, as the paper's POMDP sees it.
///
/// The workspace must be a grid (`cell_of`, `index_of`, `count` as `uniform_grid<3>` has).
/// Complexity: `observation` O(r³ log r³) for the search cube of half-width r ≈ neighbours^(1/3).
#include <dtplan/model/task_mdp.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

namespace dtplan {

/// The paper's observation model: a Gaussian (μ, σ in grid steps) over `neighbours` nearest states.
struct observation_noise {
  real mu = 0.0;
  real sigma = 1.0;
  std::size_t neighbours = 7;  ///< the state and its 6 face neighbours: symmetric on a 3-D grid
  real sample_sigma = 0.0;             ///< σ of the sensed ball sample, in samples (0: seen exactly)
  std::size_t sample_neighbours = 1;   ///< samples the sensed one is drawn from (1: seen exactly)
};

template <TaskConfig C>
class pomdp {
 public:
  using mdp_type = mdp<C>;
  using parameters = typename mdp_type::parameters;
  using distribution_type = small_distribution<64>;

  /// Throws `error` as `mdp<C>` does, for σ < 0 or a neighbour count outside 1..64, and when the
  /// hand's and the sample's neighbour counts together exceed 64 outcomes.
  pomdp(parameters p, observation_noise obs) : mdp_(std::move(p)), obs_(obs) {
    if (!(obs_.sigma >= 0.0) || !std::isfinite(obs_.sigma) || !std::isfinite(obs_.mu))
      throw error({.message = "invalid observation noise", .expected = "finite mu and sigma >= 0",
                   .found = "mu " + std::to_string(obs_.mu) + ", sigma " + std::to_string(obs_.sigma)});
    if (obs_.neighbours == 0 || obs_.neighbours > distribution_type::capacity)
      throw error({.message = "invalid observation neighbour count",
                   .expected = "1 to " + std::to_string(distribution_type::capacity),
                   .found = std::to_string(obs_.neighbours)});
    if (!(obs_.sample_sigma >= 0.0) || !std::isfinite(obs_.sample_sigma) || obs_.sample_neighbours == 0 ||
        obs_.neighbours * obs_.sample_neighbours > distribution_type::capacity)
      throw error({.message = "invalid observation noise of the ball sample",
                   .expected = "sample_sigma >= 0 and 1 <= sample_neighbours, with neighbours x sample_neighbours <= " +
                               std::to_string(distribution_type::capacity),
                   .found = "sample_sigma " + std::to_string(obs_.sample_sigma) + ", sample_neighbours " +
                            std::to_string(obs_.sample_neighbours) + ", neighbours " + std::to_string(obs_.neighbours)});
  }

  [[nodiscard]] const mdp_type& underlying() const noexcept { return mdp_; }
  [[nodiscard]] const observation_noise& observation_model() const noexcept { return obs_; }

  [[nodiscard]] std::size_t num_states() const noexcept { return mdp_.num_states(); }
  [[nodiscard]] std::size_t num_actions() const noexcept { return mdp_.num_actions(); }
  [[nodiscard]] std::size_t num_observations() const noexcept { return mdp_.num_states(); }
  [[nodiscard]] real discount() const noexcept { return mdp_.discount(); }
  [[nodiscard]] real reward(state_index s, action_index a) const { return mdp_.reward(s, a); }
  [[nodiscard]] auto transition(state_index s, action_index a) const { return mdp_.transition(s, a); }
  [[nodiscard]] state_index initial_state() const noexcept { return mdp_.initial_state(); }
  [[nodiscard]] std::string state_name(state_index s) const { return mdp_.state_name(s); }
  [[nodiscard]] std::string action_name(action_index a) const { return mdp_.action_name(a); }
  [[nodiscard]] std::string observation_name(observation_index o) const { return "o_" + mdp_.state_name(o); }

  /// b0 = O(· | s0) over states.
  [[nodiscard]] sparse_distribution initial_belief() const {
    sparse_distribution b;
    for (auto [s, p] : sensed(mdp_.initial_state())) b.add(s, p);
    return b;
  }
  [[nodiscard]] sparse_distribution initial_distribution() const { return initial_belief(); }

  /// O(· | a, s′); the action does not matter.
  [[nodiscard]] distribution_type observation(action_index, state_index next) const { return sensed(next); }

 private:
  [[nodiscard]] bool sample_noisy() const noexcept {
    return obs_.sample_sigma > 0.0 && obs_.sample_neighbours > 1 && mdp_.num_samples() > 1;
  }

  [[nodiscard]] distribution_type sensed(state_index s) const {
    if (!sample_noisy()) return sensed_hand(s);
    const distribution_type hand = sensed_hand(s);
    const auto q = mdp_.decode(s);
    // The sample_neighbours samples nearest to q.sample, ties to the lower one.
    const auto samples = static_cast<long long>(mdp_.num_samples());
    const auto k = static_cast<long long>(q.sample);
    std::array<long long, distribution_type::capacity> ks{};
    std::size_t count = 0;
    ks[count++] = k;
    for (long long d = 1; count < obs_.sample_neighbours && d < samples; ++d)
      for (long long j : {k - d, k + d})
        if (j >= 0 && j < samples && count < obs_.sample_neighbours) ks[count++] = j;
    distribution_type out;
    real total = 0.0;
    std::array<std::pair<state_index, real>, distribution_type::capacity> entries{};
    std::size_t n = 0;
    for (auto [h, w] : hand) {
      const std::size_t cell = mdp_.decode(h).cell;
      for (std::size_t i = 0; i < count; ++i) {
        const real z = static_cast<real>(ks[i] - k) / obs_.sample_sigma;
        const real v = w * std::exp(-0.5 * z * z);
        if (!(v > 0.0)) continue;
        if (auto t = mdp_.index_of(cell, q.grasp, static_cast<std::size_t>(ks[i]))) {
          entries[n++] = {*t, v};
          total += v;
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) out.add(entries[i].first, entries[i].second / total);
    return out;
  }

  [[nodiscard]] distribution_type sensed_hand(state_index s) const {
    distribution_type out;  // the one return value (NRVO)
    if (obs_.sigma == 0.0 || obs_.neighbours == 1) {
      out.add(s, 1.0);
      return out;
    }
    const auto q = mdp_.decode(s);
    const auto& grid = mdp_.params().workspace;
    const auto centre = grid.cell_of(q.cell);
    // Grow the search cube until it holds enough candidate states (or covers the grid).
    std::vector<std::tuple<long long, state_index>> candidates;  // (squared distance in steps, state)
    long long max_count = 0;
    for (std::size_t i = 0; i < 3; ++i) max_count = std::max<long long>(max_count, static_cast<long long>(grid.count(i)));
    for (long long r = 1;; ++r) {
      candidates.clear();
      for (long long dz = -r; dz <= r; ++dz)
        for (long long dy = -r; dy <= r; ++dy)
          for (long long dx = -r; dx <= r; ++dx) {
            const std::array<long long, 3> d{dx, dy, dz};
            auto cell = centre;
            bool inside = true;
            for (std::size_t i = 0; i < 3 && inside; ++i) {
              const long long j = static_cast<long long>(centre[i]) + d[i];
              inside = j >= 0 && j < static_cast<long long>(grid.count(i));
              cell[i] = static_cast<std::size_t>(j < 0 ? 0 : j);
            }
            if (!inside) continue;
            if (auto t = mdp_.index_of(grid.index_of(cell), q.grasp, q.sample))
              candidates.emplace_back(dx * dx + dy * dy + dz * dz, *t);
          }
      // Enough candidates within the inscribed ball of radius r are then the true nearest ones.
      const auto within = std::count_if(candidates.begin(), candidates.end(),
                                        [r](const auto& c) { return std::get<0>(c) <= r * r; });
      if (static_cast<std::size_t>(within) >= obs_.neighbours || r > max_count) break;
    }
    std::sort(candidates.begin(), candidates.end());
    const std::size_t n = std::min(obs_.neighbours, candidates.size());
    real total = 0.0;
    std::array<real, distribution_type::capacity> w{};
    for (std::size_t i = 0; i < n; ++i) {
      const real z = (std::sqrt(static_cast<real>(std::get<0>(candidates[i]))) - obs_.mu) / obs_.sigma;
      w[i] = std::exp(-0.5 * z * z);
      total += w[i];
    }
    if (!(total > 0.0)) {  // every weight underflowed (|mu| >> sigma)
      out.add(s, 1.0);
      return out;
    }
    for (std::size_t i = 0; i < n; ++i) out.add(std::get<1>(candidates[i]), w[i] / total);
    return out;
  }

  mdp_type mdp_;
  observation_noise obs_;
};

}  // namespace dtplan
