// `dtplan check` end to end: exit status (0 holds / query, 1 violated, 2 bad input) and the JSON
// summary, on PRISM's dice export and on a model + policy from tests/data/verify.
// Skipped when the dtplan tool has not been built next to the tests.
#include "../support.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace {
std::filesystem::path tool() { return std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / ".." / "bin" / "dtplan"; }

struct run_result {
  int status = -1;
  std::string out;
};

run_result run(const std::string& arguments) {
  run_result r;
  const std::string command = tool().string() + " " + arguments + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, got);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
}  // namespace

TEST_CASE("dtplan check: PRISM files, exit status and JSON keys") {
  DTPLAN_SKIP_UNLESS(std::filesystem::exists(tool()), "the dtplan tool is not built");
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
  DTPLAN_SKIP_UNLESS(std::filesystem::exists(tool()), "the dtplan tool is not built");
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
