#pragma once
/// \file
/// prob0 / prob1 over the ranks: the backward reachability of verify/precompute.hpp as a distributed
/// breadth-first search over the block partition.
///
/// A state is reached when it is a source, or lies in `allowed` and has a reached successor. Each rank
/// searches backwards inside its block over the reversed on-rank edges (`local_reverse`, built once), then
/// the halo exchange brings the reached flags of its off-rank successors; states of the block boundary
/// with a newly reached off-rank successor seed the next local search. The rounds end when, after an
/// exchange, no rank reaches anything new (one MPI_Allreduce per round). The number of rounds is the
/// number of times a shortest backward path crosses between blocks, plus one, not its length.
#include <dtplan/core/state_set.hpp>
#include <dtplan/distributed/communicator.hpp>
#include <dtplan/distributed/local_model.hpp>
#include <dtplan/fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dtplan::distributed {

/// The reversed on-rank edges of a block (t → s for every s → t with both owned), in CSR, and the owned
/// states with at least one off-rank successor.
struct local_reverse {
  std::vector<std::size_t> offsets;
  std::vector<state_index> sources;
  std::vector<state_index> boundary;

  explicit local_reverse(const local_dtmc& d) {
    const std::size_t n = d.owned();
    offsets.assign(n + 1, 0);
    for (std::size_t s = 0; s < n; ++s) {
      bool off = false;
      for (nnz_index e = d.row_offsets[s]; e < d.row_offsets[s + 1]; ++e) {
        if (d.columns[e] < n) ++offsets[d.columns[e] + 1];
        else off = true;
      }
      if (off) boundary.push_back(static_cast<state_index>(s));
    }
    for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
    sources.resize(offsets[n]);
    std::vector<std::size_t> cursor(offsets.begin(), offsets.end() - 1);
    for (std::size_t s = 0; s < n; ++s)
      for (nnz_index e = d.row_offsets[s]; e < d.row_offsets[s + 1]; ++e)
        if (d.columns[e] < n) sources[cursor[d.columns[e]]++] = static_cast<state_index>(s);
  }
};

/// The owned states reached backwards from `sources` through states of `allowed` (sources included);
/// all sets over the owned states. Collective. `rounds`, when given, receives the number of exchange rounds.
[[nodiscard]] inline state_set backward_reach(const communicator& comm, const local_dtmc& d, const local_reverse& rev,
                                              const state_set& sources, const state_set& allowed,
                                              std::size_t* rounds = nullptr) {
  const std::size_t n = d.owned();
  std::vector<std::uint8_t> reached(n + d.halo.size(), 0);
  std::vector<state_index> queue;
  const state_set through = allowed | sources;
  auto search = [&] {  // local backward BFS from the queue
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const state_index t = queue[head];
      for (std::size_t k = rev.offsets[t]; k < rev.offsets[t + 1]; ++k) {
        const state_index s = rev.sources[k];
        if (!reached[s] && through.contains(s)) reached[s] = 1, queue.push_back(s);
      }
    }
  };
  sources.for_each([&](std::size_t s) { reached[s] = 1, queue.push_back(static_cast<state_index>(s)); });
  search();
  std::size_t round = 0;
  for (;;) {
    ++round;
    d.halo.exchange(comm, std::span<std::uint8_t>(reached));
    queue.clear();
    for (state_index s : rev.boundary) {
      if (reached[s] || !through.contains(s)) continue;
      for (nnz_index e = d.row_offsets[s]; e < d.row_offsets[s + 1]; ++e)
        if (d.columns[e] >= n && reached[d.columns[e]]) {
          reached[s] = 1, queue.push_back(s);
          break;
        }
    }
    search();
    if (!comm.any(!queue.empty())) break;
  }
  if (rounds) *rounds = round;
  state_set out(n);
  for (std::size_t s = 0; s < n; ++s)
    if (reached[s]) out.insert(s);
  return out;
}

/// Owned states s with P_s(φ U ψ) = 0.
[[nodiscard]] inline state_set prob0(const communicator& comm, const local_dtmc& d, const local_reverse& rev,
                                     const state_set& phi, const state_set& psi) {
  return backward_reach(comm, d, rev, psi, phi).complement();
}

/// Owned states s with P_s(φ U ψ) = 1, given `no` = prob0(φ, ψ).
[[nodiscard]] inline state_set prob1(const communicator& comm, const local_dtmc& d, const local_reverse& rev,
                                     const state_set& phi, const state_set& psi, const state_set& no) {
  state_set between = phi;
  between.subtract(psi);
  return backward_reach(comm, d, rev, no, between).complement();
}

}  // namespace dtplan::distributed
