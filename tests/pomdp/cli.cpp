// `dtplan solve` and `dtplan simulate` on POMDPs end to end: exit status, JSON keys, a .pomdpx
// input giving the bounds of the equivalent .pomdp, and a written .policy simulated against its
// lower bound. Skipped when the dtplan tool has not been built next to the tests.
#include "../cli_support.hpp"
#include "../support.hpp"
#include "problems.hpp"

#include <dtplan/io/read_model.hpp>
#include <dtplan/solver/sarsop.hpp>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <variant>

namespace {
using dtplan::test::quoted;
using dtplan::test::run;
using dtplan::test::run_result;
using dtplan::test::tool;

std::filesystem::path scratch_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("dtplan-pomdp-cli-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}
}  // namespace

TEST_CASE("dtplan solve on a POMDP: JSON keys, .pomdpx input, exit statuses") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto dir = scratch_dir();
  const auto tiger = dtplan::test::data_dir() / "tiger.pomdp";
  const auto pomdpx = dir / "tiger.pomdpx";
  REQUIRE(run("convert " + quoted(tiger) + " " + quoted(pomdpx)).status == 0);

  const run_result a = run("solve " + quoted(tiger) + " --json");
  REQUIRE(a.status == 0);
  const auto j = nlohmann::json::parse(a.out);
  for (const char* key : {"status", "lower", "upper", "time_s", "alpha_vectors", "backups", "gap"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j["status"] == "gap_reached");
  CHECK(j["lower"].get<double>() <= j["upper"].get<double>());
  CHECK(j["upper"].get<double>() - j["lower"].get<double>() <= 1e-3);
  CHECK(j["alpha_vectors"].get<int>() >= 1);
  CHECK(j["backups"].get<int>() >= 1);
  // The library's solve of the same file (independent of the CLI's JSON path).
  auto m = dtplan::read_model(tiger);
  const auto r = dtplan::solve(dtplan::sarsop{}, std::get<dtplan::sparse_pomdp>(m));
  CHECK(j["lower"].get<double>() == doctest::Approx(r.lower).epsilon(1e-12));
  CHECK(j["upper"].get<double>() == doctest::Approx(r.upper).epsilon(1e-12));

  // The same model as POMDPX: the same bounds.
  const run_result b = run("solve " + quoted(pomdpx) + " --json");
  REQUIRE(b.status == 0);
  const auto k = nlohmann::json::parse(b.out);
  CHECK(k["states"] == j["states"]);
  CHECK(k["lower"].get<double>() == doctest::Approx(j["lower"].get<double>()).epsilon(1e-9));
  CHECK(k["upper"].get<double>() == doctest::Approx(j["upper"].get<double>()).epsilon(1e-9));

  for (const char* alg : {"pbvi", "qmdp", "fib"}) {
    CAPTURE(alg);
    const run_result q = run("solve " + quoted(tiger) + " --algorithm " + alg + " --json");
    CHECK(q.status == 0);
    const auto jq = nlohmann::json::parse(q.out);
    CHECK(jq["lower"].get<double>() <= r.upper + 1e-9);
    CHECK(jq["upper"].get<double>() >= r.lower - 1e-9);
  }
  CHECK(run("solve " + quoted(tiger) + " --algorithm nope").status == 2);
  CHECK(run("solve " + quoted(tiger) + " --precision -1").status == 2);
  CHECK(run("solve /nonexistent.pomdp").status == 2);
  // Undiscounted tiger has no absorbing goal: refused (exit 2), never an abort.
  CHECK(run("solve " + quoted(tiger) + " --discount 1").status == 2);
  // ... but with a horizon it is solved: the 3-step value, by exhaustive belief-space VI.
  {
    const auto& tm = std::get<dtplan::sparse_pomdp>(m);
    const auto undiscounted = dtplan::test::tiger(1.0);
    REQUIRE(undiscounted.num_states() == tm.num_states());
    for (dtplan::state_index s = 0; s < 2; ++s)
      for (dtplan::action_index a = 0; a < 3; ++a) REQUIRE(undiscounted.reward(s, a) == tm.reward(s, a));
    dtplan::test::exhaustive_solver exact(undiscounted);
    const double v3 = exact.value(dtplan::test::dense(dtplan::initial_belief(undiscounted), 2), 3);
    for (const char* alg : {"sarsop", "pbvi"}) {
      CAPTURE(alg);
      const run_result h = run("solve " + quoted(tiger) + " --discount 1 --horizon 3 --precision 1e-7 --algorithm " +
                               alg + " --json");
      REQUIRE(h.status == 0);
      const auto jh = nlohmann::json::parse(h.out);
      CHECK(jh["horizon"] == 3);
      CHECK(jh["lower"].get<double>() <= v3 + 1e-9);
      CHECK(jh["upper"].get<double>() >= v3 - 1e-9);
      CHECK(jh["lower"].get<double>() == doctest::Approx(v3).epsilon(1e-6));
    }
    CHECK(run("solve " + quoted(tiger) + " --horizon 0").status == 2);
    CHECK(run("solve " + quoted(tiger) + " --horizon 3 --algorithm qmdp").status == 2);
    CHECK(run("solve " + quoted(tiger) + " --horizon 3 --mdp").status == 2);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("dtplan simulate: a written policy earns about its lower bound") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto dir = scratch_dir();
  const auto tiger = dtplan::test::data_dir() / "tiger.pomdp";
  const auto policy = dir / "tiger.policy";
  const run_result s = run("solve " + quoted(tiger) + " --policy " + quoted(policy) + " --json");
  REQUIRE(s.status == 0);
  const double lower = nlohmann::json::parse(s.out)["lower"].get<double>();
  const run_result sim =
      run("simulate " + quoted(tiger) + " " + quoted(policy) + " --episodes 2000 --horizon 400 --seed 11 --json");
  REQUIRE(sim.status == 0);
  const auto j = nlohmann::json::parse(sim.out);
  for (const char* key : {"mean", "episodes", "horizon", "seed"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j["episodes"] == 2000);
  const double mean = j["mean"].get<double>(), half = j["half_width"].get<double>();
  CHECK(j["low"].get<double>() == doctest::Approx(mean - half));
  // 400 steps: the discounted tail beyond them is below 0.95^400·100/0.05 < 3e-6.
  CHECK(std::abs(mean - lower) <= half + 3e-6);
  // Same seed, same result.
  CHECK(run("simulate " + quoted(tiger) + " " + quoted(policy) + " --episodes 2000 --horizon 400 --seed 11 --json").out == sim.out);
  CHECK(run("simulate " + quoted(tiger) + " /nonexistent.policy").status == 2);
  std::filesystem::remove_all(dir);
}

TEST_CASE("dtplan on a factored POMDPX: info's factored sizes, convert keeps it factored, solve writes a MOMDP policy") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto rs = dtplan::test::benchmark_file("pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx");
  DTPLAN_SKIP_UNLESS(rs, "pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx not found");
  const auto dir = scratch_dir();
  // info: SARSOP's |O| = 2 beside the flat 100 (the observation variable times the 50 robot positions).
  const auto info = run("info " + quoted(*rs) + " --json");
  REQUIRE(info.status == 0);
  const auto j = nlohmann::json::parse(info.out);
  CHECK(j["observations"] == 100);
  CHECK(j["factored"]["observations"] == 2);
  CHECK(j["factored"]["observed_states"] == 50);
  CHECK(j["factored"]["hidden_states"] == 256);
  CHECK(j["factored"]["state_variables"].size() == 9);
  const auto quick = run("info " + quoted(*rs) + " --json --factored-only");
  REQUIRE(quick.status == 0);
  CHECK(nlohmann::json::parse(quick.out)["factored"]["states"] == 12800);
  CHECK(run("info " + quoted(dtplan::test::data_dir() / "tiger.pomdp") + " --factored-only").status == 2);
  // convert: the document written back, about the file's size (flattened it would be ~58 MB).
  const auto copy = dir / "rs78.pomdpx";
  REQUIRE(run("convert " + quoted(*rs) + " " + quoted(copy)).status == 0);
  CHECK(std::filesystem::file_size(copy) <= 2 * std::filesystem::file_size(*rs));
  // solve: vectors per robot position, the policy in APPL's MOMDP form (256 hidden values, 50 obsValues).
  const auto policy = dir / "rs78.policy";
  const auto solved = run("solve " + quoted(copy) + " --timeout 3 --json --policy " + quoted(policy));
  REQUIRE(solved.status == 0);
  const auto s = nlohmann::json::parse(solved.out);
  CHECK(s["slices"] == 50);
  const std::string text = dtplan::test::shell_output("head -c 400 " + quoted(policy));
  CHECK(text.find("vectorLength=\"256\" numObsValue=\"50\"") != std::string::npos);
  // simulate reads it back through the file's slices; the policy earns about its lower bound or more.
  const auto sim = run("simulate " + quoted(copy) + " " + quoted(policy) + " --episodes 300 --horizon 100 --json");
  REQUIRE(sim.status == 0);
  const auto r = nlohmann::json::parse(sim.out);
  const double lower = s["lower"], high = r["high"];
  const double tail = 10.0 * std::pow(0.95, 100) / 0.05;  // the discounted reward beyond 100 steps
  CHECK(high >= lower - tail);
  // So does one step of lookahead on its vectors (pomdpsim's rule): every vector the best one at an
  // expanded belief was backed up from is kept, so Γ is uniformly improvable where it was built.
  // (When prunes dropped them, the lookahead earned about 19.3 against L ≈ 21.3 at 3 s.)
  const auto look = run("simulate " + quoted(copy) + " " + quoted(policy) +
                        " --episodes 500 --horizon 100 --action-rule lookahead --json");
  REQUIRE(look.status == 0);
  const auto lj = nlohmann::json::parse(look.out);
  CHECK(lj["action_rule"] == "lookahead");
  CHECK(lj["high"].get<double>() >= lower - tail);
  CHECK(run("simulate " + quoted(copy) + " " + quoted(policy) + " --action-rule greedy").status == 2);
  // policy-graph takes the MOMDP policy onto the flat model too.
  const auto graph = run("policy-graph " + quoted(copy) + " " + quoted(policy) + " --depth 2 --json");
  REQUIRE(graph.status == 0);
  CHECK(nlohmann::json::parse(graph.out)["nodes"] >= 1);
}

TEST_CASE("SARSOP reads what dtplan writes of a factored POMDPX: the document (pomdpsol) and the MOMDP policy (pomdpsim)") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto pomdpsol = dtplan::test::anchors_dir() / "sarsop" / "bin" / "pomdpsol";
  const auto pomdpsim = dtplan::test::anchors_dir() / "sarsop" / "bin" / "pomdpsim";
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(pomdpsol) && std::filesystem::exists(pomdpsim),
                           "SARSOP's pomdpsol and pomdpsim (../shared/anchors/sarsop) are absent");
  const auto rs = dtplan::test::benchmark_file("pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx");
  DTPLAN_SKIP_UNLESS(rs, "pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx not found");
  const auto dir = scratch_dir();
  const auto copy = dir / "rs78-peer.pomdpx";
  REQUIRE(run("convert " + quoted(*rs) + " " + quoted(copy)).status == 0);
  // pomdpsol loads the written document and solves it: its bounds bracket the same V*(b0) as dtplan's.
  const std::string sol = dtplan::test::shell_output(quoted(pomdpsol) + " " + quoted(copy) + " --timeout 3 -o " +
                                                     quoted(dir / "rs78-sarsop.policy"));
  REQUIRE(sol.find("Writing out policy") != std::string::npos);
  const auto policy = dir / "rs78-peer.policy";
  const auto solved = run("solve " + quoted(copy) + " --timeout 3 --json --policy " + quoted(policy));
  REQUIRE(solved.status == 0);
  const double lower = nlohmann::json::parse(solved.out)["lower"];
  // pomdpsim reads dtplan's MOMDP policy beside the written file; the policy earns about its lower bound.
  const std::string out = dtplan::test::shell_output(quoted(pomdpsim) + " " + quoted(copy) + " --policy-file " +
                                                     quoted(policy) + " --simLen 100 --simNum 500 --srand 1");
  MESSAGE(out.substr(out.size() > 400 ? out.size() - 400 : 0));
  // The last table row: "500   MEAN   (LOW, HIGH)", pomdpsim's 95 % interval.
  const auto at = out.rfind("500 ");
  REQUIRE(at != std::string::npos);
  const auto open = out.find('(', at), comma = out.find(',', open);
  REQUIRE(comma != std::string::npos);
  const double mean = std::stod(out.substr(at + 4)), high = std::stod(out.substr(comma + 1));
  CAPTURE(mean);
  CHECK(high >= lower - 10.0 * std::pow(0.95, 100) / 0.05);
}
