// `dtplan policy-graph` and `dtplan check-policy` end to end on tiger_outcome (tests/data/policy):
// JSON keys, the closed form 9/298 (see policy_graph.cpp), exit statuses 0/1/2/3, the .dot read
// back as a controller, and the errors of a bad labels file. Skipped when the tool is not built.
#include "../cli_support.hpp"
#include "../support.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/state_labels.hpp>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {
using dtplan::test::quoted;
using dtplan::test::run;
using dtplan::test::run_result;
using dtplan::test::tool;

const double eaten_exact = 9.0 / 298.0;

std::filesystem::path scratch_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("dtplan-policy-cli-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}
std::string data(const std::string& name) { return quoted(dtplan::test::data_dir() / "policy" / name); }
}  // namespace

TEST_CASE("dtplan policy-graph: JSON keys, the .dot file, the depth limit") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto dir = scratch_dir();
  const auto dot = dir / "graph.dot";
  const std::string args = "policy-graph " + data("tiger_outcome.pomdp") + " " + data("thresholds.policy");
  const run_result a = run(args + " --dot " + quoted(dot) + " --json");
  REQUIRE(a.status == 0);
  const auto j = nlohmann::json::parse(a.out);
  for (const char* key : {"nodes", "edges", "depth", "merged"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j["nodes"] == 6);
  CHECK(j["edges"] == 12);
  CHECK(j["depth"] == 3);
  CHECK(j["merged"] == 7);
  CHECK(j["complete"] == true);
  std::ifstream in(dot);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("digraph \"policy_graph\"") != std::string::npos);
  CHECK(text.find("open-right") != std::string::npos);  // action names in the labels

  const run_result d = run(args + " --depth 1 --json");
  REQUIRE(d.status == 0);
  const auto k = nlohmann::json::parse(d.out);
  CHECK(k["nodes"] == 3);
  CHECK(k["open_nodes"] == 2);
  CHECK(k["depth"] == 1);

  CHECK(run(args + " --tolerance -1").status == 2);
  CHECK(run("policy-graph " + data("tiger_outcome.pomdp") + " /nonexistent.policy").status == 2);
  CHECK(run("policy-graph " + quoted(dtplan::test::data_dir() / "tiger.pomdp") + " " + data("thresholds.policy")).status == 2);

  SUBCASE("the .dot read back as a controller by check-policy: the same value") {
    const run_result c = run("check-policy " + data("tiger_outcome.pomdp") + " " + quoted(dot) +
                             " 'P=? [ F \"eaten\" ]' --json");
    REQUIRE(c.status == 0);
    const auto jc = nlohmann::json::parse(c.out);
    CHECK(jc["lower"].get<double>() == doctest::Approx(eaten_exact).epsilon(1e-8));
    CHECK(jc["upper"].get<double>() == doctest::Approx(eaten_exact).epsilon(1e-8));
    // Cut at depth 1, the controller's open nodes give bounds that bracket the value.
    const auto cut = dir / "cut.dot";
    REQUIRE(run(args + " --depth 1 --dot " + quoted(cut)).status == 0);
    const run_result b = run("check-policy " + data("tiger_outcome.pomdp") + " " + quoted(cut) +
                             " 'P=? [ F \"eaten\" ]' --json");
    REQUIRE(b.status == 0);
    const auto jb = nlohmann::json::parse(b.out);
    CHECK(jb["lower"].get<double>() == 0.0);
    CHECK(jb["upper"].get<double>() == doctest::Approx(1.0));
    CHECK(jb["frontier_beliefs"] == 2);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("dtplan check-policy: bounds at 9/298, budget, exit statuses, labels-file errors") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const std::string base = "check-policy " + data("tiger_outcome.pomdp") + " " + data("thresholds.policy") + " ";
  const std::string labels = " --labels " + data("tiger_outcome.labels");

  const run_result a = run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --json");
  REQUIRE(a.status == 0);
  const auto j = nlohmann::json::parse(a.out);
  for (const char* key : {"lower", "upper", "explored_beliefs", "product_states", "time_s"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j["lower"].get<double>() <= eaten_exact);
  CHECK(j["upper"].get<double>() >= eaten_exact);
  CHECK(j["upper"].get<double>() - j["lower"].get<double>() <= 1e-8);
  CHECK(j["complete"] == true);
  CHECK(j["explored_beliefs"].get<int>() >= 6);

  // A state's name is a label without a labels file.
  const auto by_name = nlohmann::json::parse(run(base + "'P=? [ F \"eaten\" ]' --json").out);
  CHECK(by_name["lower"].get<double>() == doctest::Approx(j["lower"].get<double>()));

  const auto one = nlohmann::json::parse(run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --budget 1 --json").out);
  CHECK(one["explored_beliefs"] == 1);
  CHECK(one["lower"].get<double>() == 0.0);
  CHECK(one["upper"].get<double>() == 1.0);

  CHECK(run(base + "'P<=0.05 [ F \"unsafe\" ]'" + labels).status == 0);
  CHECK(run(base + "'P<=0.02 [ F \"unsafe\" ]'" + labels).status == 1);
  CHECK(run(base + "'P<=0.05 [ F \"unsafe\" ]'" + labels + " --budget 1").status == 3);
  const auto undecided = nlohmann::json::parse(run(base + "'P<=0.05 [ F \"unsafe\" ]'" + labels + " --budget 1 --json").out);
  CHECK(undecided["undecided"] == true);

  // Bad input: exit 2, and the labels file's error names file, line, column, what was expected and found.
  CHECK(run(base + "'P=? [ F \"lion\" ]'").status == 2);
  CHECK(run(base + "'R=? [ F \"eaten\" ]'").status == 2);
  CHECK(run(base + "'P=? [ F '").status == 2);
  CHECK(run(base + "'P=? [ F \"eaten\" ]' --budget 0").status == 2);
  CHECK(run(base + "'P=? [ F \"eaten\" ]' --labels /nonexistent.labels").status == 2);
  const auto dir = scratch_dir();
  const auto bad = dir / "bad.labels";
  {
    std::ofstream out(bad);
    out << "# labels\nunsafe: eaten\ngoal: won lion\n";
  }
  CHECK(run(base + "'P=? [ F \"unsafe\" ]' --labels " + quoted(bad)).status == 2);
  const std::string message =
      dtplan::test::shell_output(tool().string() + " " + base + "'P=? [ F \"unsafe\" ]' --labels " + quoted(bad));
  CAPTURE(message);
  CHECK(message.find(bad.string() + ":3:11") != std::string::npos);
  CHECK(message.find("expected a state name") != std::string::npos);
  CHECK(message.find("found \"lion\"") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("dtplan check-policy: expected-reward bounds, infinite ends as null, the memory cap, the order") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  // tiger_cost.pomdp: R=? [ F "unsafe" | "goal" ] = 400/149 under the threshold policy (policy_rewards.cpp).
  const std::string base = "check-policy " + data("tiger_cost.pomdp") + " " + data("thresholds.policy") + " ";
  const std::string labels = " --labels " + data("tiger_outcome.labels");
  const auto all = nlohmann::json::parse(run(base + "'R=? [ F \"unsafe\" | \"goal\" ]'" + labels + " --json").out);
  CHECK(all["lower"].get<double>() == doctest::Approx(400.0 / 149.0).epsilon(1e-7));
  CHECK(all["upper"].get<double>() == doctest::Approx(400.0 / 149.0).epsilon(1e-7));
  CHECK(all["stop"] == "complete");
  const auto one = nlohmann::json::parse(run(base + "'R=? [ F \"unsafe\" | \"goal\" ]'" + labels + " --budget 1 --json").out);
  CHECK(one["lower"].get<double>() == doctest::Approx(1.0));
  CHECK(one["upper"].is_null());
  CHECK(one["upper_infinite"] == true);
  CHECK_FALSE(one.contains("lower_infinite"));
  CHECK(one["stop"] == "budget");
  CHECK(run(base + "'R<=3 [ F \"unsafe\" | \"goal\" ]'" + labels).status == 0);
  CHECK(run(base + "'R<=2.5 [ F \"unsafe\" | \"goal\" ]'" + labels).status == 1);
  CHECK(run(base + "'R<=3 [ F \"unsafe\" | \"goal\" ]'" + labels + " --budget 1").status == 3);
  CHECK(run(base + "'R=? [ C<=3 ]' --json").status == 0);

  // The memory cap: a cap below one belief still expands b0 and says why it stopped.
  const auto capped = nlohmann::json::parse(run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --max-memory 1 --json").out);
  CHECK(capped["stop"] == "memory");
  CHECK(capped["explored_beliefs"] == 1);
  CHECK(capped["lower"].get<double>() <= eaten_exact);
  CHECK(capped["upper"].get<double>() >= eaten_exact);
  CHECK(nlohmann::json::parse(run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --max-memory 1G --json").out)["stop"] ==
        "complete");
  const auto breadth = nlohmann::json::parse(run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --order breadth --json").out);
  CHECK(breadth["order"] == "breadth_first");
  CHECK(breadth["lower"].get<double>() == doctest::Approx(eaten_exact).epsilon(1e-8));
  // Bad input: exit 2 with a message.
  CHECK(run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --max-memory 12X").status == 2);
  CHECK(run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --max-memory -5").status == 2);
  CHECK(run(base + "'P=? [ F \"unsafe\" ]'" + labels + " --order sideways").status == 2);
  // Negative rewards and R [ F ]: refused, with the reason.
  const std::string negative = "check-policy " + data("tiger_outcome.pomdp") + " " + data("thresholds.policy") +
                               " 'R=? [ F \"unsafe\" ]'" + labels;
  CHECK(run(negative).status == 2);
  CHECK(dtplan::test::shell_output(tool().string() + " " + negative).find("non-negative") != std::string::npos);
}

TEST_CASE("dtplan generate writes the catch task's labels beside the model, and check-policy reads them") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(tool()), "the dtplan tool is not built");
  const auto configs = dtplan::test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs";
  const auto dir = scratch_dir();
  for (const std::string name : {"fig6_pomdp_static", "fig6_pomdp_static_arm"}) {
    CAPTURE(name);
    const bool arm = name.ends_with("_arm");
    const auto config = configs / (name + ".json");
    const auto model = dir / (name + ".pomdp");
    REQUIRE(run("generate " + quoted(config) + " " + quoted(model)).status == 0);
    const auto labels_file = dir / (name + ".labels");
    REQUIRE(std::filesystem::exists(labels_file));
    const dtplan::sparse_pomdp m = dtplan::read_pomdp(model);
    const auto labels = dtplan::read_state_labels(labels_file, m.num_states(), m.metadata().state_names);
    REQUIRE(labels.size() == 3);
    CHECK(labels[0].first == "unsafe");
    CHECK(labels[1].first == "goal");
    CHECK(labels[2].first == "end");
    // The paper's static experiment has no arm, so nothing is unsafe; with the arm some cells are.
    CHECK(labels[0].second.none() == !arm);
    CHECK(labels[1].second.count() >= 1);
    // The collision and catch states are absorbing in the written model, under every action.
    for (std::size_t k = 0; k < 2; ++k)
      labels[k].second.for_each([&](std::size_t s) {
        for (dtplan::action_index a = 0; a < m.num_actions(); ++a) {
          const auto row = m.transition(static_cast<dtplan::state_index>(s), a);
          CHECK(row.size() == 1);
          CHECK(row.index(0) == s);
        }
        // A catch state's name has the grasp bit set.
        if (k == 1) CHECK(m.metadata().state_names[s].find("_g1_") != std::string::npos);
      });
    // The task's policy (dtplan catch), checked with the written labels: the bounds close at the
    // default budget and bracket the exact value of its policy graph as a controller.
    REQUIRE(run("catch " + quoted(config) + " --out " + quoted(dir / name) + " --model-files none").status == 0);
    const auto policy = dir / name / (name + ".policy");
    const std::string args = quoted(model) + " " + quoted(policy) + " 'P=? [ F \"unsafe\" ]' --labels " +
                             quoted(labels_file) + " --json";
    const auto bounds = nlohmann::json::parse(run("check-policy " + args).out);
    const auto dot = dir / (name + ".dot");
    REQUIRE(run("policy-graph " + quoted(model) + " " + quoted(policy) + " --dot " + quoted(dot)).status == 0);
    const auto exact = nlohmann::json::parse(
        run("check-policy " + quoted(model) + " " + quoted(dot) + " 'P=? [ F \"unsafe\" ]' --labels " +
            quoted(labels_file) + " --json")
            .out);
    CHECK(exact["complete"] == true);
    const double lower = bounds["lower"].get<double>(), upper = bounds["upper"].get<double>();
    CHECK(upper - lower <= 1e-6);
    CHECK(lower <= exact["upper"].get<double>() + 1e-9);
    CHECK(upper >= exact["lower"].get<double>() - 1e-9);
    if (arm) CHECK(lower > 0.0);
    else CHECK(upper == 0.0);
  }
  std::filesystem::remove_all(dir);
}
