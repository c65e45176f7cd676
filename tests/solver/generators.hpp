#pragma once
// The benchmark MDP generators of ../shared/facts/aitoolbox.md (splitmix64; random sparse MDPs and
// grid worlds with random cell rewards), written from that specification. Shared by the solver
// tests (checked there against the fingerprints of ../shared/benchmarks/mdp/*.meta) and by
// benchmarks/mdp.cpp, which regenerates the instances instead of shipping them.
#include <dtplan/model/sparse_mdp.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::test {

class splitmix64 {
 public:
  explicit splitmix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }        // [0, 1)
  double pos() { return static_cast<double>((next() >> 11) + 1) * 0x1.0p-53; }   // (0, 1]

 private:
  std::uint64_t state_;
};

/// Random sparse MDP: for a, for s: K distinct successors, weights pos() normalised, r = unit(). γ = 0.95.
inline sparse_mdp random_sparse_mdp(state_index n, action_index num_actions, unsigned k, std::uint64_t seed,
                                    real discount = 0.95) {
  splitmix64 rng(seed);
  const std::size_t rows = std::size_t{n} * num_actions;
  std::vector<nnz_index> offsets(rows + 1);
  for (std::size_t r = 0; r <= rows; ++r) offsets[r] = r * k;
  std::vector<state_index> columns(rows * k);
  std::vector<real> probabilities(rows * k);
  std::vector<real> rewards(rows);
  std::vector<std::pair<state_index, real>> entry(k);
  std::vector<double> w(k);
  for (action_index a = 0; a < num_actions; ++a)
    for (state_index s = 0; s < n; ++s) {
      for (unsigned j = 0; j < k; ++j) {
        state_index s2;
        bool duplicate;
        do {
          s2 = static_cast<state_index>(rng.next() % n);
          duplicate = false;
          for (unsigned i = 0; i < j; ++i) duplicate |= entry[i].first == s2;
        } while (duplicate);
        entry[j].first = s2;
      }
      double sum = 0.0;
      for (unsigned j = 0; j < k; ++j) sum += (w[j] = rng.pos());
      for (unsigned j = 0; j < k; ++j) entry[j].second = w[j] / sum;
      const std::size_t row = std::size_t{s} * num_actions + a;
      rewards[row] = rng.unit();
      std::sort(entry.begin(), entry.end());
      for (unsigned j = 0; j < k; ++j) {
        columns[row * k + j] = entry[j].first;
        probabilities[row * k + j] = entry[j].second;
      }
    }
  model_metadata meta;
  meta.source = "random N=" + std::to_string(n) + " A=" + std::to_string(num_actions) + " K=" + std::to_string(k) +
                " seed=" + std::to_string(seed);
  return sparse_mdp(n, num_actions, std::move(offsets), std::move(columns), std::move(probabilities),
                    std::move(rewards), discount, sparse_distribution::point(0), std::move(meta));
}

/// Grid world W × H with random cell rewards: s = y·W + x; UP (y+1) = 0, RIGHT = 1, DOWN = 2, LEFT = 3;
/// intended move 0.8, each perpendicular move 0.1, off-grid moves stay; R(s,a) = c(s) = unit(). γ = 0.95.
inline sparse_mdp gridrand_mdp(state_index width, state_index height, std::uint64_t seed, real discount = 0.95) {
  splitmix64 rng(seed);
  const state_index n = width * height;
  std::vector<real> cell(n);
  for (auto& c : cell) c = rng.unit();
  const int dx[4] = {0, 1, 0, -1};
  const int dy[4] = {1, 0, -1, 0};
  std::vector<nnz_index> offsets{0};
  std::vector<state_index> columns;
  std::vector<real> probabilities;
  std::vector<real> rewards;
  offsets.reserve(std::size_t{n} * 4 + 1);
  for (state_index s = 0; s < n; ++s) {
    const int x = static_cast<int>(s % width), y = static_cast<int>(s / width);
    for (int a = 0; a < 4; ++a) {
      std::pair<state_index, real> t[3];
      const int dirs[3] = {a, (a + 1) % 4, (a + 3) % 4};
      const real ps[3] = {0.8, 0.1, 0.1};
      for (int j = 0; j < 3; ++j) {
        const int nx = x + dx[dirs[j]], ny = y + dy[dirs[j]];
        const bool inside = nx >= 0 && ny >= 0 && nx < static_cast<int>(width) && ny < static_cast<int>(height);
        t[j] = {inside ? static_cast<state_index>(ny * static_cast<int>(width) + nx) : s, ps[j]};
      }
      std::sort(std::begin(t), std::end(t));
      for (int j = 0; j < 3; ++j) {
        if (j > 0 && t[j].first == columns.back()) {
          probabilities.back() += t[j].second;
        } else {
          columns.push_back(t[j].first);
          probabilities.push_back(t[j].second);
        }
      }
      offsets.push_back(columns.size());
      rewards.push_back(cell[s]);
    }
  }
  model_metadata meta;
  meta.source = "gridrand " + std::to_string(width) + "x" + std::to_string(height) + " seed=" + std::to_string(seed);
  return sparse_mdp(n, 4, std::move(offsets), std::move(columns), std::move(probabilities), std::move(rewards),
                    discount, sparse_distribution::point(0), std::move(meta));
}

}  // namespace dtplan::test
