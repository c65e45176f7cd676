// The catch task written factored (problems/catch_factored.hpp) is the same model: dtplan's POMDPX
// reader flattens the file back to the task's materialised tables (transitions, rewards, start,
// observations), on small grids written here from the shipped configurations; and SARSOP's
// pomdpsol (../shared/anchors, skipped when absent) loads the file and brackets the value dtplan
// computes at the start.
#include "../cli_support.hpp"
#include "../support.hpp"

#include <dtplan/io/factored_pomdpx.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_factored.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

using namespace dtplan;

namespace {

namespace fs = std::filesystem;

fs::path config_dir() { return test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs"; }
fs::path scratch() {
  const fs::path d = fs::path(DTPLAN_TEST_BINARY_DIR) / "task_factored_pomdpx";
  fs::create_directories(d);
  return d;
}

/// A shipped configuration shrunk to a small grid (the same components and rewards).
task_config tiny(const std::string& name) {
  std::ifstream in(config_dir() / (name + ".json"));
  REQUIRE(in);
  nlohmann::json j = nlohmann::json::parse(in);
  j["name"] = "tiny_" + name;
  if (j["model"] == "pomdp") {  // static ball at (0, 0.53, 0.35): grasp target (0, 0.56, 0.35)
    j["workspace"]["min"] = {-0.02, 0.57, 0.33};
    j["workspace"]["max"] = {0.02, 0.59, 0.37};
    j["start"]["hand"] = {0.02, 0.59, 0.33};
  } else {  // the ball from x = -0.04 in 4 samples of 2 cm past the hand's cells
    j["workspace"]["min"] = {-0.03, 0.57, 0.31};
    j["workspace"]["max"] = {0.03, 0.59, 0.37};
    j["trajectory"]["start"] = {-0.04, 0.53, 0.35};
    j["trajectory"]["samples"] = 4;
    j["start"]["hand"] = {0.03, 0.59, 0.37};
    j["start"].erase("state");
  }
  return parse_task_config(j.dump(), name + " (shrunk)");
}

/// The flat index the POMDPX reader gives a task state: the state variables' values, first slowest.
template <class M>
std::uint32_t flat_index(const factored_pomdpx& d, const M& m, state_index s) {
  const auto q = m.decode(s);
  const auto digits = m.params().workspace.cell_of(q.cell);
  std::size_t x = 0;
  for (const auto& v : d.states) {
    std::size_t value = 0;
    if (v.name == "hand_x") value = digits[0];
    else if (v.name == "hand_y") value = digits[1];
    else if (v.name == "hand_z") value = digits[2];
    else if (v.name == "hand") value = q.cell;
    else if (v.name == "grasp") value = q.grasp ? 1 : 0;
    else if (v.name == "ball") value = q.sample;
    else REQUIRE(v.name == "hidden");
    x = x * v.values.size() + value;
  }
  return static_cast<std::uint32_t>(x);
}

template <class D>
std::map<std::uint32_t, real> as_map(const D& d) {
  std::map<std::uint32_t, real> out;
  for (auto [i, p] : d)
    if (p != 0.0) out[static_cast<std::uint32_t>(i)] += p;
  return out;
}

std::size_t entries(const factored_pomdpx& d) {
  std::size_t n = 0;
  for (const auto* g : {&d.initial, &d.transitions, &d.observation_tables, &d.rewards})
    for (const auto& t : *g) n += t.entries.size();
  return n;
}

/// Every row of the materialised task against the flat model read back from the factored file.
template <class Task>
void check_round_trip(const Task& task, const factored_pomdpx& doc) {
  const auto& m = catch_factored_detail::model_of(task);
  std::ostringstream text;
  write_pomdpx(doc, text);
  const sparse_pomdp flat = parse_pomdpx(text.str(), "factored");
  const auto tables = materialise(task);
  CHECK(flat.num_actions() == tables.num_actions());
  CHECK(flat.discount() == tables.discount());
  std::size_t product = 1;
  for (const auto& v : doc.states) product *= v.values.size();
  CHECK(flat.num_states() == product);
  CHECK(product >= tables.num_states());
  const auto f = [&](state_index s) { return flat_index(doc, m, s); };
  for (state_index s = 0; s < tables.num_states(); ++s)
    for (action_index a = 0; a < tables.num_actions(); ++a) {
      std::map<std::uint32_t, real> want;
      for (auto [t, p] : tables.transition(s, a)) want[f(t)] += p;
      const auto got = as_map(flat.transition(f(s), a));
      REQUIRE(got.size() == want.size());
      for (const auto& [t, p] : want) {
        REQUIRE(got.count(t) == 1);
        CHECK(got.at(t) == doctest::Approx(p).epsilon(1e-12));
      }
      CHECK(flat.reward(f(s), a) == doctest::Approx(tables.reward(s, a)).epsilon(1e-12));
    }
  std::map<std::uint32_t, real> start;
  for (auto [s, p] : tables.initial_distribution()) start[f(s)] += p;
  const auto got = as_map(flat.initial_distribution());
  REQUIRE(got.size() == start.size());
  for (const auto& [s, p] : start) CHECK(got.at(s) == doctest::Approx(p).epsilon(1e-12));
  if constexpr (Pomdp<Task>) {
    // The flat observation: the observation variables' values, then the observed state variables'.
    const std::size_t samples = m.num_samples();
    for (action_index a = 0; a < tables.num_actions(); ++a)
      for (state_index s = 0; s < tables.num_states(); ++s) {
        std::map<std::uint32_t, real> want;
        for (auto [o, p] : tables.observation(a, s)) {
          const auto q = m.decode(o);
          want[static_cast<std::uint32_t>((q.cell * 2 + (q.grasp ? 1 : 0)) * samples + q.sample)] += p;
        }
        const auto seen = as_map(flat.observation(a, f(s)));
        REQUIRE(seen.size() == want.size());
        for (const auto& [o, p] : want) CHECK(seen.at(o) == doctest::Approx(p).epsilon(1e-12));
      }
  }
}

struct bounds {
  double lower = NAN, upper = NAN, load_s = NAN;
};

/// pomdpsol's bounds at b0 from its last progress line, and its loading time.
bounds run_pomdpsol(const fs::path& model) {
  const fs::path sol = test::anchors_dir() / "sarsop" / "bin" / "pomdpsol";
  const std::string out = test::shell_output(test::quoted(sol) + " " + test::quoted(model) + " --timeout 60 -o " +
                                             test::quoted(fs::path(model).replace_extension(".policy")));
  INFO(out);
  bounds b;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("loading time") != std::string::npos) b.load_s = std::stod(line.substr(line.find(':') + 1));
    std::istringstream row(line);
    double time = 0, lower = 0, upper = 0;
    long trials = 0, backups = 0;
    if (line.size() > 1 && line[0] == ' ' && std::isdigit(static_cast<unsigned char>(line[1])) &&
        (row >> time >> trials >> backups >> lower >> upper))
      b.lower = lower, b.upper = upper;
  }
  return b;
}

}  // namespace

TEST_CASE("catch_factored: the factored POMDPX reads back to the task's materialised model") {
  SUBCASE("dtplan's MDP: noisy ball, human arm") {
    with_task(tiny("fig6_arm_s2"), [](const auto& task) {
      const auto doc = catch_factored_pomdpx(task);
      CHECK(doc.states.size() == 6);  // hand x, y, z, grasp, ball, the hidden constant
      CHECK(doc.states[0].name == "hand_x");
      for (std::size_t i = 0; i < 5; ++i) CHECK(doc.states[i].observed);
      CHECK(!doc.states[5].observed);
      check_round_trip(task, doc);
    });
  }
  SUBCASE("the authors' protocol: static ball, state rewards kept in absorbing states") {
    with_task(tiny("authors_arm_s1"), [](const auto& task) { check_round_trip(task, catch_factored_pomdpx(task)); });
  }
  SUBCASE("the static-ball POMDP: graspable states only, the hand sensed with Gaussian error") {
    with_task(tiny("fig6_pomdp_static"), [](const auto& task) {
      if constexpr (Pomdp<std::decay_t<decltype(task)>>) {
        const auto doc = catch_factored_pomdpx(task);
        REQUIRE(doc.states.size() == 3);  // the Gaussian over nearest cells does not factor over x, y, z
        CHECK(doc.states[0].name == "hand");
        CHECK(!doc.states[0].observed);
        CHECK(doc.states[1].observed);
        CHECK(doc.states[2].observed);
        REQUIRE(doc.observations.size() == 1);
        CHECK(doc.observations[0].name == "obs_hand");
        check_round_trip(task, doc);
      } else {
        FAIL("the configuration is a POMDP");
      }
    });
  }
}

TEST_CASE("catch_factored: the Figure 6 MDP's factored file is small and reads back") {
  // sigma 3: marginals summed from 5 noise offsets, where a sum rounded to 1 + 2^-52 was once written.
  with_task(read_task_config(config_dir() / "fig6_arm_s3.json"), [](const auto& task) {
    const auto doc = catch_factored_pomdpx(task);
    std::ostringstream text;
    write_pomdpx(doc, text);
    MESSAGE(task.num_states() << " states: " << entries(doc) << " entries, " << text.str().size() << " bytes");
    CHECK(text.str().size() < 16'000'000u);  // the flat .pomdpx is 32 MB
    const sparse_pomdp flat = parse_pomdpx(text.str(), "fig6_arm_s3.factored.pomdpx");
    CHECK(flat.num_states() == task.num_states());
  });
}

TEST_CASE("factored_pomdpx: an invalid document is refused") {
  factored_pomdpx d;
  d.states = {{"hand", {"c0"}, true}};
  d.observations = {{"obs", {"none"}, false}};
  d.actions = {{.name = "action", .values = {"a0"}}};
  std::ostringstream out;
  d.states[0].values = {"0c"};
  CHECK_THROWS_WITH_AS(write_pomdpx(d, out), doctest::Contains("invalid POMDPX value name"), error);
  d.states[0].values = {"c0"};
  d.observations[0].name = "hand_0";
  CHECK_THROWS_WITH_AS(write_pomdpx(d, out), doctest::Contains("used twice"), error);
  d.observations.clear();
  CHECK_THROWS_WITH_AS(write_pomdpx(d, out), doctest::Contains("without observation variables"), error);
}

TEST_CASE("catch_factored: SARSOP loads the factored file and brackets dtplan's value at the start") {
  DTPLAN_SKIP_UNLESS_BUILT(fs::exists(test::anchors_dir() / "sarsop" / "bin" / "pomdpsol"),
                           "SARSOP's pomdpsol (../shared/anchors/sarsop) is absent");
  SUBCASE("MDP") {
    with_task(tiny("fig6_arm_s2"), [](const auto& task) {
      const fs::path file = scratch() / "tiny_fig6_arm_s2.pomdpx";
      write_pomdpx(catch_factored_pomdpx(task), file);
      const auto vi = solve(value_iteration{.epsilon = 1e-9}, task);
      const double v = vi.values[task.initial_state()];
      const bounds b = run_pomdpsol(file);
      MESSAGE("dtplan V(s0) " << v << ", SARSOP [" << b.lower << ", " << b.upper << "], loaded in " << b.load_s << " s");
      REQUIRE(std::isfinite(b.lower));
      const double printed = 1e-5 * std::abs(v) + 1e-6;  // pomdpsol prints 6 significant digits
      CHECK(b.lower <= v + printed);
      CHECK(b.upper >= v - printed);
      CHECK(b.upper - b.lower <= 1e-3 + printed);
    });
  }
  SUBCASE("POMDP") {
    with_task(tiny("fig6_pomdp_static"), [](const auto& task) {
      if constexpr (Pomdp<std::decay_t<decltype(task)>>) {
        const fs::path file = scratch() / "tiny_fig6_pomdp_static.pomdpx";
        write_pomdpx(catch_factored_pomdpx(task), file);
        const auto r = solve(sarsop{.precision = 1e-4, .timeout_s = 60.0}, materialise(task));
        const bounds b = run_pomdpsol(file);
        MESSAGE("dtplan [" << r.lower << ", " << r.upper << "], SARSOP [" << b.lower << ", " << b.upper
                           << "], loaded in " << b.load_s << " s");
        REQUIRE(std::isfinite(b.lower));
        // Both are sound bounds on the same V*(b0); pomdpsol prints 6 significant digits.
        const double printed = 1e-5 * std::abs(r.upper) + 1e-6;
        CHECK(b.lower <= r.upper + printed);
        CHECK(r.lower <= b.upper + printed);
      }
    });
  }
}
