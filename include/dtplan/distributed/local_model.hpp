#pragma once
/// \file
/// The block of an explicit model that one rank owns: `local_mdp` (rows s·|A| + a of its states, the
/// CSR layout of `sparse_mdp`) and `local_dtmc` (rows of its states, its part of every label and of the
/// per-state rewards), with columns in the halo's local numbering (halo.hpp).
///
/// Two ways in: `distribute(comm, model)` copies this rank's block out of a model every rank has read
/// (the files are read on every rank, then only the block is kept by the solver); `generate_mdp(comm, ...)`
/// asks a row function for the rows of the owned states only, so an implicit model (one that computes
/// its successors, like the catch task) is never held whole by any rank.
///
/// `local_mdp` satisfies `TabularMdp` over its owned states (indices 0 .. owned−1, columns reaching into
/// the halo), so the house `bellman_operator` backs its states up with the same arithmetic, in the same
/// order, as a single-process sweep: a distributed Jacobi sweep gives bit-identical values.
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/distributed/communicator.hpp>
#include <dtplan/distributed/halo.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/model/sparse_mdp.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::distributed {

class local_mdp {
 public:
  local_mdp() = default;

  // ---- TabularMdp over the owned states (local indices) ----
  [[nodiscard]] std::size_t num_states() const noexcept { return halo_.owned(); }
  [[nodiscard]] action_index num_actions() const noexcept { return num_actions_; }
  [[nodiscard]] real discount() const noexcept { return discount_; }
  [[nodiscard]] real reward(state_index s, action_index a) const { return rewards_[std::size_t{s} * num_actions_ + a]; }
  [[nodiscard]] sparse_row_view transition(state_index s, action_index a) const {
    const std::size_t r = std::size_t{s} * num_actions_ + a;
    const auto first = row_offsets_[r], n = row_offsets_[r + 1] - first;
    return {std::span(columns_).subspan(first, n), std::span(probabilities_).subspan(first, n)};
  }
  [[nodiscard]] state_index initial_state() const noexcept { return 0; }  ///< unused by the solvers
  [[nodiscard]] std::span<const nnz_index> row_offsets() const noexcept { return row_offsets_; }
  [[nodiscard]] std::span<const state_index> columns() const noexcept { return columns_; }
  [[nodiscard]] std::span<const real> probabilities() const noexcept { return probabilities_; }
  [[nodiscard]] std::span<const real> rewards() const noexcept { return rewards_; }
  /// Empty: the start distribution of the whole model is `global_initial()`.
  [[nodiscard]] const sparse_distribution& initial_distribution() const noexcept { return no_initial_; }

  // ---- the partition ----
  [[nodiscard]] const block_partition& partition() const noexcept { return partition_; }
  [[nodiscard]] const halo_exchange& halo() const noexcept { return halo_; }
  [[nodiscard]] std::uint64_t first_state() const { return partition_.begin(rank_); }
  [[nodiscard]] std::uint64_t global_states() const { return partition_.num_states(); }
  [[nodiscard]] std::uint64_t global_transitions() const noexcept { return global_transitions_; }
  [[nodiscard]] const sparse_distribution& global_initial() const noexcept { return initial_; }
  /// Owned states whose rows read no halo entry, and those that do (both in increasing order): a sweep
  /// backs up the first while the halo exchange is in flight.
  [[nodiscard]] std::span<const state_index> interior() const noexcept { return interior_; }
  [[nodiscard]] std::span<const state_index> boundary() const noexcept { return boundary_; }

  /// Builds from this rank's rows; `columns` global. Collective (plans the halo).
  local_mdp(const communicator& comm, block_partition partition, action_index num_actions, real discount,
            std::vector<nnz_index> row_offsets, std::vector<state_index> columns, std::vector<real> probabilities,
            std::vector<real> rewards, sparse_distribution initial)
      : partition_(std::move(partition)), rank_(comm.rank()), num_actions_(num_actions), discount_(discount),
        row_offsets_(std::move(row_offsets)), columns_(std::move(columns)), probabilities_(std::move(probabilities)),
        rewards_(std::move(rewards)), initial_(std::move(initial)) {
    halo_ = halo_exchange(comm, partition_, columns_);
    global_transitions_ = comm.sum(columns_.size());
    const std::size_t n = halo_.owned();
    for (std::size_t s = 0; s < n; ++s) {
      bool reads_halo = false;
      for (nnz_index e = row_offsets_[s * num_actions_]; e < row_offsets_[(s + 1) * num_actions_] && !reads_halo; ++e)
        reads_halo = columns_[e] >= n;
      (reads_halo ? boundary_ : interior_).push_back(static_cast<state_index>(s));
    }
  }

 private:
  block_partition partition_;
  int rank_ = 0;
  action_index num_actions_ = 0;
  real discount_ = 1.0;
  std::vector<nnz_index> row_offsets_{0};
  std::vector<state_index> columns_;
  std::vector<real> probabilities_, rewards_;
  sparse_distribution initial_, no_initial_;
  halo_exchange halo_;
  std::uint64_t global_transitions_ = 0;
  std::vector<state_index> interior_, boundary_;
};

/// This rank's block of `m` under an even block partition. Collective; every rank passes the same model.
[[nodiscard]] inline local_mdp distribute(const communicator& comm, const sparse_mdp& m) {
  block_partition p = block_partition::even(m.num_states(), comm.size());
  const std::size_t A = m.num_actions();
  const std::size_t first_row = p.begin(comm.rank()) * A, last_row = p.end(comm.rank()) * A;
  const auto offsets = m.row_offsets();
  const nnz_index base = offsets[first_row];
  std::vector<nnz_index> rows;
  rows.reserve(last_row - first_row + 1);
  for (std::size_t r = first_row; r <= last_row; ++r) rows.push_back(offsets[r] - base);
  const auto cols = m.columns().subspan(base, offsets[last_row] - base);
  const auto probs = m.probabilities().subspan(base, offsets[last_row] - base);
  const auto rew = m.rewards().subspan(first_row, last_row - first_row);
  return local_mdp(comm, std::move(p), static_cast<action_index>(A), m.discount(), std::move(rows),
                   {cols.begin(), cols.end()}, {probs.begin(), probs.end()}, {rew.begin(), rew.end()},
                   m.initial_distribution());
}

/// The rows of an implicit MDP, computed for the owned states only: `row(s, a, out)` appends the
/// successors (global index, probability) of global state s under action a to `out` and returns R(s, a).
/// Successors are sorted and duplicates summed (the layout of `sparse_mdp`); rows whose probabilities
/// do not sum to one within 1e-9, indices out of range and non-finite rewards are an error, agreed by
/// all ranks. Collective.
template <class RowFunction>
[[nodiscard]] local_mdp generate_mdp(const communicator& comm, state_index num_states, action_index num_actions,
                                     real discount, sparse_distribution initial, RowFunction&& row) {
  block_partition p = block_partition::even(num_states, comm.size());
  std::vector<nnz_index> offsets{0};
  std::vector<state_index> columns;
  std::vector<real> probabilities, rewards;
  std::vector<std::pair<state_index, real>> out;
  std::string bad;
  for (std::uint64_t s = p.begin(comm.rank()); s < p.end(comm.rank()) && bad.empty(); ++s)
    for (action_index a = 0; a < num_actions && bad.empty(); ++a) {
      out.clear();
      const real r = row(static_cast<state_index>(s), a, out);
      std::sort(out.begin(), out.end());
      real sum = 0.0;
      for (std::size_t k = 0; k < out.size(); ++k) {
        if (out[k].first >= num_states) bad = "successor " + std::to_string(out[k].first) + " out of range";
        if (!(out[k].second >= 0.0)) bad = "negative or NaN probability";
        sum += out[k].second;
        if (!columns.empty() && offsets.back() < columns.size() && columns.back() == out[k].first) {
          probabilities.back() += out[k].second;
        } else {
          columns.push_back(out[k].first);
          probabilities.push_back(out[k].second);
        }
      }
      if (!(std::abs(sum - 1.0) <= 1e-9)) bad = "probabilities sum to " + std::to_string(sum);
      if (!std::isfinite(r)) bad = "non-finite reward";
      if (!bad.empty()) bad = "row (state " + std::to_string(s) + ", action " + std::to_string(a) + "): " + bad;
      rewards.push_back(r);
      offsets.push_back(columns.size());
    }
  throw_if_any_failed(comm, bad);
  return local_mdp(comm, std::move(p), num_actions, discount, std::move(offsets), std::move(columns),
                   std::move(probabilities), std::move(rewards), std::move(initial));
}

/// This rank's block of any `Mdp` whose rows are computed on demand (an implicit model such as
/// `mdp<paper_task>`, the catch task): only the owned states' rows are asked for and stored, so no rank holds
/// the whole table. Every rank passes an equal model. Collective.
template <Mdp M>
[[nodiscard]] local_mdp generate_mdp(const communicator& comm, const M& m) {
  sparse_distribution initial;
  if constexpr (requires { m.initial_distribution(); }) {
    for (auto [s, p] : m.initial_distribution()) initial.add(s, p);
  } else {
    initial = sparse_distribution::point(m.initial_state());
  }
  return generate_mdp(comm, static_cast<state_index>(m.num_states()), static_cast<action_index>(m.num_actions()),
                      static_cast<real>(m.discount()), std::move(initial),
                      [&m](state_index s, action_index a, std::vector<std::pair<state_index, real>>& out) {
                        for (auto [t, p] : m.transition(s, a)) out.emplace_back(static_cast<state_index>(t), static_cast<real>(p));
                        return static_cast<real>(m.reward(s, a));
                      });
}

/// A rank's block of a DTMC: its rows, its part of every label, and the per-state reward of every
/// reward structure (state reward plus Σ_t P(s,t)·r(s,t), as the single-process checker counts it).
struct local_dtmc {
  block_partition partition;
  int rank = 0;
  std::vector<nnz_index> row_offsets{0};
  std::vector<state_index> columns;  ///< local numbering (owned, then halo)
  std::vector<real> probabilities;
  halo_exchange halo;
  std::vector<std::pair<std::string, state_set>> labels;  ///< universe: the owned states
  struct rewards {
    std::string name;
    std::vector<real> per_state;  ///< owned states
  };
  std::vector<rewards> reward_structures;
  sparse_distribution initial;  ///< global indices
  std::uint64_t global_transitions = 0;

  [[nodiscard]] std::size_t owned() const noexcept { return halo.owned(); }
  [[nodiscard]] std::uint64_t first_state() const { return partition.begin(rank); }
  [[nodiscard]] std::uint64_t global_states() const { return partition.num_states(); }
};

/// A named reward structure of a chain: per-state and (optional) per-transition rewards, as in
/// `verify_options::rewards`.
struct reward_input {
  std::string name;
  std::span<const real> state_rewards;
  std::span<const real> transition_rewards;
};

/// This rank's block of `d` under an even block partition, with the reward structures `rewards` (empty:
/// the chain's own state and transition rewards, named ""). Collective; every rank passes the same chain.
[[nodiscard]] inline local_dtmc distribute(const communicator& comm, const sparse_dtmc& d,
                                           std::span<const reward_input> rewards = {}) {
  local_dtmc out;
  out.partition = block_partition::even(d.num_states(), comm.size());
  out.rank = comm.rank();
  const std::uint64_t begin = out.partition.begin(out.rank), end = out.partition.end(out.rank);
  const auto offsets = d.row_offsets();
  const nnz_index base = offsets[begin];
  for (std::uint64_t s = begin; s < end; ++s) out.row_offsets.push_back(offsets[s + 1] - base);
  const auto cols = d.columns().subspan(base, offsets[end] - base);
  const auto probs = d.probabilities().subspan(base, offsets[end] - base);
  out.columns.assign(cols.begin(), cols.end());
  out.probabilities.assign(probs.begin(), probs.end());
  for (const auto& [name, set] : d.labels()) {
    state_set mine(end - begin);
    for (std::uint64_t s = begin; s < end; ++s)
      if (set.contains(s)) mine.insert(s - begin);
    out.labels.emplace_back(name, std::move(mine));
  }
  std::vector<reward_input> sources(rewards.begin(), rewards.end());
  if (sources.empty() && (!d.state_rewards().empty() || !d.transition_rewards().empty()))
    sources.push_back({"", d.state_rewards(), d.transition_rewards()});
  std::string bad;
  for (const reward_input& in : sources) {
    local_dtmc::rewards r{in.name, std::vector<real>(end - begin, 0.0)};
    if (!in.state_rewards.empty() && in.state_rewards.size() != d.num_states())
      bad = "the state rewards \"" + in.name + "\" do not fit the chain: expected " + std::to_string(d.num_states()) + " values";
    else if (!in.transition_rewards.empty() && in.transition_rewards.size() != d.num_transitions())
      bad = "the transition rewards \"" + in.name + "\" do not fit the chain: expected " + std::to_string(d.num_transitions()) + " values";
    else
      for (std::uint64_t s = begin; s < end; ++s) {
        real x = in.state_rewards.empty() ? 0.0 : in.state_rewards[s];
        if (!in.transition_rewards.empty())
          for (nnz_index e = offsets[s]; e < offsets[s + 1]; ++e) x += d.probabilities()[e] * in.transition_rewards[e];
        r.per_state[s - begin] = x;
      }
    out.reward_structures.push_back(std::move(r));
  }
  throw_if_any_failed(comm, bad);
  out.initial = d.initial_distribution();
  out.halo = halo_exchange(comm, out.partition, out.columns);
  out.global_transitions = comm.sum(out.columns.size());
  return out;
}

}  // namespace dtplan::distributed
