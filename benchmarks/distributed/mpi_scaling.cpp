// The MPI back end's figures (benchmarks/distributed/README.md): run under mpirun, one JSON line per case on rank 0.
//
//   mpirun -np K mpi_scaling solve random N A S     random sparse MDP (tests/solver/generators.hpp), N states, A actions,
//                                                   S successors per row, γ = 0.95, generated per rank
//   mpirun -np K mpi_scaling solve catch SAMPLES [SIGMA]
//                                                   the implicit catch task on a 1 cm grid (51·10·51 cells, grasp flag,
//                                                   human arm, noise σ in samples, default 0), SAMPLES ball samples:
//                                                   52,020·SAMPLES states, each rank computing only its own rows
//   mpirun -np K mpi_scaling solve config CONFIG.json
//                                                   the catch task a JSON configuration describes (io/task_config.hpp,
//                                                   e.g. examples/icub_catch/configs/), implicit, rows per rank
//   mpi_scaling halo catch SAMPLES SIGMA            one process: the halo of every rank of a block partition into
//                                                   K = 2, 4, ..., 64 blocks, from the task's sparsity pattern
//   mpi_scaling halo paper SIGMA                    the same for the paper's task (10,584 states)
//
// solve prints: states, non-zeros, sweeps, status, bound, the solve's wall time (max over ranks), its communication
// time (max over ranks, halo exchanges and reductions), the compute time per rank, the halo values per sweep, the
// bytes per rank of the block (CSR rows, two value vectors, policy), and the generation time.
#include "../../tests/solver/generators.hpp"

#include <dtplan/distributed.hpp>
#include <dtplan/io/task_config.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/problems/paper_task.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace dtplan;
namespace dd = dtplan::distributed;

mdp<paper_task>::parameters fine_catch(std::size_t samples, real sigma) {
  auto p = paper_parameters(sigma, true);
  const uniform_grid<3> ws(box<3>{{-0.25, 0.57, 0.10}, {0.25, 0.66, 0.60}}, {0.01, 0.01, 0.01});
  p.workspace = ws;
  p.controller = ideal_controller(ws, edge_rule::stay);
  // The line of the 200-sample scale run (bench_task), covered in `samples` steps.
  p.trajectory = line_trajectory{.start = {-0.25, 0.53, 0.35}, .velocity = 0.5 / static_cast<real>(samples),
                                 .samples = samples};
  p.noise.metres_per_step = p.trajectory.velocity;
  p.catching.distance = 0.01;
  p.reward.term<0>().scale = diagonal<l2>(ws.region());
  p.start_hand = {0.0, 0.66, 0.40};
  return p;
}

std::size_t block_bytes(const dd::local_mdp& m) {
  return m.row_offsets().size() * sizeof(nnz_index) + m.columns().size() * sizeof(state_index) +
         m.probabilities().size() * sizeof(real) + m.rewards().size() * sizeof(real) +
         2 * (m.num_states() + m.halo().size()) * sizeof(real) + m.num_states() * sizeof(action_index);
}

int solve_case(const dd::communicator& comm, const std::string& name, const dd::local_mdp& m, double generate_s) {
  comm.barrier();
  const dd::mdp_block_solution s = dd::solve(comm, value_iteration{.epsilon = 1e-6}, m);
  const double compute = s.time_s - s.comm_s;
  std::vector<double> per_rank{s.time_s, s.comm_s, compute, generate_s, s.compute_cpu_s};
  comm.allreduce(std::span<double>(per_rank), MPI_MAX);
  const double cpu_total = comm.allreduce(s.compute_cpu_s, MPI_SUM);
  const double min_compute = comm.min(compute);
  const real value_initial = dd::start_value(comm, m.partition(), m.global_initial(), s.values);
  const std::uint64_t local_nnz = m.columns().size();
  const std::uint64_t max_bytes = comm.allreduce(static_cast<std::uint64_t>(block_bytes(m)), MPI_MAX);
  const std::uint64_t max_halo = comm.allreduce(static_cast<std::uint64_t>(m.halo().size()), MPI_MAX);
  const std::uint64_t max_owned = comm.allreduce(static_cast<std::uint64_t>(m.num_states()), MPI_MAX);
  (void)local_nnz;
  if (comm.root()) {
    const nlohmann::json j{{"case", name},
                           {"ranks", comm.size()},
                           {"states", m.global_states()},
                           {"actions", m.num_actions()},
                           {"transitions", m.global_transitions()},
                           {"sweeps", s.iterations},
                           {"status", std::string(to_string(s.status))},
                           {"bound", s.bound},
                           {"value_initial", value_initial},
                           {"solve_s", per_rank[0]},
                           {"comm_s", per_rank[1]},
                           {"comm_share", per_rank[0] > 0 ? per_rank[1] / per_rank[0] : 0.0},
                           {"compute_s_max", per_rank[2]},
                           {"compute_s_min", min_compute},
                           {"ns_per_transition_sweep", 1e9 * per_rank[2] * comm.size() /
                                                           (static_cast<double>(m.global_transitions()) * s.iterations)},
                           {"compute_cpu_s_max", per_rank[4]},
                           {"compute_cpu_s_total", cpu_total},
                           {"halo_values", s.halo_values},
                           {"halo_max_rank", max_halo},
                           {"owned_max_rank", max_owned},
                           {"bytes_max_rank", max_bytes},
                           {"generate_s", per_rank[3]}};
    std::cout << j.dump() << std::endl;
  }
  return 0;
}

/// The halo of each block of a K-way block partition, from the rows of `m` (one process, no MPI calls).
template <Mdp M>
void halo_table(const std::string& name, const M& m) {
  const std::uint64_t n = m.num_states();
  for (int k = 2; k <= 64; k *= 2) {
    const dd::block_partition p = dd::block_partition::even(n, k);
    std::uint64_t largest = 0, total = 0;
    double worst_fraction = 0.0;
    for (int r = 0; r < k; ++r) {
      std::set<std::uint64_t> halo;
      for (std::uint64_t s = p.begin(r); s < p.end(r); ++s)
        for (action_index a = 0; a < m.num_actions(); ++a)
          for (auto [t, prob] : m.transition(static_cast<state_index>(s), a))
            if (t < p.begin(r) || t >= p.end(r)) halo.insert(t);
      largest = std::max<std::uint64_t>(largest, halo.size());
      total += halo.size();
      if (p.count(r) > 0) worst_fraction = std::max(worst_fraction, static_cast<double>(halo.size()) / static_cast<double>(p.count(r)));
    }
    const nlohmann::json j{{"case", name},      {"states", n},          {"blocks", k},
                           {"halo_total", total}, {"halo_max_block", largest}, {"halo_fraction_max", worst_fraction},
                           {"owned_per_block", n / static_cast<std::uint64_t>(k)}};
    std::cout << j.dump() << std::endl;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const dd::environment env(&argc, &argv);
  const dd::communicator comm;
  const std::vector<std::string> a(argv + 1, argv + argc);
  return dd::run_or_abort(comm, [&]() -> int {
    if (a.size() >= 2 && a[0] == "solve" && a[1] == "random" && a.size() == 5) {
      const auto n = static_cast<state_index>(std::stoul(a[2]));
      const auto na = static_cast<action_index>(std::stoul(a[3]));
      const auto k = static_cast<unsigned>(std::stoul(a[4]));
      // Every rank generates the same model and keeps its rows (the generator draws rows in sequence).
      const double t = MPI_Wtime();
      const dd::local_mdp m = dd::distribute(comm, test::random_sparse_mdp(n, na, k, 20240601));
      return solve_case(comm, "random N=" + a[2] + " A=" + a[3] + " K=" + a[4], m, MPI_Wtime() - t);
    }
    if ((a.size() == 3 || a.size() == 4) && a[0] == "solve" && a[1] == "catch") {
      const std::string sigma = a.size() == 4 ? a[3] : "0";
      const mdp<paper_task> task(fine_catch(std::stoul(a[2]), std::stod(sigma)));
      const double t = MPI_Wtime();
      const dd::local_mdp m = dd::generate_mdp(comm, task);
      return solve_case(comm, "catch 1cm samples=" + a[2] + " sigma=" + sigma, m, MPI_Wtime() - t);
    }
    if (a.size() == 3 && a[0] == "solve" && a[1] == "config") {
      const task_config c = read_task_config(a[2]);
      return with_task_mdp(c, [&](const auto& task) {
        const double t = MPI_Wtime();
        const dd::local_mdp m = dd::generate_mdp(comm, task);
        return solve_case(comm, "config " + a[2], m, MPI_Wtime() - t);
      });
    }
    if (a.size() == 4 && a[0] == "halo" && a[1] == "catch") {
      if (comm.root()) halo_table("catch 1cm samples=" + a[2] + " sigma=" + a[3], mdp<paper_task>(fine_catch(std::stoul(a[2]), std::stod(a[3]))));
      return 0;
    }
    if (a.size() == 3 && a[0] == "halo" && a[1] == "paper") {
      if (comm.root()) halo_table("paper sigma=" + a[2], mdp<paper_task>(paper_parameters(std::stod(a[2]), true)));
      return 0;
    }
    std::fputs("usage: mpi_scaling solve random N A S | solve catch SAMPLES [SIGMA] | solve config CONFIG.json | halo catch SAMPLES SIGMA | halo paper SIGMA\n",
               stderr);
    return 2;
  });
}
