// Cassandra .pomdp / .mdp: the grammar's forms against hand-solved models, the public benchmark
// files against the sizes SARSOP's header script recorded (facts/sarsop.md), round trips,
// and the corpus of malformed files in tests/data/bad with their exact messages.
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/model/check_model.hpp>

#include "../support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

sparse_pomdp pomdp_of(std::string_view text, const cassandra_options& o = {}) {
  auto m = parse_cassandra(text, "inline.pomdp", o);
  REQUIRE(m.is_pomdp());
  return std::get<sparse_pomdp>(std::move(m.model));
}
sparse_mdp mdp_of(std::string_view text) {
  auto m = parse_cassandra(text, "inline.mdp");
  REQUIRE(!m.is_pomdp());
  return std::get<sparse_mdp>(std::move(m.model));
}
std::string error_of(std::string_view text, const cassandra_options& o = {}) {
  try {
    (void)parse_cassandra(text, "f", o);
  } catch (const error& e) {
    return e.what();
  }
  return "no error";
}

real t_of(const sparse_mdp& m, state_index s, action_index a, state_index s2) {
  for (auto [i, p] : m.transition(s, a))
    if (i == s2) return p;
  return 0.0;
}
real o_of(const sparse_pomdp& m, action_index a, state_index s2, observation_index o) {
  for (auto [i, p] : m.observation(a, s2))
    if (i == o) return p;
  return 0.0;
}

/// Same sizes, and every probability and reward equal within `eps`.
void require_same(const sparse_mdp& a, const sparse_mdp& b, real eps = 1e-12, bool same_convention = true) {
  REQUIRE(a.num_states() == b.num_states());
  REQUIRE(a.num_actions() == b.num_actions());
  REQUIRE(a.num_transitions() == b.num_transitions());
  CHECK(a.discount() == doctest::Approx(b.discount()).epsilon(eps));
  for (state_index s = 0; s < a.num_states(); ++s)
    for (action_index x = 0; x < a.num_actions(); ++x) {
      const auto ra = a.transition(s, x), rb = b.transition(s, x);
      REQUIRE(ra.size() == rb.size());
      for (std::size_t k = 0; k < ra.size(); ++k) {
        REQUIRE(ra.index(k) == rb.index(k));
        REQUIRE(std::abs(ra.probability(k) - rb.probability(k)) <= eps);
      }
      REQUIRE(std::abs(a.reward(s, x) - b.reward(s, x)) <= eps * std::max(1.0, std::abs(a.reward(s, x))));
    }
  const auto& ia = a.initial_distribution();
  const auto& ib = b.initial_distribution();
  REQUIRE(ia.size() == ib.size());
  for (std::size_t k = 0; k < ia.size(); ++k) {
    REQUIRE(ia.index(k) == ib.index(k));
    REQUIRE(std::abs(ia.probability(k) - ib.probability(k)) <= eps);
  }
  CHECK(a.metadata().state_names == b.metadata().state_names);
  CHECK(a.metadata().action_names == b.metadata().action_names);
  if (same_convention) CHECK(a.metadata().rewards_were_costs == b.metadata().rewards_were_costs);
}
void require_same(const sparse_pomdp& a, const sparse_pomdp& b, real eps = 1e-12, bool same_convention = true) {
  require_same(a.as_mdp(), b.as_mdp(), eps, same_convention);
  REQUIRE(a.num_observations() == b.num_observations());
  REQUIRE(a.num_observation_entries() == b.num_observation_entries());
  for (action_index x = 0; x < a.num_actions(); ++x)
    for (state_index s = 0; s < a.num_states(); ++s) {
      const auto ra = a.observation(x, s), rb = b.observation(x, s);
      REQUIRE(ra.size() == rb.size());
      for (std::size_t k = 0; k < ra.size(); ++k) {
        REQUIRE(ra.index(k) == rb.index(k));
        REQUIRE(std::abs(ra.probability(k) - rb.probability(k)) <= eps);
      }
    }
  CHECK(a.metadata().observation_names == b.metadata().observation_names);
}

template <class M>
M round_trip(const M& m) {
  std::ostringstream out;
  if constexpr (std::is_same_v<M, sparse_pomdp>) write_pomdp(m, out);
  else write_mdp(m, out);
  auto back = parse_cassandra(out.str(), "written");
  return std::get<M>(std::move(back.model));
}

}  // namespace

TEST_CASE("tiger: sizes, names, the matrix forms and R(s, a)") {
  const sparse_pomdp m = read_pomdp(test::data_dir() / "tiger.pomdp");
  CHECK(m.num_states() == 2);
  CHECK(m.num_actions() == 3);
  CHECK(m.num_observations() == 2);
  CHECK(m.discount() == 0.95);
  CHECK(m.metadata().state_names == std::vector<std::string>{"tiger-left", "tiger-right"});
  CHECK(m.metadata().action_names == std::vector<std::string>{"listen", "open-left", "open-right"});
  CHECK(!m.metadata().rewards_were_costs);
  // listen: identity; opening: uniform.
  CHECK(t_of(m.as_mdp(), 0, 0, 0) == 1.0);
  CHECK(t_of(m.as_mdp(), 0, 0, 1) == 0.0);
  CHECK(t_of(m.as_mdp(), 1, 1, 0) == 0.5);
  CHECK(m.num_transitions() == 2 + 4 + 4);
  CHECK(o_of(m, 0, 0, 0) == 0.85);
  CHECK(o_of(m, 0, 1, 0) == 0.15);
  CHECK(o_of(m, 2, 1, 1) == 0.5);
  CHECK(m.reward(0, 0) == -1.0);
  CHECK(m.reward(0, 1) == -100.0);
  CHECK(m.reward(1, 1) == 10.0);
  CHECK(m.reward(0, 2) == 10.0);
  CHECK(m.reward(1, 2) == -100.0);
  // No start: uniform.
  CHECK(m.initial_belief().size() == 2);
  CHECK(m.initial_belief()[0] == 0.5);
  CHECK(check_model(m).ok());
}

TEST_CASE("later statements override earlier ones, cell by cell") {
  const auto m = pomdp_of(R"(
discount: 0.9 values: reward states: 3 actions: 2 observations: 2
T: * : * : * 0.0          # blanket zero first
T: * : * : 0 1.0          # everything to state 0 ...
T: 1 : 2 : 0 0.0          # ... except action 1 in state 2,
T: 1 : 2 : 1 0.25         # which goes to 1 or 2
T: 1 : 2 : 2 0.75
T: 0 : 1                  # a row replaces the whole row
0 0.5 0.5
O: * : * : * 0.5
O: 0 : 0 : 0 1
O: 0 : 0 : 1 0
R: * : * : * : * 1
R: 0 : 1 : * : * 2
)");
  const auto& d = m.as_mdp();
  CHECK(t_of(d, 0, 0, 0) == 1.0);
  CHECK(t_of(d, 2, 1, 0) == 0.0);
  CHECK(t_of(d, 2, 1, 1) == 0.25);
  CHECK(t_of(d, 2, 1, 2) == 0.75);
  CHECK(d.transition(2, 1).size() == 2);
  CHECK(t_of(d, 1, 0, 0) == 0.0);
  CHECK(t_of(d, 1, 0, 1) == 0.5);
  CHECK(o_of(m, 0, 0, 0) == 1.0);
  CHECK(m.observation(0, 0).size() == 1);
  CHECK(o_of(m, 1, 0, 1) == 0.5);
  CHECK(m.reward(1, 0) == 2.0);
  CHECK(m.reward(1, 1) == 1.0);
  CHECK(m.reward(0, 0) == 1.0);
}

TEST_CASE("rewards depending on s' and o are averaged under T and O") {
  // From state 0 under action 0: to 0 w.p. 0.3, to 1 w.p. 0.7. In state 1, observation 1 w.p. 0.2.
  // R(a0, s0, s'=1, *) = 10, but R(a0, s0, 1, o1) = 60 (later, more specific); elsewhere 0.
  const auto m = pomdp_of(R"(
discount: 0.5 values: reward states: 2 actions: 1 observations: 2
T: 0 : 0 0.3 0.7
T: 0 : 1 : 1 1
O: 0 : 0 1 0
O: 0 : 1 0.8 0.2
R: 0 : 0 : 1 : * 10
R: 0 : 0 : 1 : 1 60
R: 0 : 1
5 5
7 9
)");
  // R(s0) = 0.7 * (0.8 * 10 + 0.2 * 60) = 0.7 * 20 = 14.
  CHECK(m.reward(0, 0) == doctest::Approx(14.0).epsilon(1e-14));
  // R(s1): T(1|1) = 1, O row (0.8, 0.2) over (7, 9): 7.4.
  CHECK(m.reward(1, 0) == doctest::Approx(7.4).epsilon(1e-14));
  auto raw = parse_cassandra("discount: 0.5 states: 2 actions: 1 observations: 2 T: 0 identity O: 0 uniform "
                             "R: 0 : 0 : 1 : * 10 R: 0 : 0 : 1 : 1 60");
  CHECK(raw.file_reward(0, 0, 1, 1) == 60.0);
  CHECK(raw.file_reward(0, 0, 1, 0) == 10.0);
  CHECK(raw.file_reward(0, 1, 1, 0) == 0.0);
}

TEST_CASE("start forms: vector, uniform, a state, include, exclude, reset") {
  const std::string pre = "discount: 0.9 values: reward states: a b c d actions: 1 observations: 1 ";
  const std::string rest = " T: 0 identity O: 0 uniform";
  CHECK(pomdp_of(pre + "start: 0.1 0.2 0.3 0.4" + rest).initial_belief()[3] == 0.4);
  CHECK(pomdp_of(pre + "start: uniform" + rest).initial_belief()[2] == 0.25);
  const auto point = pomdp_of(pre + "start: c" + rest).initial_belief();
  CHECK(point.size() == 1);
  CHECK(point[2] == 1.0);
  CHECK(pomdp_of(pre + "start: 3" + rest).initial_belief()[3] == 1.0);
  const auto inc = pomdp_of(pre + "start include: a 3" + rest).initial_belief();
  CHECK(inc.size() == 2);
  CHECK(inc[0] == 0.5);
  CHECK(inc[3] == 0.5);
  const auto exc = pomdp_of(pre + "start exclude: b" + rest).initial_belief();
  CHECK(exc.size() == 3);
  CHECK(exc[0] == doctest::Approx(1.0 / 3));
  CHECK(exc[1] == 0.0);
  const auto reset = pomdp_of(pre + "start: 0 0 0.5 0.5 T: 0 identity T: 0 : a reset O: 0 uniform");
  CHECK(t_of(reset.as_mdp(), 0, 0, 2) == 0.5);
  CHECK(t_of(reset.as_mdp(), 0, 0, 0) == 0.0);
}

TEST_CASE("lexical variants: no spaces, tabs, comments, values on the next line, trailing dots, integers") {
  const auto m = pomdp_of("discount:\n1\nvalues:\treward # c\nstates:\n\tx\n\ty-1_2\nactions: go\nobservations: 1\n"
                          "T:go\n1. 0\n0 1.\nO:go:*:0\n1\nR:go:x:*:*\n-3\n");
  CHECK(m.discount() == 1.0);
  CHECK(m.metadata().state_names[1] == "y-1_2");
  CHECK(m.reward(0, 0) == -3.0);
  CHECK(t_of(m.as_mdp(), 1, 0, 1) == 1.0);
}

TEST_CASE("numeric indices with named states, values: cost, missing discount") {
  auto r = parse_cassandra("values: cost states: a b actions: x y observations: 1 T: * identity O: * uniform "
                           "R: y : 1 : * : * 4");
  const auto& m = std::get<sparse_pomdp>(r.model);
  CHECK(m.metadata().rewards_were_costs);
  CHECK(m.reward(1, 1) == -4.0);
  CHECK(m.discount() == 1.0);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].find("no 'discount:'") != std::string::npos);
  // Costs survive a round trip as costs.
  const auto back = round_trip(m);
  CHECK(back.metadata().rewards_were_costs);
  CHECK(back.reward(1, 1) == -4.0);
}

TEST_CASE("an .mdp file is an MDP") {
  const auto m = mdp_of("discount: 0.9 values: reward states: 2 actions: 2\n"
                        "T: 0 identity\nT: 1 : 0 : 1 1\nT: 1 : 1 : 0 1\nR: 1 : 0 : 1 5\nR: 0 : * : * : * 1\n");
  CHECK(m.num_states() == 2);
  CHECK(t_of(m, 0, 1, 1) == 1.0);
  CHECK(m.reward(0, 1) == 5.0);
  CHECK(m.reward(1, 0) == 1.0);
  require_same(m, round_trip(m));
  CHECK(error_of("states: 2 actions: 1 T: 0 identity O: 0 uniform").find("O: statement in a file without observations") !=
        std::string::npos);
  const auto path = std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / "io-roundtrip.mdp";
  write_mdp(m, path);
  auto v = read_model(path);
  REQUIRE(std::holds_alternative<sparse_mdp>(v));
  require_same(m, std::get<sparse_mdp>(v));
  CHECK_THROWS_WITH_AS((void)read_pomdp(path), doctest::Contains("is an MDP, not a POMDP"), error);
}

TEST_CASE("rows off by more than the tolerance are errors, within it they are renormalised with a warning") {
  const std::string head = "discount: 0.9 states: 2 actions: 1 observations: 1 O: 0 uniform\n";
  CHECK(error_of(head + "T: 0 : 0 0.5 0.4\nT: 0 : 1 0 1") ==
        "f:2: T probabilities of action 0, state 0 do not sum to one: expected a sum of 1 within 1e-05, found sum 0.9; "
        "hint: the line is that of the last statement setting this row; later statements override earlier ones");
  std::vector<std::string> seen;
  cassandra_options o;
  o.on_warning = [&](const std::string& w) { seen.push_back(w); };
  const std::string head2 = "discount: 0.9 states: 2 actions: 1 observations: 1 start: 0.333333 0.666666\n";
  const auto m = pomdp_of(head2 + "O: 0 uniform T: 0 : 0 0.499999 0.5\nT: 0 : 1 0 1\n", o);
  CHECK(t_of(m.as_mdp(), 0, 0, 0) + t_of(m.as_mdp(), 0, 0, 1) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(m.initial_belief()[1] == doctest::Approx(2.0 / 3).epsilon(1e-12));
  REQUIRE(seen.size() == 2);
  CHECK(seen[0] == "inline.pomdp: warning: line 1: the start belief sums to 0.999999; renormalised to one (SARSOP "
                   "stops with 'min_ratio > 1' on such beliefs)");
  CHECK(seen[1].rfind("inline.pomdp: warning: renormalised 1 T row whose sums differed from one by up to 9.99", 0) == 0);
  CHECK(seen[1].find("e-07 (within the tolerance 1e-05)") != std::string::npos);
  // The tolerance is an option.
  cassandra_options strict;
  strict.tolerance = 1e-7;
  CHECK(error_of(head + "T: 0 : 0 0.499999 0.5\nT: 0 : 1 0 1", strict).find("do not sum to one") != std::string::npos);
  cassandra_options keep;
  keep.renormalise = false;
  const auto kept = pomdp_of(head + "T: 0 : 0 0.499999 0.5\nT: 0 : 1 0 1", keep);
  CHECK(t_of(kept.as_mdp(), 0, 0, 0) == 0.499999);
}

TEST_CASE("the start belief of 1d.noisy (sum 0.999999) is renormalised with a warning") {
  const auto f = test::benchmark_file("pomdp/pomdpfiles-jl/1d.noisy.POMDP");
  DTPLAN_SKIP_UNLESS(f, "benchmark files absent");
  const auto r = read_cassandra(*f);
  const auto& m = std::get<sparse_pomdp>(r.model);
  CHECK(m.initial_belief().sum() == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(m.initial_belief()[0] == doctest::Approx(1.0 / 3).epsilon(1e-12));
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("start belief sums to 0.999999") != std::string::npos;
  CHECK(warned);
}

namespace {
struct benchmark_model {
  const char* file;
  unsigned states, actions, observations;
  double discount;
};
// |S|, |A|, |O|, γ from facts/sarsop.md (SARSOP's reference runs).
const benchmark_model benchmark_models[] = {
    {"cassandra/1d.POMDP", 4, 2, 2, 0.75},
    {"cassandra/4x3.95.POMDP", 11, 4, 6, 0.95},
    {"cassandra/bridge-repair.POMDP", 5, 12, 5, 1},
    {"cassandra/cheese.95.POMDP", 11, 4, 7, 0.95},
    {"cassandra/concert.POMDP", 2, 3, 2, 1},
    {"cassandra/ejs1.POMDP", 3, 4, 2, 1},
    {"cassandra/ejs2.POMDP", 2, 2, 2, 1},
    {"cassandra/ejs3.POMDP", 2, 2, 2, 1},
    {"cassandra/manuel-hartman.2013-09-19.POMDP", 2, 2, 2, 1},
    {"cassandra/parr95.95.POMDP", 7, 3, 6, 0.95},
    {"cassandra/shuttle.95.POMDP", 8, 3, 5, 0.95},
    {"cassandra/tiger.95.POMDP", 2, 3, 2, 0.95},
    {"cassandra/tiger.aaai.POMDP", 2, 3, 2, 0.75},
    {"cassandra/uav-search.raissa-bravo.orig.POMDP", 8, 8, 2, 0.95},
    {"pomdpfiles-jl/1d.noisy.POMDP", 4, 2, 2, 0.75},
    {"pomdpfiles-jl/4x4.95.POMDP", 16, 4, 2, 0.95},
    {"pomdpfiles-jl/aloha.10.POMDP", 30, 9, 3, 0.999},
    {"pomdpfiles-jl/aloha.30.POMDP", 90, 29, 3, 0.999},
    {"pomdpfiles-jl/bulkhead.A.POMDP", 10, 6, 6, 1},
    {"pomdpfiles-jl/cheng.D3-1.POMDP", 3, 3, 3, 1},
    {"pomdpfiles-jl/cheng.D3-2.POMDP", 3, 3, 3, 1},
    {"pomdpfiles-jl/cheng.D3-3.POMDP", 3, 3, 3, 1},
    {"pomdpfiles-jl/cheng.D3-4.POMDP", 3, 3, 3, 1},
    {"pomdpfiles-jl/cheng.D3-5.POMDP", 3, 3, 3, 1},
    {"pomdpfiles-jl/cheng.D4-1.POMDP", 4, 4, 4, 1},
    {"pomdpfiles-jl/cheng.D4-2.POMDP", 4, 4, 4, 1},
    {"pomdpfiles-jl/cheng.D4-3.POMDP", 4, 4, 4, 1},
    {"pomdpfiles-jl/cheng.D4-4.POMDP", 4, 4, 4, 1},
    {"pomdpfiles-jl/cheng.D4-5.POMDP", 4, 4, 4, 1},
    {"pomdpfiles-jl/cheng.D5-1.POMDP", 5, 3, 3, 1},
    {"pomdpfiles-jl/cit.POMDP", 284, 4, 28, 0.99},
    {"pomdpfiles-jl/ejs-ft-counter.POMDP", 2, 2, 2, 0.9},
    {"pomdpfiles-jl/fourth.POMDP", 1052, 4, 28, 0.99},
    {"pomdpfiles-jl/iff.POMDP", 104, 4, 22, 0.999},
    {"pomdpfiles-jl/learning.c2.POMDP", 12, 8, 3, 1},
    {"pomdpfiles-jl/learning.c3.POMDP", 24, 12, 3, 1},
    {"pomdpfiles-jl/learning.c4.POMDP", 48, 16, 3, 1},
    {"pomdpfiles-jl/line4-2goals.POMDP", 4, 2, 1, 1},
    {"pomdpfiles-jl/machine.POMDP", 256, 4, 16, 0.999},
    {"pomdpfiles-jl/marking.POMDP", 9, 4, 3, 0.87},
    {"pomdpfiles-jl/mcc-example1.POMDP", 4, 3, 3, 0.75},
    {"pomdpfiles-jl/mcc-example2.POMDP", 4, 3, 3, 0.75},
    {"pomdpfiles-jl/mit.POMDP", 204, 4, 28, 0.99},
    {"pomdpfiles-jl/network.POMDP", 7, 4, 2, 0.95},
    {"pomdpfiles-jl/paint.95.POMDP", 4, 4, 2, 0.95},
    {"pomdpfiles-jl/pentagon.POMDP", 212, 4, 28, 0.99},
    {"pomdpfiles-jl/query.s2.POMDP", 9, 2, 3, 0.99},
    {"pomdpfiles-jl/query.s4.POMDP", 81, 4, 3, 0.99},
    {"pomdpfiles-jl/saci-s100-a10-z31.POMDP", 100, 10, 31, 0.95},
    {"pomdpfiles-jl/saci-s12-a6-z5.95.POMDP", 12, 6, 5, 0.95},
    {"pomdpfiles-jl/sunysb.POMDP", 300, 4, 28, 0.99},
    {"pomdpfiles-jl/tiger-grid.POMDP", 36, 5, 17, 0.95},
    {"pomdpfiles-jl/web-mall.POMDP", 2, 3, 2, 0.95},
    {"rocksample-zmdp/RockSample_4_4.pomdp", 257, 9, 2, 0.95},
    {"rocksample-zmdp/RockSample_5_5.pomdp", 801, 10, 2, 0.95},
    {"rocksample-zmdp/RockSample_7_8.pomdp", 12545, 13, 2, 0.95},
    {"sarsop/Hallway.pomdp", 60, 5, 21, 0.95},
    {"sarsop/TagAvoid.pomdp", 870, 5, 30, 0.95},
    {"sarsop/Tiger.pomdp", 2, 3, 2, 0.95},
};
}  // namespace

TEST_CASE("every valid benchmark .pomdp parses with SARSOP's sizes, checks, and round-trips") {
  DTPLAN_SKIP_UNLESS(test::benchmark_dir(), "benchmark files absent (DTPLAN_BENCHMARK_DATA)");
  int parsed = 0;
  for (const auto& b : benchmark_models) {
    const auto f = test::benchmark_file(std::string("pomdp/") + b.file);
    if (!f) continue;
    const std::string file = b.file;
    CAPTURE(file);
    const sparse_pomdp m = read_pomdp(*f);
    CHECK(m.num_states() == b.states);
    CHECK(m.num_actions() == b.actions);
    CHECK(m.num_observations() == b.observations);
    CHECK(m.discount() == b.discount);
    check_options strict;
    strict.tolerance = 1e-12;  // renormalised rows sum to one
    const auto report = check_model(m, strict);
    CHECK_MESSAGE(report.ok(), report.to_string());
    require_same(m, round_trip(m));
    std::ostringstream x;
    write_pomdpx(m, x);
    // POMDPX has rewards only: a cost model comes back as its (negated) rewards.
    require_same(m, parse_pomdpx(x.str(), "written.pomdpx"), 1e-12, false);
    ++parsed;
  }
  CHECK(parsed == std::size(benchmark_models));
}

TEST_CASE("the invalid benchmark files fail on the line SARSOP names") {
  DTPLAN_SKIP_UNLESS(test::benchmark_dir(), "benchmark files absent (DTPLAN_BENCHMARK_DATA)");
  for (const char* f : {"ejs4.POMDP", "ejs5.POMDP", "ejs6.POMDP", "ejs7.POMDP"}) {
    const auto path = test::benchmark_file(std::string("pomdp/cassandra/") + f);
    REQUIRE(path);
    CHECK_THROWS_WITH_AS((void)read_pomdp(*path),
                         (path->string() + ":3:9: invalid values type: expected 'reward' or 'cost', found 'rewards'; "
                                           "hint: the keyword is singular: write 'values: reward' (SARSOP rejects "
                                           "'rewards' too)").c_str(),
                         error);
  }
  const auto ex = test::benchmark_file("pomdp/pomdpfiles-jl/pomdp-ex.pomdp");
  REQUIRE(ex);
  try {
    (void)read_pomdp(*ex);
    FAIL("pomdp-ex.pomdp parsed");
  } catch (const error& e) {
    CHECK(e.where().line == 11);  // `start: warm very-very-cold`, the first of its errors
    CHECK(e.message() == "more than one state after 'start:'");
  }
}

TEST_CASE("malformed files in tests/data/bad fail with their exact messages") {
  // Each file's first line is "# error: <message>", the message after "<path>:".
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::data_dir() / "bad")) {
    const auto ext = entry.path().extension().string();
    if (ext != ".pomdp" && ext != ".mdp") continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    REQUIRE(first.rfind("# error: ", 0) == 0);
    const std::string expected = entry.path().string() + ":" + first.substr(9);
    CAPTURE(entry.path().filename().string());
    std::string got = "no error";
    try {
      (void)read_cassandra(entry.path());
    } catch (const error& e) {
      got = e.what();
    }
    CHECK(got == expected);
    ++checked;
  }
  CHECK(checked >= 40);
}

TEST_CASE("a file read through its memory map, released as the reader passes, equals the text parsed whole") {
  // Megabytes of statements, so that the reader hands pages back many times (every 256 KiB), and a late error whose
  // message needs the text of a line far behind the start.
  const std::uint32_t n = 2000;
  std::ostringstream text;
  text << "discount: 0.9\nvalues: reward\nstates: " << n << "\nactions: 3\nobservations: 2\n";
  for (int a = 0; a < 3; ++a)
    for (std::uint32_t s = 0; s < n; ++s)
      for (std::uint32_t k = 0; k < 8; ++k)
        text << "T: " << a << " : " << s << " : " << (s * 7 + k * 13 + a) % n << "   0.125   # padding padding\n";
  text << "O: * : * : 0 0.25\nO: * : * : 1 0.75\nR: * : * : * : * 1.5\n";
  const std::string good = text.str();
  REQUIRE(good.size() > std::size_t{2} << 20);
  const auto dir = std::filesystem::temp_directory_path() / "dtplan-mapped-text-test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "large.pomdp";
  std::ofstream(path, std::ios::binary) << good;
  const auto whole = pomdp_of(good);
  auto mapped = read_cassandra(path);
  REQUIRE(mapped.is_pomdp());
  require_same(std::get<sparse_pomdp>(mapped.model), whole);

  std::ofstream(path, std::ios::binary) << good << "T: 0 : 1 : nowhere 1.0\n";
  std::string message = "no error";
  try {
    (void)read_cassandra(path);
  } catch (const error& e) {
    message = e.what();
  }
  const std::string expected_line = ":" + std::to_string(std::count(good.begin(), good.end(), '\n') + 1) + ":";
  CHECK(message.find(path.string() + expected_line) == 0);
  CHECK(message.find("nowhere") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the grid models: slip, walls, an absorbing goal and rewards on entering it") {
  const sparse_mdp m = read_mdp(test::data_dir() / "grid.mdp");
  const sparse_pomdp p = read_pomdp(test::data_dir() / "grid.pomdp");
  REQUIRE(m.num_states() == 9);
  REQUIRE(m.num_actions() == 4);
  require_same(m, p.as_mdp());
  // State c<row><col> has index 3·row + col; actions N S E W.
  constexpr action_index N = 0, S = 1, E = 2;
  CHECK(t_of(m, 0, N, 0) == 1.0);    // into the top wall
  CHECK(t_of(m, 0, S, 3) == 0.8);    // c00 -> c10
  CHECK(t_of(m, 0, S, 0) == doctest::Approx(0.2));
  CHECK(t_of(m, 8, E, 8) == 1.0);    // the goal is absorbing
  CHECK(m.initial_distribution().size() == 1);
  CHECK(m.initial_state() == 0);
  // R(c21, E) = 0.8·1 + 0.2·(−0.04): the reward depends on s′.
  CHECK(m.reward(7, E) == doctest::Approx(0.8 - 0.2 * 0.04).epsilon(1e-15));
  CHECK(m.reward(0, N) == doctest::Approx(-0.04).epsilon(1e-15));
  CHECK(m.reward(8, S) == 0.0);
  CHECK(p.num_observations() == 3);
  CHECK(o_of(p, N, 5, 2) == 0.9);  // c12 is in column 2
  CHECK(check_model(p).ok());
}
