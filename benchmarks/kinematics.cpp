// Kinematics throughput: FK + end-effector Jacobian of the 10-link iCub chain (target:
// >= 2,000,000 per core), and IK solves from a warm start one 2 cm cell away. Baseline in
// the same run: FK alone.
#include <dtplan/kinematics.hpp>

#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <vector>

using namespace dtplan;

namespace {

std::vector<icub_arm::joint_vector> random_configurations(const icub_arm& c, std::size_t n) {
  std::mt19937_64 rng(3);
  std::vector<icub_arm::joint_vector> out;
  for (std::size_t k = 0; k < n; ++k) {
    icub_arm::joint_vector q;
    for (std::size_t i = 0; i < 10; ++i)
      q[static_cast<int>(i)] = std::uniform_real_distribution<real>(c.link(i).min, c.link(i).max)(rng);
    out.push_back(q);
  }
  return out;
}

void BM_fk(benchmark::State& state) {
  const auto c = make_icub_arm({.free_torso = true});
  const auto qs = random_configurations(c, 1024);
  std::size_t k = 0;
  for (auto _ : state) {
    auto f = forward_kinematics(c, qs[k++ & 1023]);
    benchmark::DoNotOptimize(f);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_fk);

void BM_fk_and_jacobian(benchmark::State& state) {
  const auto c = make_icub_arm({.free_torso = true});
  const auto qs = random_configurations(c, 1024);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto f = forward_kinematics(c, qs[k++ & 1023]);
    auto j = geometric_jacobian(f);
    benchmark::DoNotOptimize(j);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_fk_and_jacobian);

// IK from the posture that reaches one cell to the centre of a neighbouring cell (2 cm).
void BM_ik_warm_start_one_cell(benchmark::State& state) {
  const auto c = make_icub_arm();
  icub_arm::joint_vector home;
  home << 0, 0, 0, -25, 20, 0, 50, 0, 0, 0;
  home *= std::numbers::pi / 180;
  struct task {
    icub_arm::joint_vector q;
    Eigen::Vector3d target;
  };
  std::vector<task> tasks;
  std::mt19937_64 rng(9);
  const Eigen::Vector3d steps[6] = {{0.02, 0, 0}, {-0.02, 0, 0}, {0, 0.02, 0}, {0, -0.02, 0}, {0, 0, 0.02}, {0, 0, -0.02}};
  for (const auto& q : random_configurations(c, 256)) {
    const auto qc = c.clamp(q);
    const Eigen::Vector3d x = end_effector_pose(c, qc).translation();
    for (const auto& s : steps) {
      const Eigen::Vector3d t = x + s;
      if (inverse_kinematics(c, t, qc).converged()) tasks.push_back({qc, t});
    }
  }
  std::size_t k = 0, converged = 0;
  for (auto _ : state) {
    const auto& t = tasks[k++ % tasks.size()];
    const auto r = inverse_kinematics(c, t.target, t.q);
    converged += r.converged();
    benchmark::DoNotOptimize(r.q);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["converged"] = static_cast<double>(converged) / static_cast<double>(std::max<std::size_t>(k, 1));
}
BENCHMARK(BM_ik_warm_start_one_cell);

}  // namespace
