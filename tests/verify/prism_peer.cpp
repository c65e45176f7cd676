// Every file dtplan writes for PRISM is read by PRISM to the same answers dtplan's checker gives:
// the PRISM language (.pm, explicit engine) and the explicit files (.tra, .lab, .sta, .srew, .trew
// imported with -importtrans ... -dtmc). Always: the written text against PRISM's grammar
// (shared/facts/prism.md: identifiers [A-Za-z_][A-Za-z0-9_]*, no reserved word even between
// quotes; headers "n m", "i=\"name\"", "(v,...)"). PRISM itself runs when it and Java are present
// (../shared/anchors/prism, else reported skipped). DRN is Storm's format: PRISM does not import
// it (its -importmodel reads .tra/.sta/.obs/.lab/.srew/.trew/.pexp/.umb), so it is read back by
// dtplan's own reader against the chain it was written from.
#include <dtplan/io/drn.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/verify.hpp>

#include "../cli_support.hpp"
#include "../support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

namespace fs = std::filesystem;

/// A chain with a keyword label, a label that is no identifier, state and transition rewards.
/// From 0: 0.5 to 1, 0.3 to 2, 0.2 back to 0; 1 → 3 (goal) w.p. 0.6, → 4 (unsafe) w.p. 0.4;
/// 2 → 4 w.p. 0.5, → 0 w.p. 0.5; 3, 4 absorbing.
sparse_dtmc chain() {
  sparse_dtmc_builder b(5);
  b.add_transition(0, 0, 0.2).add_transition(0, 1, 0.5).add_transition(0, 2, 0.3);
  b.add_transition(1, 3, 0.6).add_transition(1, 4, 0.4);
  b.add_transition(2, 0, 0.5).add_transition(2, 4, 0.5);
  b.add_transition(3, 3, 1.0).add_transition(4, 4, 1.0);
  b.add_label("goal", 3).add_label("unsafe", 4).add_label("module", 1).add_label("9 lives", 2);
  b.set_initial_distribution(sparse_distribution::point(0));
  return std::move(b).build();
}

template <class F>
std::string text_of(F&& f) {
  std::ostringstream out;
  f(out);
  return out.str();
}

bool identifier(const std::string& name) {
  return std::regex_match(name, std::regex("[A-Za-z_][A-Za-z0-9_]*")) && !detail::prism_text::is_keyword(name);
}

/// The number after "Result: " in PRISM's output (NaN when absent).
double result_of(const std::string& out) {
  const auto at = out.find("Result: ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(out.substr(at + 8));
}

}  // namespace

TEST_CASE("PRISM reads every file dtplan writes for it, to dtplan's answers") {
  const sparse_dtmc d = chain();
  const std::vector<real> srew = {1.0, 2.0, 0.5, 0.0, 0.0};
  const std::vector<real> trew = [&] {  // 3 on 0 -> 1, 10 on 2 -> 4, aligned with the CSR non-zeros
    std::vector<real> r(d.num_transitions(), 0.0);
    for (state_index s = 0; s < d.num_states(); ++s)
      for (std::size_t e = d.row_offsets()[s]; e < d.row_offsets()[s + 1]; ++e) {
        if (s == 0 && d.columns()[e] == 1) r[e] = 3.0;
        if (s == 2 && d.columns()[e] == 4) r[e] = 10.0;
      }
    return r;
  }();
  const fs::path dir = fs::path(DTPLAN_TEST_BINARY_DIR) / "verify_prism_peer";
  fs::create_directories(dir);
  const auto save = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const std::string pm = text_of([&](std::ostream& o) { write_prism_pm(o, d, "walk", srew, "rewards"); });
  const std::string tra = text_of([&](std::ostream& o) { write_prism_tra(o, d); });
  const std::string lab = text_of([&](std::ostream& o) { write_prism_lab(o, d); });
  const std::string srew_text = text_of([&](std::ostream& o) { write_prism_srew(o, srew, "rewards"); });
  const std::string trew_text = text_of([&](std::ostream& o) { write_prism_trew(o, d, trew, "rewards"); });
  const std::vector<std::string> vars = {"s"};
  const std::vector<std::int64_t> values = {0, 1, 2, 3, 4};
  const std::string sta = text_of([&](std::ostream& o) { write_prism_sta(o, vars, values); });
  const std::vector<prism_reward_structure> drn_rewards = {{"rewards", srew, trew}};
  const std::string drn = text_of([&](std::ostream& o) { write_drn(o, d, drn_rewards); });

  // dtplan's answers, by hand: x0 = P(F unsafe) from 0 solves x0 = 0.2 x0 + 0.5·0.4 + 0.3 (0.5 + 0.5 x0),
  // so x0 = 0.35 / 0.65; the state rewards alone to F goal|unsafe: y0 = 1 + 0.2 y0 + 0.5·2 + 0.3 (0.5 + 0.5 y0).
  const real p_unsafe = 0.35 / 0.65;
  const real r_state = (1.0 + 1.0 + 0.15) / 0.65;
  const real r_both = (1.0 + 0.5 * 3.0 + 1.0 + 0.3 * (0.5 + 0.5 * 10.0)) / 0.65;  // + 0.5·3 and 0.3·0.5·10
  const std::vector<reward_structure> state_only = {{"rewards_", srew, {}}};
  const std::vector<reward_structure> both = {{"rewards_", srew, trew}};
  CHECK(check(d, "P=? [ F \"unsafe\" ]", {.precision = 1e-12}).value == doctest::Approx(p_unsafe).epsilon(1e-11));
  CHECK(check(d, "R{\"rewards_\"}=? [ F \"goal\"|\"unsafe\" ]", {.precision = 1e-12, .rewards = state_only}).value ==
        doctest::Approx(r_state).epsilon(1e-11));
  CHECK(check(d, "R{\"rewards_\"}=? [ F \"goal\"|\"unsafe\" ]", {.precision = 1e-12, .rewards = both}).value ==
        doctest::Approx(r_both).epsilon(1e-11));

  SUBCASE("the written text follows PRISM's grammar") {
    const std::regex quoted(R"((label|rewards) "([^"]*)\")");
    for (auto it = std::sregex_iterator(pm.begin(), pm.end(), quoted); it != std::sregex_iterator(); ++it) {
      CAPTURE((*it)[2].str());
      CHECK(identifier((*it)[2].str()));
    }
    CHECK(pm.find("module walk\n") != std::string::npos);
    // .lab: `i="name"` pairs, "init" first, every other name an identifier and no keyword.
    const std::string header = lab.substr(lab.find('\n') + 1, lab.find('\n', lab.find('\n') + 1) - lab.find('\n') - 1);
    CHECK(header.starts_with("0=\"init\""));
    const std::regex pair(R"((\d+)="([^"]*)\")");
    std::size_t count = 0;
    for (auto it = std::sregex_iterator(header.begin(), header.end(), pair); it != std::sregex_iterator(); ++it, ++count) {
      CAPTURE((*it)[2].str());
      CHECK(std::stoul((*it)[1].str()) == count);
      if (count > 0) CHECK(identifier((*it)[2].str()));
    }
    CHECK(count == 5);
    // Reward headers name the structure as an identifier; .tra "n m"; .sta "(s)" then "i:(v)".
    for (const std::string* text : {&srew_text, &trew_text}) CHECK(text->starts_with("# Reward structure \"rewards_\"\n"));
    CHECK(tra.starts_with("# Transitions (DTMC)\n5 9\n"));
    CHECK(sta.starts_with("# States\n(s)\n0:(0)\n"));
  }

  SUBCASE("DRN (Storm's format) reads back to the chain and its answers") {
    const prism_model back = parse_drn(drn, "walk.drn");
    CHECK(back.dtmc.num_states() == 5);
    CHECK(back.dtmc.num_transitions() == 9);
    REQUIRE(back.rewards.size() == 1);
    const std::vector<reward_structure> r = {{back.rewards[0].name, back.rewards[0].state_rewards, {}}};
    CHECK(check(back.dtmc, "P=? [ F \"unsafe\" ]", {.precision = 1e-12}).value == doctest::Approx(p_unsafe).epsilon(1e-11));
    CHECK(check(back.dtmc, "R{\"" + back.rewards[0].name + "\"}=? [ F \"goal\"|\"unsafe\" ]", {.precision = 1e-12, .rewards = r})
              .value == doctest::Approx(r_both).epsilon(1e-11));
  }

  SUBCASE("PRISM's own answers on the .pm and on the imported explicit files") {
    DTPLAN_SKIP_UNLESS_BUILT(test::prism_available(), "PRISM (../shared/anchors/prism) or a Java runtime is absent");
    const fs::path prism = test::anchors_dir() / "prism" / "bin" / "prism";
    const fs::path pm_file = save("walk.pm", pm), tra_file = save("walk.tra", tra), lab_file = save("walk.lab", lab),
                   sta_file = save("walk.sta", sta), srew_file = save("walk.srew", srew_text),
                   trew_file = save("walk.trew", trew_text);
    // -ii: interval iteration, PRISM's sound stopping rule, to 1e-9 either side.
    const std::string options = " -ex -ii -epsilon 1e-9 -pf ";
    const auto prism_on = [&](const std::string& model, const std::string& property) {
      const std::string out = test::shell_output(test::quoted(prism) + " " + model + options + "'" + property + "'");
      INFO(out);
      CHECK(out.find("Error") == std::string::npos);
      return result_of(out);
    };
    const std::string explicit_files = "-importtrans " + test::quoted(tra_file) + " -importlabels " +
                                       test::quoted(lab_file) + " -importstates " + test::quoted(sta_file) +
                                       " -importstaterewards " + test::quoted(srew_file) + " -importtransrewards " +
                                       test::quoted(trew_file) + " -dtmc";
    CHECK(prism_on(test::quoted(pm_file), "P=? [ F \"unsafe\" ]") == doctest::Approx(p_unsafe).epsilon(1e-8));
    CHECK(prism_on(test::quoted(pm_file), "R{\"rewards_\"}=? [ F \"goal\"|\"unsafe\" ]") ==
          doctest::Approx(r_state).epsilon(1e-8));
    CHECK(prism_on(test::quoted(pm_file), "P=? [ F \"module_\" ]") == doctest::Approx(0.5 / 0.65).epsilon(1e-8));
    CHECK(prism_on(explicit_files, "P=? [ F \"unsafe\" ]") == doctest::Approx(p_unsafe).epsilon(1e-8));
    CHECK(prism_on(explicit_files, "P=? [ F \"_9_lives\" ]") == doctest::Approx(0.3 / 0.8).epsilon(1e-8));
    CHECK(prism_on(explicit_files, "R=? [ F \"goal\"|\"unsafe\" ]") == doctest::Approx(r_both).epsilon(1e-8));
  }
}
