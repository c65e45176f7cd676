// The public benchmark .pomdp files read as MDPs (observations ignored): value iteration (Jacobi and
// Gauss–Seidel), topological value iteration, modified and exact policy iteration agree to 1e-9
// wherever they certify; undiscounted files are either certified or reported without a bound.
#include <dtplan/io/read_model.hpp>
#include <dtplan/solver.hpp>

#include "../support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <variant>
#include <vector>

using namespace dtplan;

namespace {
real max_abs_diff(const std::vector<real>& a, const std::vector<real>& b) {
  real d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
}  // namespace

TEST_CASE("benchmark .pomdp files as MDPs: VI, GS, topological, MPI and PI agree to 1e-9") {
  const auto dir = test::benchmark_dir();
  DTPLAN_SKIP_UNLESS(dir, "shared/benchmarks not available");
  std::vector<std::filesystem::path> files;
  for (const char* sub : {"pomdp/cassandra", "pomdp/pomdpfiles-jl", "pomdp/rocksample-zmdp", "pomdp/sarsop"})
    if (std::filesystem::is_directory(*dir / sub))
      for (const auto& e : std::filesystem::directory_iterator(*dir / sub)) {
        auto ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (ext == ".pomdp") files.push_back(e.path());
      }
  std::sort(files.begin(), files.end());
  DTPLAN_SKIP_UNLESS(!files.empty(), "no .pomdp files found");
  std::size_t discounted = 0, undiscounted_certified = 0, undiscounted_uncertified = 0, unreadable = 0;
  for (const auto& file : files) {
    CAPTURE(file.string());
    std::variant<sparse_mdp, sparse_pomdp> model;
    try {
      model = read_model(file);
    } catch (const error& e) {
      ++unreadable;  // the reader's own tests decide what must be readable
      MESSAGE("not read: " << std::string(e.what()));
      continue;
    }
    const sparse_mdp& m = std::holds_alternative<sparse_pomdp>(model) ? std::get<sparse_pomdp>(model).as_mdp()
                                                                     : std::get<sparse_mdp>(model);
    const auto vi = solve(value_iteration{.epsilon = 1e-10, .stop = time_limit{5.0}}, m);
    if (m.discount() < 1.0) {
      ++discounted;
      // Doubles bound what can be certified: McQueen's interval is γ/(1−γ) times a rounding-level span
      // of ulp(max |V|); for γ = 0.999 and |V| ~ 10³ that is ~1e-10. Ask for no less than 16 times it.
      REQUIRE(vi.status == solver_status::converged);
      real v_max = 0.0;
      for (real v : vi.values) v_max = std::max(v_max, std::abs(v));
      const real floor = 16.0 * m.discount() / (1.0 - m.discount()) * std::numeric_limits<real>::epsilon() * v_max;
      const real eps = std::max(1e-10, floor);
      const real agree = std::max(1e-9, 4.0 * eps);
      const auto gs = solve(value_iteration{.epsilon = eps, .order = sweep_order::gauss_seidel}, m);
      const auto tvi = solve(topological_value_iteration{.epsilon = eps}, m);
      const auto mpi = solve(policy_iteration{.epsilon = eps}, m);
      const auto pi = solve(policy_iteration{.epsilon = eps, .exact_evaluation = true}, m);
      for (const auto* r : {&gs, &tvi, &mpi, &pi}) {
        REQUIRE(r->status == solver_status::converged);
        CHECK(r->bound <= eps);
        CHECK(max_abs_diff(r->values, vi.values) <= agree);
      }
    } else if (vi.status == solver_status::converged) {
      const real eps = 1e-10;
      ++undiscounted_certified;
      REQUIRE(analyse_absorption(m).all_policies_proper());
      const auto tvi = solve(topological_value_iteration{.epsilon = eps}, m);
      REQUIRE(tvi.status == solver_status::converged);
      CHECK(max_abs_diff(tvi.values, vi.values) <= 1e-9);
      CHECK(bellman_residual(m, std::span<const real>(vi.values), 1.0) <= 1e-9);
    } else {
      ++undiscounted_uncertified;  // honest: no bound claimed
      CHECK_FALSE(analyse_absorption(m).all_policies_proper());
      CHECK(vi.bound == std::numeric_limits<real>::infinity());
    }
  }
  MESSAGE(files.size() << " files: " << discounted << " discounted, " << undiscounted_certified
                       << " undiscounted certified, " << undiscounted_uncertified << " undiscounted without a bound, "
                       << unreadable << " not read");
  CHECK(discounted > 20);
}
