// `dtplan check` end to end: exit status (0 holds / query, 1 violated, 2 bad input, 3 undecided) and the JSON
// summary, on PRISM's dice export and on a model + policy from tests/data/verify.
// Skipped when the dtplan tool has not been built next to the tests.
#include "../cli_support.hpp"
#include "../support.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

namespace {
using dtplan::test::quoted;
using dtplan::test::run;
using dtplan::test::run_result;
using dtplan::test::tool;
}  // namespace

TEST_CASE("dtplan check: PRISM files, exit status and JSON keys") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto dir = dtplan::test::benchmark_file("dtmc/dice");
  DTPLAN_SKIP_UNLESS(dir, "benchmark DTMC dice is absent");
  const std::string files = quoted(*dir / "dice.tra") + " " + quoted(*dir / "dice.lab");
  const run_result q = run("check " + files + " 'P=? [ F \"target\" ]' --precision 1e-10 --json");
  CHECK(q.status == 0);
  const auto j = nlohmann::json::parse(q.out);
  for (const char* key : {"value", "error_bound", "states", "transitions", "time_s"}) CHECK(j.contains(key));
  CHECK(std::abs(j["value"].get<double>() - 1.0 / 6) <= j["error_bound"].get<double>() + 1e-15);
  CHECK(j["states"] == 13);
  CHECK(j["transitions"] == 20);
  CHECK(run("check " + files + " 'P>=0.16 [ F \"target\" ]'").status == 0);
  CHECK(run("check " + files + " 'P<=0.16 [ F \"target\" ]'").status == 1);
  CHECK(run("check " + files + " 'P=? [ F \"target\" '").status == 2);
  CHECK(run("check " + files + " 'P=? [ F \"nope\" ]'").status == 2);
  CHECK(run("check /nonexistent.tra " + quoted(*dir / "dice.lab") + " 'P=? [ F \"target\" ]'").status == 2);
  const run_result r = run("check " + files + " 'R{\"coin_flips\"}=? [ F \"done\" ]' --srew " + quoted(*dir / "dice.srew") +
                           " --trew " + quoted(*dir / "dice.trew") + " --exact --json");
  CHECK(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["value"].get<double>() == doctest::Approx(11.0 / 3).epsilon(1e-14));
}

TEST_CASE("dtplan check --model --policy: the induced chain, deterministic and randomised policies") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto data = dtplan::test::data_dir() / "verify";
  const std::string model = "--model " + quoted(data / "task.mdp");
  const run_result careful = run("check " + model + " --policy " + quoted(data / "careful.csv") + " 'P=? [ F \"collision\" ]' --json");
  CHECK(careful.status == 0);
  CHECK(nlohmann::json::parse(careful.out)["value"].get<double>() == 0.0);
  const run_result mixed = run("check " + model + " --policy " + quoted(data / "mixed.csv") + " 'P=? [ F \"collision\" ]' --json");
  CHECK(nlohmann::json::parse(mixed.out)["value"].get<double>() == doctest::Approx(2.0 / 15).epsilon(1e-12));
  CHECK(run("check " + model + " --policy " + quoted(data / "mixed.csv") + " 'P<=0.1 [ F \"collision\" ]'").status == 1);
  CHECK(run("check " + model + " --policy " + quoted(data / "careful.csv") + " 'P<=0.1 [ F \"collision\" ]'").status == 0);
  const run_result steps = run("check " + model + " --policy " + quoted(data / "mixed.csv") +
                               " 'R=? [ F \"done\" ]' --label done=goal,collision --json");
  CHECK(nlohmann::json::parse(steps.out)["value"].get<double>() == doctest::Approx(2.0).epsilon(1e-12));
  CHECK(run("check " + model + " 'P=? [ F \"collision\" ]'").status == 2);                       // no policy
  CHECK(run("check " + model + " --policy " + quoted(data / "task.mdp") + " 'P=? [ F \"goal\" ]'").status == 2);  // not a policy
}

TEST_CASE("dtplan check: a bound within the error bound is refined, or exits 3 (undecided)") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  // The symmetric walk on 0..3 (0 and 3 absorbing): from 1, P(F "top") = 1/3, solved by interval
  // iteration (1 and 2 form a cycle).
  const auto dir = std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / "verify_undecided";
  std::filesystem::create_directories(dir);
  {
    std::FILE* tra = std::fopen((dir / "walk.tra").c_str(), "w");
    REQUIRE(tra != nullptr);
    std::fputs("4 6\n0 0 1\n1 0 0.5\n1 2 0.5\n2 1 0.5\n2 3 0.5\n3 3 1\n", tra);
    std::fclose(tra);
    std::FILE* lab = std::fopen((dir / "walk.lab").c_str(), "w");
    REQUIRE(lab != nullptr);
    std::fputs("0=\"init\" 1=\"top\"\n1: 0\n3: 1\n", lab);
    std::fclose(lab);
  }
  const std::string files = quoted(dir / "walk.tra") + " " + quoted(dir / "walk.lab");
  // 1/3 − 0.3333333333 = 3.3e-11: undecided at 1e-6, decided by refinement.
  const run_result refined = run("check " + files + " 'P>=0.3333333333 [ F \"top\" ]' --json");
  CHECK(refined.status == 0);
  const auto j = nlohmann::json::parse(refined.out);
  CHECK(j["holds"] == true);
  CHECK(j["undecided"] == false);
  CHECK(j["refined_precision"].get<double>() <= 1e-10);
  CHECK(run("check " + files + " 'P<0.3333333333 [ F \"top\" ]'").status == 1);
  // Refinement turned off: undecided, exit status 3, and the JSON says so.
  const run_result plain = run("check " + files + " 'P>=0.3333333333 [ F \"top\" ]' --min-precision 1e-6 --json");
  CHECK(plain.status == 3);
  const auto k = nlohmann::json::parse(plain.out);
  CHECK(k["undecided"] == true);
  CHECK(k["undecided_states"].get<int>() >= 1);
  const run_result text = run("check " + files + " 'P>=0.3333333333 [ F \"top\" ]' --min-precision 1e-6");
  CHECK(text.status == 3);
  CHECK(text.out.find("undecided") != std::string::npos);
  CHECK(run("check " + files + " 'P>=0.3 [ F \"top\" ]' --min-precision 0").status == 2);
}
