#pragma once
/// \file
/// The MPI room's one door to MPI: `environment` (MPI_Init / MPI_Finalize), `communicator`
/// (rank, size, the few collectives the solvers need, each timed), and the failure policy.
///
/// dtplan calls the plain MPI C API (Open MPI from Debian's libopenmpi-dev; any MPI-3 library works):
/// the solvers need a handful of calls (allreduce, alltoall(v), point-to-point halo messages,
/// gatherv), which a wrapper library would not shorten. `distributed/` is the only folder that
/// includes <mpi.h>.
///
/// Failures. A solver whose ranks disagree would hang in the next collective, so the room keeps two
/// rules: (1) checks that can fail on one rank only (a bad row in that rank's block) are agreed on by a
/// reduction (`communicator::agree`, `first_failure`) and then thrown on every rank alike; (2) anything
/// else that escapes goes to `run_or_abort`, which prints the message with the rank and calls
/// MPI_Abort, ending every rank of the job (the launcher's exit status is the code given).
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1  // the C API only: no libmpi_cxx
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <dtplan/core/error.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace dtplan::distributed {

/// True when the process was started by an MPI launcher (mpirun / mpiexec of Open MPI, MPICH, PMIx):
/// the dtplan tool then runs its distributed paths; started alone it behaves as a plain build.
[[nodiscard]] inline bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(name)) return true;
  return false;
}

/// MPI_Init on construction and MPI_Finalize on destruction, unless MPI was initialised already
/// (then it does nothing: the owner of that initialisation finalises).
class environment {
 public:
  environment() : environment(nullptr, nullptr) {}
  environment(int* argc, char*** argv) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      MPI_Init(argc, argv);
      owner_ = true;
    }
  }
  environment(const environment&) = delete;
  environment& operator=(const environment&) = delete;
  ~environment() {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (owner_ && !finalised) MPI_Finalize();
  }

 private:
  bool owner_ = false;
};

template <class T>
MPI_Datatype datatype();
template <> inline MPI_Datatype datatype<double>() { return MPI_DOUBLE; }
template <> inline MPI_Datatype datatype<std::uint8_t>() { return MPI_UINT8_T; }
template <> inline MPI_Datatype datatype<std::uint32_t>() { return MPI_UINT32_T; }
template <> inline MPI_Datatype datatype<std::uint64_t>() { return MPI_UINT64_T; }
template <> inline MPI_Datatype datatype<int>() { return MPI_INT; }

/// A communicator (MPI_COMM_WORLD by default) and the collectives of the solvers. Every call counts its
/// wall time into `comm_seconds()`, the communication share the solvers report.
class communicator {
 public:
  explicit communicator(MPI_Comm comm = MPI_COMM_WORLD) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }

  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] bool root() const noexcept { return rank_ == 0; }
  [[nodiscard]] MPI_Comm native() const noexcept { return comm_; }

  /// Seconds spent inside this communicator's calls (collectives and halo messages) so far.
  [[nodiscard]] double comm_seconds() const noexcept { return comm_s_; }
  void add_comm_seconds(double s) const noexcept { comm_s_ += s; }

  /// Element-wise reduction of `values` over all ranks, in place (MPI_MAX, MPI_MIN, MPI_SUM, ...).
  template <class T>
  void allreduce(std::span<T> values, MPI_Op op) const {
    const double t = MPI_Wtime();
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), datatype<T>(), op, comm_);
    comm_s_ += MPI_Wtime() - t;
  }
  template <class T>
  [[nodiscard]] T allreduce(T x, MPI_Op op) const {
    allreduce(std::span<T>(&x, 1), op);
    return x;
  }
  [[nodiscard]] double max(double x) const { return allreduce(x, MPI_MAX); }
  [[nodiscard]] double min(double x) const { return allreduce(x, MPI_MIN); }
  [[nodiscard]] std::uint64_t sum(std::uint64_t x) const { return allreduce(x, MPI_SUM); }
  /// True on every rank when `ok` holds on every rank.
  [[nodiscard]] bool agree(bool ok) const { return allreduce(ok ? 1 : 0, MPI_MIN) == 1; }
  [[nodiscard]] bool any(bool x) const { return allreduce(x ? 1 : 0, MPI_MAX) == 1; }

  /// The lowest rank whose `failed` is true, or -1: every rank learns who failed, then all throw alike.
  [[nodiscard]] int first_failure(bool failed) const {
    const int r = allreduce(failed ? rank_ : size_, MPI_MIN);
    return r == size_ ? -1 : r;
  }

  /// Rank `from`'s string on every rank.
  [[nodiscard]] std::string broadcast(std::string text, int from) const {
    const double t = MPI_Wtime();
    auto length = static_cast<std::uint64_t>(text.size());
    MPI_Bcast(&length, 1, MPI_UINT64_T, from, comm_);
    text.resize(length);
    MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, from, comm_);
    comm_s_ += MPI_Wtime() - t;
    return text;
  }

  void barrier() const { MPI_Barrier(comm_); }

  /// Ends every rank of the job with `code` (MPI_Abort): for a failure that the other ranks cannot know of.
  [[noreturn]] void abort(int code) const {
    MPI_Abort(comm_, code);
    std::abort();  // not reached
  }

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  mutable double comm_s_ = 0.0;
};

/// Throws on every rank the error that the lowest failing rank met, when any rank met one:
/// `local` is this rank's message (empty: no failure). For checks whose outcome can differ by rank.
inline void throw_if_any_failed(const communicator& comm, const std::string& local) {
  const int failed = comm.first_failure(!local.empty());
  if (failed < 0) return;
  throw error(comm.broadcast(local, failed));
}

/// Runs `f()`; an exception that escapes it on one rank would leave the others waiting in a collective,
/// so it is printed ("dtplan: error on rank R: ...") and the whole job aborted with `code`.
template <class F>
decltype(auto) run_or_abort(const communicator& comm, F&& f, int code = 2) {
  try {
    return f();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtplan: error on rank %d of %d: %s\n", comm.rank(), comm.size(), e.what());
    std::fflush(stderr);
    comm.abort(code);
  }
}

}  // namespace dtplan::distributed
