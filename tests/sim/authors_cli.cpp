// `dtplan catch` on the authors' protocol end to end: the JSON keys others rely on, the module
// NAME.authors.pm, and (when PRISM and a Java runtime are at hand) PRISM's own reading of it.
#include "../cli_support.hpp"
#include "../support.hpp"

#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace fs = std::filesystem;
using dtplan::test::quoted;

namespace {

fs::path config_dir() { return dtplan::test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs"; }

}  // namespace

TEST_CASE("dtplan catch on the authors' protocol: its keys, its module, and PRISM's reading of the module") {
  DTPLAN_SKIP_UNLESS_BUILT(fs::exists(dtplan::test::tool()), "the dtplan tool is not built");
  const fs::path out = fs::temp_directory_path() / "dtplan_authors_cli";
  fs::remove_all(out);
  const auto r = dtplan::test::run("catch " + quoted(config_dir() / "authors_arm_s2.json") + " --out " + quoted(out) +
                                   " --model-files none --json");
  // exit 1: the planned policy's P(collision) is above the default epsilon 0.05, and nothing repairs it here
  CHECK(r.status == 1);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["protocol"] == "authors");
  CHECK(j["states"] == 10'584);
  CHECK(j["actions"] == 16);
  CHECK(j["steps_to_catch_median"].is_number());
  CHECK(j["dtmc_states"].get<std::size_t>() > 0);
  CHECK(j["dtmc_transitions"].get<std::size_t>() >= j["dtmc_states"].get<std::size_t>());
  const double p = j["p_collision"].get<double>();
  CHECK(p > 0.0);
  CHECK(p < 1.0);
  REQUIRE(j["p_collision_by_steps"].size() == 1000);
  CHECK(j["p_collision_by_steps"].back().get<double>() == doctest::Approx(p).epsilon(1e-6));
  CHECK(j["check"]["sigma"] == 2.0);
  REQUIRE(j["authors_chains"].size() == 8);
  for (const auto& c : j["authors_chains"])
    if (c["mu"] == 0.0 && c["sigma"] == 2.0) {
      CHECK(c["states"] == j["dtmc_states"]);
      CHECK(c["p_collision"].get<double>() == doctest::Approx(p).epsilon(1e-12));
    }
  const fs::path module = out / "authors_arm_s2.authors.pm";
  REQUIRE(fs::exists(module));

  // PRISM's own parser and explicit engine on the module: the same counts and P(F f) within PRISM's error.
  DTPLAN_SKIP_UNLESS_BUILT(dtplan::test::prism_available(), "PRISM (../shared/anchors/prism) or a Java runtime is absent");
  const fs::path prism = dtplan::test::anchors_dir() / "prism" / "bin" / "prism";
  const std::string text =
      dtplan::test::shell_output(quoted(prism) + " " + quoted(module) + " -ex -pf 'P=? [ F \"unsafe\" ]'");
  std::smatch m;
  REQUIRE_MESSAGE(std::regex_search(text, m, std::regex(R"(States:\s+(\d+) \(1 initial\))")), text);
  CHECK(std::stoul(m[1].str()) == j["dtmc_states"].get<std::size_t>());
  REQUIRE(std::regex_search(text, m, std::regex(R"(Transitions:\s+(\d+))")));
  CHECK(std::stoul(m[1].str()) == j["dtmc_transitions"].get<std::size_t>());
  REQUIRE(std::regex_search(text, m, std::regex(R"(Result: ([0-9.eE+-]+))")));
  CHECK(std::stod(m[1].str()) == doctest::Approx(p).epsilon(1e-4));
  fs::remove_all(out);
}
