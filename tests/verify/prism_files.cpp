// PRISM's explicit files and Storm's DRN: reading PRISM's own exports of the benchmark
// DTMCs and checking every property of facts/prism.md against PRISM's answers
// (direct sparse LU / exact column), writing and reading back, and malformed files.
#include <dtplan/io/drn.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/verify.hpp>

#include "../cli_support.hpp"
#include "../support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace dtplan;
namespace fs = std::filesystem;

namespace {
struct expected_answer {
  const char* property;
  double value;  // PRISM's reference answer (facts/prism.md: direct sparse LU, or PRISM -exact)
};
struct benchmark_case {
  const char* name;
  std::size_t states, transitions;
  std::vector<const char*> srew, trew;  // file suffixes, paired by position
  std::vector<expected_answer> answers;
};

const std::vector<benchmark_case>& cases() {
  static const std::vector<benchmark_case> all = {
      {"dice", 13, 20, {".srew"}, {".trew"},
       {{"P=? [ F \"target\" ]", 1.0 / 6}, {"P=? [ F<=3 \"target\" ]", 0.125}, {"P=? [ F<=10 \"target\" ]", 0.166015625},
        {"R{\"coin_flips\"}=? [ F \"done\" ]", 11.0 / 3}}},
      {"brp_16_2", 677, 867, {}, {},
       {{"P=? [ F \"target\" ]", 0.00042333344377341783}, {"P=? [ F<=50 \"target\" ]", 1.8246343729938765E-4},
        {"P=? [ F<=200 \"target\" ]", 4.233334437734178E-4}}},
      {"leader_sync_4_4", 812, 1067, {".srew"}, {".trew"},
       {{"P=? [ F \"target\" ]", 1.0}, {"P=? [ F<=5 \"target\" ]", 0.84375}, {"P=? [ F<=20 \"target\" ]", 0.9994039535522461},
        {"R{\"num_rounds\"}=? [ F \"target\" ]", 32.0 / 27}}},
      {"egl_5_2", 33790, 34813, {"1.srew", "2.srew"}, {"1.trew", "2.trew"},
       {{"P=? [ F \"target\" ]", 0.515625}, {"P=? [ F<=50 \"target\" ]", 0.515625}, {"P=? [ F<=200 \"target\" ]", 0.515625},
        {"R{\"messages_A_needs\"}=? [ F \"phase4\" ]", 1.1513671875}}},
      {"herman13", 8192, 1594324, {".srew"}, {".trew"},
       {{"P=? [ F \"target\" ]", 1.0}, {"P=? [ F<=10 \"target\" ]", 0.4051989655619285},
        {"P=? [ F<=50 \"target\" ]", 0.9475963529136503}, {"R{\"steps\"}=? [ F \"target\" ]", 18.346157611541816}}},
      {"nand_40_1", 1004862, 1581422, {".srew"}, {".trew"},
       {{"P=? [ F \"target\" ]", 0.28648730828561425}, {"P=? [ F<=100 \"target\" ]", 0.0},
        {"P=? [ F<=1000 \"target\" ]", 0.2864873082856136}, {"R=? [ F \"done\" ]", 0.1357913418007483}}},
  };
  return all;
}

prism_files files_of(const std::filesystem::path& dir, const benchmark_case& c) {
  prism_files f;
  const std::string base = (dir / c.name).string();
  f.tra = base + ".tra";
  f.lab = base + ".lab";
  for (const char* s : c.srew) f.srew.emplace_back(base + s);
  for (const char* s : c.trew) f.trew.emplace_back(base + s);
  return f;
}

std::vector<reward_structure> to_rewards(const prism_model& m) {
  std::vector<reward_structure> out;
  for (const auto& r : m.rewards) out.push_back({r.name, r.state_rewards, r.transition_rewards});
  return out;
}
}  // namespace

TEST_CASE("PRISM benchmark DTMCs: every property agrees with PRISM within 1e-6, inside dtplan's own bound") {
  DTPLAN_SKIP_UNLESS(test::benchmark_file("dtmc"), "benchmark DTMCs absent");
  for (const benchmark_case& c : cases()) {
    CAPTURE(c.name);
    const auto dir = test::benchmark_file(std::string("dtmc/") + c.name);
    if (!dir) {
      DTPLAN_PARTLY_ABSENT("benchmark DTMC " << std::string(c.name));
      continue;
    }
    const prism_model m = read_prism(files_of(*dir, c));
    CHECK(m.dtmc.num_states() == c.states);
    CHECK(m.dtmc.num_transitions() == c.transitions);
    CHECK(m.rewards.size() == c.srew.size());
    const std::vector<reward_structure> rewards = to_rewards(m);
    for (const expected_answer& a : c.answers) {
      CAPTURE(a.property);
      const check_result r = check(m.dtmc, a.property, {.precision = 1e-9, .rewards = rewards});
      CHECK(std::abs(r.value - a.value) <= 1e-6);
      // The reference is (near-)exact: it lies within dtplan's own stated bound (plus the reference's rounding).
      CHECK(std::abs(r.value - a.value) <= r.error_bound + 1e-12 * std::max(1.0, std::abs(a.value)));
      CHECK(r.error_bound <= 1e-9);
      CHECK(r.status != check_status::iteration_limit);
    }
  }
}

TEST_CASE("PRISM benchmark DTMCs: the sparse-LU option on the small ones, and the .sta file") {
  const auto dir = test::benchmark_file("dtmc/dice");
  DTPLAN_SKIP_UNLESS(dir, "benchmark DTMC dice is absent");
  prism_files f = files_of(*dir, cases()[0]);
  f.sta = *dir / "dice.sta";
  const prism_model m = read_prism(f);
  REQUIRE(m.variables == std::vector<std::string>{"s", "d"});
  // 12:(7,6) — the "six" end state.
  CHECK(m.valuations[12 * 2] == 7);
  CHECK(m.valuations[12 * 2 + 1] == 6);
  CHECK(m.rewards[0].name == "coin_flips");
  const check_result r = check(m.dtmc, "R{\"coin_flips\"}=? [ F \"done\" ]",
                               {.method = solution_method::sparse_lu, .rewards = to_rewards(m)});
  CHECK(r.value == doctest::Approx(11.0 / 3).epsilon(1e-14));
  CHECK(std::abs(r.value - 11.0 / 3) <= r.error_bound + 1e-15);
  const auto brp = test::benchmark_file("dtmc/brp_16_2");
  DTPLAN_SKIP_UNLESS(brp, "benchmark DTMC brp_16_2 is absent");
  const prism_model b = read_prism(files_of(*brp, cases()[1]));
  CHECK_FALSE(b.actions.empty());  // brp's .tra carries action names
  const check_result p = check(b.dtmc, "P=? [ F \"target\" ]", {.method = solution_method::sparse_lu});
  CHECK(p.value == doctest::Approx(0.00042333344377341783).epsilon(1e-9));
}

namespace {
// The walk of check.cpp with named labels and rewards, for round trips.
sparse_dtmc small_chain() {
  sparse_dtmc_builder b(4);
  b.add_transition(0, 0, 1.0).add_transition(3, 3, 1.0);
  b.add_transition(1, 0, 2.0 / 3).add_transition(1, 2, 1.0 / 3);
  b.add_transition(2, 1, 0.1).add_transition(2, 3, 0.9);
  b.add_label("init", 1).add_label("top", 3).add_label("end", 0).add_label("end", 3).declare_label("never");
  return std::move(b).build();
}

std::string text_of(auto&& write) {
  std::ostringstream out;
  write(out);
  return out.str();
}
}  // namespace

TEST_CASE("PRISM explicit files: write then read gives the same chain, labels, rewards and answers") {
  const sparse_dtmc d = small_chain();
  const std::string tra = text_of([&](std::ostream& o) { write_prism_tra(o, d); });
  const std::string lab = text_of([&](std::ostream& o) { write_prism_lab(o, d); });
  CHECK(tra.starts_with("# Transitions (DTMC)\n4 6\n0 0 1\n1 0 0.6666666666666666\n"));
  CHECK(lab.starts_with("# Labels\n0=\"init\" 1=\"top\" 2=\"end\" 3=\"never\"\n0: 2\n1: 0\n3: 1 2\n"));
  const std::vector<real> srew = {0.0, 1.0, 2.5, 0.0};
  const std::vector<real> trew = {0.0, 3.0, 0.0, 0.0, 7.0, 0.0};
  const std::string srew_text = text_of([&](std::ostream& o) { write_prism_srew(o, srew, "cost"); });
  const std::string trew_text = text_of([&](std::ostream& o) { write_prism_trew(o, d, trew, "cost"); });
  CHECK(srew_text == "# Reward structure \"cost\"\n# State rewards\n4 2\n1 1\n2 2.5\n");
  CHECK(trew_text == "# Reward structure \"cost\"\n# Transition rewards\n4 2\n1 0 3\n2 3 7\n");

  const sparse_dtmc back = parse_prism_tra(tra, "x.tra");
  CHECK(back.num_states() == 4);
  CHECK(std::equal(back.columns().begin(), back.columns().end(), d.columns().begin(), d.columns().end()));
  CHECK(std::equal(back.probabilities().begin(), back.probabilities().end(), d.probabilities().begin(), d.probabilities().end()));
  const auto labels = parse_prism_lab(lab, "x.lab", 4);
  REQUIRE(labels.size() == 4);
  CHECK(labels[1].first == "top");
  CHECK(labels[1].second.members() == std::vector<state_index>{3});
  CHECK(labels[3].second.none());
  CHECK(parse_prism_srew(srew_text, "x.srew", 4) == srew);
  CHECK(parse_prism_trew(trew_text, "x.trew", back) == trew);
  CHECK(detail::prism_text::reward_name_from_header(srew_text) == "cost");
  CHECK(detail::prism_text::reward_name_from_header("# Reward structure: \"r\"\n# Transition rewards\n1 0\n") == "r");
  CHECK(detail::prism_text::reward_name_from_header("# Reward structure\n# State rewards\n1 0\n").empty());

  // Files on disk, the initial state from "init", and the answers of the written model.
  const std::filesystem::path dir = std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / "verify_round_trip";
  std::filesystem::create_directories(dir);
  auto save = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  prism_files files;
  files.tra = save("walk.tra", tra);
  files.lab = save("walk.lab", lab);
  files.srew = {save("walk.srew", srew_text)};
  files.trew = {save("walk.trew", trew_text)};
  files.sta = save("walk.sta", text_of([&](std::ostream& o) {
    const std::vector<std::string> vars = {"x", "ok"};
    const std::vector<std::int64_t> values = {0, 1, 1, 0, 2, 1, 3, 1};
    write_prism_sta(o, vars, values);
  }));
  const prism_model m = read_prism(files);
  CHECK(m.dtmc.initial_distribution() == sparse_distribution::point(1));
  CHECK(m.variables == std::vector<std::string>{"x", "ok"});
  CHECK(m.valuations == std::vector<std::int64_t>{0, 1, 1, 0, 2, 1, 3, 1});
  const std::vector<reward_structure> rewards = {{m.rewards[0].name, m.rewards[0].state_rewards, m.rewards[0].transition_rewards}};
  // P(F top) from 1: x1 = x2/3, x2 = 0.1 x1 + 0.9 → x1 = 0.9/3/(1 − 0.1/3) = 0.3/0.9666… = 9/29.
  CHECK(check(m.dtmc, "P=? [ F \"top\" ]", {.precision = 1e-12}).value == doctest::Approx(9.0 / 29).epsilon(1e-11));
  // R[F end] with r(1) = 1 + (2/3)·3 = 3, r(2) = 2.5 + 0.9·7 = 8.8: x1 = 3 + x2/3, x2 = 8.8 + 0.1 x1.
  const real x1 = (3 + 8.8 / 3) / (1 - 0.1 / 3);
  CHECK(check(m.dtmc, "R{\"cost\"}=? [ F \"end\" ]", {.precision = 1e-12, .rewards = rewards}).value ==
        doctest::Approx(x1).epsilon(1e-11));
}

TEST_CASE("PRISM language and DRN: written for PRISM and Storm, DRN read back") {
  const sparse_dtmc d = small_chain();
  const std::vector<real> srew = {0.0, 1.0, 2.5, 0.0};
  const std::string pm = text_of([&](std::ostream& o) { write_prism_pm(o, d, "walk", srew, "cost"); });
  CHECK(pm.find("dtmc\n") != std::string::npos);
  CHECK(pm.find("module walk\n  s : [0..3] init 1;\n") != std::string::npos);
  CHECK(pm.find("  [] s=1 -> 0.6666666666666666:(s'=0) + 0.3333333333333333:(s'=2);\n") != std::string::npos);
  CHECK(pm.find("label \"top\" = s=3;\n") != std::string::npos);
  CHECK(pm.find("label \"end\" = s=0|s=3;\n") != std::string::npos);
  CHECK(pm.find("label \"never\" = false;\n") != std::string::npos);
  CHECK(pm.find("rewards \"cost\"\n  s=1 : 1;\n  s=2 : 2.5;\nendrewards\n") != std::string::npos);

  const std::vector<real> trew = {0.0, 3.0, 0.0, 0.0, 7.0, 0.0};
  const std::vector<prism_reward_structure> rewards = {{"cost", srew, trew}, {"", {}, {}}};
  const std::string drn = text_of([&](std::ostream& o) { write_drn(o, d, rewards); });
  CHECK(drn.find("@type: DTMC\n@parameters\n\n@reward_models\ncost rew1\n@nr_states\n4\n@nr_choices\n4\n@model\n") != std::string::npos);
  CHECK(drn.find("state 1 [1, 0] init\n\taction 0 [2, 0]\n\t\t0 : 0.6666666666666666\n\t\t2 : 0.3333333333333333\n") != std::string::npos);
  CHECK(drn.find("state 3 [0, 0] top end\n") != std::string::npos);
  const prism_model back = parse_drn(drn, "walk.drn");
  CHECK(back.dtmc.num_states() == 4);
  CHECK(back.dtmc.num_transitions() == 6);
  CHECK(back.dtmc.initial_distribution() == sparse_distribution::point(1));
  REQUIRE(back.rewards.size() == 2);
  CHECK(back.rewards[0].name == "cost");
  // State and action rewards combine: r(1) = 1 + 2, r(2) = 2.5 + 6.3.
  CHECK(back.rewards[0].state_rewards[1] == doctest::Approx(3.0));
  CHECK(back.rewards[0].state_rewards[2] == doctest::Approx(8.8));
  CHECK(back.dtmc.label("end").members() == std::vector<state_index>{0, 3});
  const std::vector<reward_structure> rw = {{back.rewards[0].name, back.rewards[0].state_rewards, {}}};
  const real x1 = (3 + 8.8 / 3) / (1 - 0.1 / 3);
  CHECK(check(back.dtmc, "R{\"cost\"}=? [ F \"end\" ]", {.precision = 1e-12, .rewards = rw}).value ==
        doctest::Approx(x1).epsilon(1e-11));
  // Storm's own example shape: no rewards, quoted labels, comments.
  const prism_model storm = parse_drn(
      "// Exported by storm\n@type: DTMC\n@parameters\n\n@reward_models\n\n@nr_states\n2\n@nr_choices\n2\n@model\n"
      "state 0 init\n\taction 0\n\t\t1 : 1\nstate 1 \"done\"\n\taction __NOLABEL__\n\t\t1 : 1\n",
      "s.drn");
  CHECK(storm.dtmc.label("done").members() == std::vector<state_index>{1});
  CHECK(storm.rewards.empty());
}

namespace {
struct bad_file {
  const char* text;
  const char* fragment;
};
}  // namespace

TEST_CASE("PRISM and DRN files: malformed input is an error with file, line and column") {
  const bad_file tra[] = {
      {"", "empty transition file"},
      {"2 2\n0 1 1\n1 1 0.5\n", "x.tra:3:1: the probabilities of state 1 do not sum to one: expected 1 within 1e-06, found 0.5"},
      {"2 2\n0 1 1\n1 2 1\n", "x.tra:3:3: target state out of range: expected a state below 2, found 2"},
      {"2 2\n0 1 1\n", "fewer transitions than the header announces: expected 2 transitions, found 1"},
      {"2 1\n0 1 1\n1 1 1\n", "x.tra:3:1: more transitions than the header announces"},
      {"2 2\n0 1 1.5\n1 1 1\n", "x.tra:2:5: invalid probability: expected a value in [0, 1], found 1.5"},
      {"2 2\n0 x 1\n1 1 1\n", "x.tra:2:3: expected a target state: expected a non-negative integer, found \"x\""},
      {"2 2\n0 1 1\n", "fewer transitions"},
      {"2 1\n0 1 1\n", "state 1 has no outgoing transition"},
      {"dtmc\n0 1 1\n", "this is Storm's explicit format"},
      {"2 3 4\n", "this looks like an MDP transition file"},
      {"2 2\n0 1 1 a b\n1 1 1\n", "x.tra:2:9: unexpected text after the action label"},
  };
  for (const bad_file& b : tra) {
    CAPTURE(b.text);
    CHECK_THROWS_WITH_AS((void)parse_prism_tra(b.text, "x.tra"), doctest::Contains(b.fragment), error);
  }
  CHECK_THROWS_WITH_AS((void)parse_prism_lab("0=\"init\" 2=\"x\"\n", "x.lab", 3), doctest::Contains("x.lab:1:10: label indices must count up from 0"), error);
  CHECK_THROWS_WITH_AS((void)parse_prism_lab("0=\"init\"\n5: 0\n", "x.lab", 3), doctest::Contains("x.lab:2:1: state out of range"), error);
  CHECK_THROWS_WITH_AS((void)parse_prism_lab("0=\"init\"\n1: 1\n", "x.lab", 3), doctest::Contains("x.lab:2:4: undeclared label index"), error);
  CHECK_THROWS_WITH_AS((void)parse_prism_lab("0=init\n", "x.lab", 3), doctest::Contains("x.lab:1:3: expected the label name in double quotes"), error);
  CHECK_THROWS_WITH_AS((void)parse_prism_srew("3 1\n0 1\n", "x.srew", 2), doctest::Contains("the reward file is for another model"), error);
  CHECK_THROWS_WITH_AS((void)parse_prism_srew("2 2\n0 1\n", "x.srew", 2), doctest::Contains("the number of state rewards differs from the header: expected 2, found 1"), error);
  CHECK_THROWS_WITH_AS((void)parse_prism_srew("2 1\n0 nan\n", "x.srew", 2), doctest::Contains("x.srew:2:3: expected a reward"), error);
  const sparse_dtmc d = parse_prism_tra("2 2\n0 1 1\n1 1 1\n", "x.tra");
  CHECK_THROWS_WITH_AS((void)parse_prism_trew("2 1\n1 0 4\n", "x.trew", d), doctest::Contains("x.trew:2:1: a reward on a pair that is not a transition"), error);
  CHECK_THROWS_WITH_AS((void)read_prism({.tra = "/nonexistent/x.tra"}), doctest::Contains("cannot open the file"), error);

  const bad_file drn[] = {
      {"@type: MDP\n", "dtplan reads DTMCs from DRN"},
      {"@type: DTMC\n@model\n", "missing or zero @nr_states"},
      {"@type: DTMC\n@nr_states\n2\n@model\nstate 1\n", "s.drn:5:7: state ids must count up from 0 without gaps"},
      {"@type: DTMC\n@nr_states\n1\n@model\nstate 0\n\taction 0\n\taction 1\n", "s.drn:7:2: a second action in state 0"},
      {"@type: DTMC\n@nr_states\n1\n@model\nstate 0\n\taction 0\n\t\t0 : x\n", "s.drn:7:7: expected a probability"},
      {"@type: DTMC\n@nr_states\n1\n@model\nstate 0\n\taction 0\n\t\t0 1\n", "s.drn:7:5: expected ':' between the target"},
      {"@type: DTMC\n@nr_states\n1\n@model\nstate 0\n\taction 0\n\t\t0 : 0.5\n", "do not sum to one"},
      {"@type: DTMC\n@nr_states\n2\n@model\nstate 0\n\taction 0\n\t\t1 : 1\n", "fewer states than @nr_states"},
      {"@type: DTMC\n@parameters\np q\n", "parametric DTMCs are not supported"},
      {"@type: DTMC\n@bogus\n", "unknown DRN header line"},
  };
  for (const bad_file& b : drn) {
    CAPTURE(b.text);
    CHECK_THROWS_WITH_AS((void)parse_drn(b.text, "s.drn"), doctest::Contains(b.fragment), error);
  }
}

TEST_CASE("PRISM language: no name PRISM reads as a keyword, and PRISM itself accepts what is written") {
  // PRISM's parser rejects a keyword between quotes (`rewards "rewards"`: Syntax error ("rewards", ...)).
  sparse_dtmc_builder b(3);
  b.add_transition(0, 1, 0.25).add_transition(0, 2, 0.75).add_transition(1, 1, 1.0).add_transition(2, 2, 1.0);
  b.add_label("unsafe", 1).add_label("module", 2).add_label("9 lives", 2);
  b.set_initial_distribution(sparse_distribution::point(0));
  const sparse_dtmc d = std::move(b).build();
  const std::vector<real> srew = {1.0, 0.0, 0.0};
  const std::string pm = text_of([&](std::ostream& o) { write_prism_pm(o, d, "dtmc", srew, "rewards"); });
  CHECK(pm.find("module dtmc_\n") != std::string::npos);
  CHECK(pm.find("label \"unsafe\" = s=1;\n") != std::string::npos);
  CHECK(pm.find("label \"module_\" = s=2;\n") != std::string::npos);
  CHECK(pm.find("label \"_9_lives\" = s=2;\n") != std::string::npos);
  CHECK(pm.find("rewards \"rewards_\"\n") != std::string::npos);
  const std::string plain = text_of([&](std::ostream& o) { write_prism_pm(o, d, "dtplan_chain", srew); });
  CHECK(plain.find("rewards \"reward\"\n") != std::string::npos);
  // every quoted name and the module name: an identifier and no keyword
  const std::regex quoted(R"((label|rewards) "([^"]*)\")");
  for (const std::string& text : {pm, plain})
    for (auto it = std::sregex_iterator(text.begin(), text.end(), quoted); it != std::sregex_iterator(); ++it) {
      const std::string name = (*it)[2].str();
      CAPTURE(name);
      CHECK(std::regex_match(name, std::regex("[A-Za-z_][A-Za-z0-9_]*")));
      CHECK_FALSE(detail::prism_text::is_keyword(name));
    }

  // PRISM's own parser, when it is at hand (../shared/anchors/prism and a Java runtime).
  DTPLAN_SKIP_UNLESS_BUILT(test::prism_available(), "PRISM (../shared/anchors/prism) or a Java runtime is absent");
  const fs::path prism = test::anchors_dir() / "prism" / "bin" / "prism";
  const fs::path file = fs::temp_directory_path() / "dtplan_keywords.pm";
  std::ofstream(file) << pm;
  const auto prism_says = [&](const std::string& property) {
    return test::shell_output(test::quoted(prism) + " " + test::quoted(file) + " -ex -pf '" + property + "'");
  };
  const std::string reach = prism_says("P=? [ F \"unsafe\" ]");
  CAPTURE(reach);
  CHECK(reach.find("Error") == std::string::npos);
  CHECK(reach.find("Result: 0.25") != std::string::npos);  // P(F unsafe) = 1/4
  const std::string reward = prism_says("R{\"rewards_\"}=? [ C<=3 ]");
  CAPTURE(reward);
  CHECK(reward.find("Error") == std::string::npos);
  CHECK(reward.find("Result: 1.0") != std::string::npos);  // one step in state 0 earns 1
  fs::remove(file);
}
