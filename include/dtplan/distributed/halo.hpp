#pragma once
/// \file
/// `block_partition` (each rank owns a contiguous block of states) and `halo_exchange` (the values of
/// the off-rank successors a rank's rows read, and nothing else, fetched from their owners each sweep).
///
/// The exchange plan is computed once from the sparsity pattern: a rank sorts the distinct off-rank
/// columns of its rows (its halo), tells each owner which of its states it needs (MPI_Alltoall of the
/// counts, MPI_Alltoallv of the indices), and rewrites its columns into one local numbering: owned state
/// g is g − begin, the k-th halo state is owned_count + k. A vector of owned_count + halo_size entries
/// then serves every sweep: `exchange` fills its tail from the owners with one message per neighbouring
/// rank each way (MPI_Irecv / MPI_Isend, MPI_Waitall), `stride` values per state when several vectors
/// travel together interleaved (the lower and upper bounds of interval iteration).
#include <dtplan/core/error.hpp>
#include <dtplan/distributed/communicator.hpp>
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace dtplan::distributed {

/// Ranks own contiguous blocks: rank r owns states [begin(r), end(r)).
struct block_partition {
  std::vector<std::uint64_t> first{0, 0};  ///< size ranks + 1, non-decreasing

  /// n states in `ranks` blocks whose sizes differ by at most one.
  [[nodiscard]] static block_partition even(std::uint64_t n, int ranks) {
    block_partition p;
    p.first.resize(static_cast<std::size_t>(ranks) + 1);
    for (int r = 0; r <= ranks; ++r) p.first[static_cast<std::size_t>(r)] = n * static_cast<std::uint64_t>(r) / static_cast<std::uint64_t>(ranks);
    return p;
  }
  [[nodiscard]] int ranks() const noexcept { return static_cast<int>(first.size()) - 1; }
  [[nodiscard]] std::uint64_t num_states() const noexcept { return first.back(); }
  [[nodiscard]] std::uint64_t begin(int r) const { return first[static_cast<std::size_t>(r)]; }
  [[nodiscard]] std::uint64_t end(int r) const { return first[static_cast<std::size_t>(r) + 1]; }
  [[nodiscard]] std::uint64_t count(int r) const { return end(r) - begin(r); }
  /// The rank that owns global state g (< num_states()).
  [[nodiscard]] int owner(std::uint64_t g) const {
    return static_cast<int>(std::upper_bound(first.begin(), first.end(), g) - first.begin()) - 1;
  }
};

class halo_exchange {
 public:
  halo_exchange() = default;

  /// Plans the exchange for the rows of rank `comm.rank()` under `partition`, whose successor columns
  /// (global indices) are `columns`; rewrites them into the local numbering. Collective.
  halo_exchange(const communicator& comm, const block_partition& partition, std::span<state_index> columns)
      : ranks_(comm.size()) {
    const int me = comm.rank();
    const std::uint64_t begin = partition.begin(me), end = partition.end(me);
    owned_ = end - begin;
    for (state_index c : columns)
      if (c < begin || c >= end) halo_.push_back(c);
    std::sort(halo_.begin(), halo_.end());
    halo_.erase(std::unique(halo_.begin(), halo_.end()), halo_.end());

    // Blocks are contiguous and in rank order, so the sorted halo is grouped by owner.
    std::vector<int> recv_counts(static_cast<std::size_t>(ranks_), 0), send_counts(static_cast<std::size_t>(ranks_), 0);
    for (state_index g : halo_) ++recv_counts[static_cast<std::size_t>(partition.owner(g))];
    const double t = MPI_Wtime();
    MPI_Alltoall(recv_counts.data(), 1, MPI_INT, send_counts.data(), 1, MPI_INT, comm.native());
    std::vector<int> recv_displs(static_cast<std::size_t>(ranks_) + 1, 0), send_displs(static_cast<std::size_t>(ranks_) + 1, 0);
    for (int r = 0; r < ranks_; ++r) {
      recv_displs[static_cast<std::size_t>(r) + 1] = recv_displs[static_cast<std::size_t>(r)] + recv_counts[static_cast<std::size_t>(r)];
      send_displs[static_cast<std::size_t>(r) + 1] = send_displs[static_cast<std::size_t>(r)] + send_counts[static_cast<std::size_t>(r)];
    }
    send_indices_.resize(static_cast<std::size_t>(send_displs.back()));
    MPI_Alltoallv(halo_.data(), recv_counts.data(), recv_displs.data(), MPI_UINT32_T, send_indices_.data(),
                  send_counts.data(), send_displs.data(), MPI_UINT32_T, comm.native());
    comm.add_comm_seconds(MPI_Wtime() - t);
    // A request outside this rank's block would mean the ranks disagree on the partition: agreed below.
    std::string bad;
    for (state_index& g : send_indices_) {
      if (g < begin || g >= end) bad = "halo request for state " + std::to_string(g) + " outside the block of rank " + std::to_string(me);
      g = static_cast<state_index>(g - begin);
    }
    throw_if_any_failed(comm, bad);
    for (int r = 0; r < ranks_; ++r) {
      const auto i = static_cast<std::size_t>(r);
      if (recv_counts[i] > 0) recv_.push_back({r, recv_displs[i], recv_counts[i]});
      if (send_counts[i] > 0) send_.push_back({r, send_displs[i], send_counts[i]});
    }
    for (state_index& c : columns)
      c = c >= begin && c < end
              ? static_cast<state_index>(c - begin)
              : static_cast<state_index>(owned_ + static_cast<std::uint64_t>(
                                                      std::lower_bound(halo_.begin(), halo_.end(), c) - halo_.begin()));
  }

  [[nodiscard]] std::size_t owned() const noexcept { return owned_; }
  /// Off-rank states whose values this rank receives per exchange (per vector).
  [[nodiscard]] std::size_t size() const noexcept { return halo_.size(); }
  /// The global index of halo entry k (local index owned() + k).
  [[nodiscard]] state_index global(std::size_t k) const { return halo_[k]; }
  /// Ranks this rank receives from / sends to.
  [[nodiscard]] std::size_t neighbours() const noexcept { return recv_.size(); }

  /// Fills the halo tail of `values` (owned() + size() states, `stride` interleaved values each) from the
  /// owners. Collective among neighbours; `comm` must be the planning communicator.
  template <class T>
  void exchange(const communicator& comm, std::span<T> values, int stride = 1) const {
    start(comm, values, stride);
    finish(comm);
  }

  /// `exchange` in two halves, so that work which reads no halo entry can run while the messages travel:
  /// `start` posts the receives into the tail of `values` and sends the owned entries the neighbours need;
  /// `finish` waits for both. Between them the tail must not be read, nor the owned entries written.
  template <class T>
  void start(const communicator& comm, std::span<T> values, int stride = 1) const {
    if (ranks_ == 1) return;
    const double t = MPI_Wtime();
    std::vector<T>& buffer = send_buffer<T>();
    buffer.resize(send_indices_.size() * static_cast<std::size_t>(stride));
    requests_.resize(recv_.size() + send_.size());
    std::size_t q = 0;
    for (const link& l : recv_)
      MPI_Irecv(values.data() + (owned_ + static_cast<std::size_t>(l.offset)) * static_cast<std::size_t>(stride),
                l.count * stride, datatype<T>(), l.rank, tag, comm.native(), &requests_[q++]);
    for (std::size_t k = 0; k < send_indices_.size(); ++k)
      for (int j = 0; j < stride; ++j)
        buffer[k * static_cast<std::size_t>(stride) + static_cast<std::size_t>(j)] =
            values[std::size_t{send_indices_[k]} * static_cast<std::size_t>(stride) + static_cast<std::size_t>(j)];
    for (const link& l : send_)
      MPI_Isend(buffer.data() + static_cast<std::size_t>(l.offset) * static_cast<std::size_t>(stride), l.count * stride,
                datatype<T>(), l.rank, tag, comm.native(), &requests_[q++]);
    pending_ = static_cast<int>(q);
    comm.add_comm_seconds(MPI_Wtime() - t);
  }

  void finish(const communicator& comm) const {
    if (pending_ == 0) return;
    const double t = MPI_Wtime();
    MPI_Waitall(pending_, requests_.data(), MPI_STATUSES_IGNORE);
    pending_ = 0;
    comm.add_comm_seconds(MPI_Wtime() - t);
  }

 private:
  struct link {
    int rank, offset, count;
  };
  static constexpr int tag = 2101;
  template <class T>
  std::vector<T>& send_buffer() const {
    if constexpr (std::is_same_v<T, double>) return real_buffer_;
    else return byte_buffer_;
  }

  int ranks_ = 1;
  std::uint64_t owned_ = 0;
  std::vector<state_index> halo_;          ///< sorted global indices of the off-rank successors
  std::vector<state_index> send_indices_;  ///< local indices of owned states, grouped by receiving rank
  std::vector<link> recv_, send_;
  mutable std::vector<MPI_Request> requests_;
  mutable int pending_ = 0;  ///< requests posted by `start`, not yet completed
  mutable std::vector<double> real_buffer_;
  mutable std::vector<std::uint8_t> byte_buffer_;
};

/// The owned blocks of every rank, concatenated on rank 0 (empty elsewhere): the result gathered.
template <class T>
[[nodiscard]] std::vector<T> gather(const communicator& comm, const block_partition& partition, std::span<const T> local) {
  std::vector<int> counts, displs;
  std::vector<T> all;
  if (comm.root()) {
    for (int r = 0; r < comm.size(); ++r) {
      counts.push_back(static_cast<int>(partition.count(r)));
      displs.push_back(static_cast<int>(partition.begin(r)));
    }
    all.resize(partition.num_states());
  }
  const double t = MPI_Wtime();
  MPI_Gatherv(local.data(), static_cast<int>(local.size()), datatype<T>(), all.data(), counts.data(), displs.data(),
              datatype<T>(), 0, comm.native());
  comm.add_comm_seconds(MPI_Wtime() - t);
  return all;
}

}  // namespace dtplan::distributed
