// dtplan's SARSOP-like solver on the standard benchmark files that SARSOP solves in
// well under a second, against SARSOP's recorded bounds (facts/sarsop.md): the bounds must
// be consistent (L ≤ SARSOP's U, U ≥ SARSOP's L) and the gap reach SARSOP's precision 1e-3.
// The slow files are in benchmarks/pomdp.cpp. Skipped when the benchmark files are absent.
#include "../support.hpp"
#include "exact_values.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace dtplan;

namespace {
struct recorded {
  const char* file;
  real lower;  // SARSOP's LB at b0
  real upper;  // SARSOP's UB at b0
};
// From facts/sarsop.md (APPL 0.96, precision 1e-3). 1d.noisy and 4x4.95 crash SARSOP on the
// original files (start beliefs summing to 0.999999 / 1.000005); their values are from the
// renormalised variants, which dtplan's reader produces from the originals.
constexpr recorded fast_files[] = {
    {"pomdp/cassandra/1d.POMDP", 1.26034, 1.26133},
    {"pomdp/cassandra/4x3.95.POMDP", 1.88988, 1.89085},
    {"pomdp/cassandra/cheese.95.POMDP", 3.48525, 3.48624},
    {"pomdp/cassandra/parr95.95.POMDP", 7.20012, 7.20104},
    {"pomdp/cassandra/shuttle.95.POMDP", 32.889, 32.8897},
    {"pomdp/cassandra/tiger.95.POMDP", 19.3711, 19.3721},
    {"pomdp/cassandra/tiger.aaai.POMDP", 1.93301, 1.9339},
    {"pomdp/cassandra/uav-search.raissa-bravo.orig.POMDP", 4.29598, 4.29647},
    {"pomdp/pomdpfiles-jl/ejs-ft-counter.POMDP", -3.1819, -3.18182},
    {"pomdp/pomdpfiles-jl/marking.POMDP", 2.75127, 2.75224},
    {"pomdp/pomdpfiles-jl/mcc-example1.POMDP", 0.379311, 0.380169},
    {"pomdp/pomdpfiles-jl/mcc-example2.POMDP", 0.379311, 0.380169},
    {"pomdp/pomdpfiles-jl/paint.95.POMDP", 3.29358, 3.29456},
    {"pomdp/pomdpfiles-jl/saci-s12-a6-z5.95.POMDP", 14.8338, 14.8345},
    {"pomdp/pomdpfiles-jl/saci-s100-a10-z31.POMDP", 16.6206, 16.6214},
    {"pomdp/pomdpfiles-jl/web-mall.POMDP", 6.90423, 6.90512},
    {"pomdp/pomdpfiles-jl/1d.noisy.POMDP", 1.24159, 1.24237},
    {"pomdp/pomdpfiles-jl/4x4.95.POMDP", 3.73227, 3.73313},
    {"pomdp/rocksample-zmdp/RockSample_4_4.pomdp", 17.9245, 17.9245},
    {"pomdp/sarsop/Tiger.pomdp", 19.3711, 19.3721},
};
}  // namespace

TEST_CASE("benchmark files: bounds consistent with SARSOP's, precision 1e-3 reached") {
  DTPLAN_SKIP_UNLESS(test::benchmark_dir(), "benchmark files not found");
  for (const auto& f : fast_files) {
    const auto path = test::benchmark_file(f.file);
    if (!path) {
      DTPLAN_PARTLY_ABSENT(std::string(f.file));
      continue;
    }
    CAPTURE(std::string(f.file));
    const auto m = read_pomdp(*path);
    const auto r = solve(sarsop{.precision = 1e-3, .timeout_s = 10.0}, m);
    CHECK(r.status == solver_status::gap_reached);
    CHECK(r.upper - r.lower <= 1e-3);
    // The table prints 6 significant digits: allow half a unit of the last one beyond the 1e-6.
    const auto rounding = [](real v) { return 0.5e-5 * std::pow(10.0, std::floor(std::log10(std::abs(v)))); };
    CHECK(r.lower <= f.upper + 1e-6 + rounding(f.upper));
    CHECK(r.upper >= f.lower - 1e-6 - rounding(f.lower));
    // The policy, executed, earns at least L and at most V* ≤ U — its own α·b would be L by definition.
    // Exactly by a linear solve on its policy graph where that is small; otherwise by simulation: the
    // H-step mean's 99.9% interval (3.29 sd/√n) must meet [L, U] shifted by the γ^H tail's range.
    if (const auto executed = test::policy_graph_value(m, r.policy, 5000)) {
      MESSAGE(std::string(f.file) << ": policy graph of " << executed->nodes << " beliefs, value " << executed->value);
      CHECK(executed->value >= r.lower - 1e-7 * std::max(1.0, std::abs(r.lower)));
      CHECK(executed->value <= r.upper + 1e-7 * std::max(1.0, std::abs(r.upper)));
    } else {
      const auto sim = simulate_policy(m, r.policy, {.episodes = 2000, .seed = 17});
      real rmin = m.reward(0, 0), rmax = rmin;
      for (auto x : m.rewards()) rmin = std::min(rmin, x), rmax = std::max(rmax, x);
      const real tail = std::pow(m.discount(), static_cast<real>(sim.horizon)) / (1.0 - m.discount());
      const real half = sim.half_width * 3.29 / 1.96;
      MESSAGE(std::string(f.file) << ": simulated " << sim.mean << " +- " << half << " (tail " << tail * rmin << " .. "
                     << tail * rmax << ")");
      CHECK(sim.mean + half >= r.lower - tail * rmax);
      CHECK(sim.mean - half <= r.upper - tail * rmin);
    }
  }
}

TEST_CASE("benchmark files: undiscounted models are refused with a reason, not an assertion") {
  const auto path = test::benchmark_file("pomdp/cassandra/concert.POMDP");
  DTPLAN_SKIP_UNLESS(path, "concert.POMDP not found");
  const auto m = read_pomdp(*path);
  REQUIRE(m.discount() == 1.0);
  CHECK_THROWS_WITH_AS((void)solve(sarsop{}, m), doctest::Contains("discount"), error);
}
