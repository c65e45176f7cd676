#pragma once
// The dtplan tool under mpirun: `mpirun -np K dtplan solve MODEL --mdp ...` and `mpirun -np K dtplan check ...`.
//
// `mpi_run` is what cmd_solve.cpp and cmd_check.cpp ask. Built without MPI (DTPLAN_WITH_MPI unset), or started
// without a launcher, it is inactive and the tool behaves as it always did. Under a launcher it initialises MPI
// and runs the distributed solver when one fits the request:
//   solve: --algorithm vi (the default) on a discounted model: Jacobi value iteration over the ranks;
//   check: a PRISM/DRN chain and a property the distributed checker supports (distributed/check.hpp).
// Every rank reads the model files; each keeps its block for the solve. Rank 0 gathers the values and prints
// the same output as one process, the JSON with three more keys: "ranks", "halo_values" (values received per
// sweep, summed over ranks) and "comm_s" (the largest time a rank spent communicating). The other ranks print
// nothing but errors: an error that every rank meets alike (a bad file, an unsupported request) is printed by each. A request no distributed solver fits runs the single-process solver when there is one rank, and is
// an error (exit status 2, on every rank) otherwise. A failure on one rank during the solve aborts all ranks
// (MPI_Abort, exit status 2); checks whose outcome can differ by rank are agreed first and fail on all alike.
#include <dtplan/core/progress.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/solver/mdp_solution.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/pctl.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <type_traits>

#if DTPLAN_WITH_MPI
#include <dtplan/distributed.hpp>
#include <memory>
#endif

namespace dtplan::cli {

class mpi_run {
 public:
#if DTPLAN_WITH_MPI
  mpi_run() {
    if (!distributed::launched_by_mpi()) return;
    env_ = std::make_unique<distributed::environment>();
    comm_.emplace();
  }

  /// Solves `m` with the distributed value iteration when it fits (`r` filled on rank 0: values and policy
  /// gathered); false when the single-process solver should run (one rank, or no launcher). Throws on every
  /// rank when K > 1 and no distributed solver fits.
  bool solve(const sparse_mdp& m, const std::string& algorithm, const value_iteration& cfg, mdp_solution& r) {
    if (!comm_) return false;
    const real g = cfg.discount.value_or(m.discount());
    const bool fits = algorithm == "vi" && g < 1.0;
    if (!fits) {
      if (comm_->size() == 1) return single_process();
      throw error({.message = "under mpirun with " + std::to_string(comm_->size()) + " ranks, dtplan solve distributes "
                              "--algorithm vi on discounted models only",
                   .found = "--algorithm " + algorithm + ", discount " + std::to_string(g),
                   .hint = "run with one process (no mpirun, or -np 1) for the other solvers and for discount 1"});
    }
    const distributed::communicator& comm = *comm_;
    const distributed::local_mdp block = distributed::distribute(comm, m);
    value_iteration local = cfg;
    // Every rank takes part in the progress report's reduction; rank 0 prints it.
    if (cfg.progress && !comm.root()) local.progress = [](const progress_report&) {};
    const distributed::mdp_block_solution s =
        distributed::run_or_abort(comm, [&] { return distributed::solve(comm, local, block); });
    std::vector<real> values = distributed::gather(comm, block.partition(), std::span<const real>(s.values));
    std::vector<action_index> actions =
        distributed::gather(comm, block.partition(), std::span<const action_index>(s.actions));
    finish(s.comm_s, s.halo_values);
    r.values = std::move(values);
    r.policy = deterministic_policy(std::move(actions));
    r.residual = s.residual;
    r.bound = s.bound;
    r.iterations = s.iterations;
    r.status = s.status;
    r.time_s = s.time_s;
    return true;
  }

  /// Checks `property` on `chain` with the distributed checker when it fits (`r` on rank 0 with the per-state
  /// vectors gathered; on the other ranks the global figures only); false: run the single-process checker.
  template <class D>
  bool check(const D& chain, const pctl::property& property, const verify_options& options, check_result& r) {
    if (!comm_) return false;
    std::string why;
    if constexpr (!std::is_same_v<D, sparse_dtmc>) {
      why = "a chain induced from --model and --policy";
    } else {
      try {
        distributed::detail::require_supported(property);
        if (options.method == solution_method::sparse_lu) why = "--exact";
        if (options.storage == storage_precision::float_precision) why = "--storage float";
      } catch (const distributed::unsupported_property& e) {
        why = e.what();
      }
    }
    if (!why.empty()) {
      if (comm_->size() == 1) return single_process();
      throw error({.message = "under mpirun with " + std::to_string(comm_->size()) + " ranks, dtplan check cannot "
                              "distribute this request",
                   .found = why, .hint = "run with one process (no mpirun, or -np 1)"});
    }
    if constexpr (std::is_same_v<D, sparse_dtmc>) {
      const distributed::communicator& comm = *comm_;
      std::vector<distributed::reward_input> rewards;
      for (const reward_structure& s : options.rewards) rewards.push_back({s.name, s.state_rewards, s.transition_rewards});
      const distributed::local_dtmc block = distributed::distribute(comm, chain, rewards);
      // Errors of the property (an unknown label or reward structure) are found alike on every rank.
      distributed::check_block_result c = distributed::check(comm, block, property, options);
      r = std::move(c.result);
      r.values = distributed::gather(comm, block.partition, std::span<const real>(r.values));
      r.lower = distributed::gather(comm, block.partition, std::span<const real>(r.lower));
      r.upper = distributed::gather(comm, block.partition, std::span<const real>(r.upper));
      finish(c.comm_s, c.halo_values);
    }
    return true;
  }

  [[nodiscard]] bool root() const { return !comm_ || comm_->root(); }

  /// Adds "ranks", "halo_values" and "comm_s" under mpirun.
  void add_keys(nlohmann::json& j) const {
    if (!comm_) return;
    j["ranks"] = comm_->size();
    j["halo_values"] = halo_values_;
    j["comm_s"] = comm_s_;
  }

 private:
  bool single_process() {
    halo_values_ = 0;
    comm_s_ = 0.0;
    return false;
  }
  void finish(double comm_s, std::uint64_t halo_values) {
    comm_s_ = comm_->max(comm_s);
    halo_values_ = halo_values;
  }

  std::unique_ptr<distributed::environment> env_;
  std::optional<distributed::communicator> comm_;
  std::uint64_t halo_values_ = 0;
  double comm_s_ = 0.0;
#else
  bool solve(const sparse_mdp&, const std::string&, const value_iteration&, mdp_solution&) { return false; }
  template <class D>
  bool check(const D&, const pctl::property&, const verify_options&, check_result&) { return false; }
  [[nodiscard]] bool root() const { return true; }
  void add_keys(nlohmann::json&) const {}
#endif
};

}  // namespace dtplan::cli
