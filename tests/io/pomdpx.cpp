// POMDPX: factored tables against hand-computed products, SARSOP's own examples against the same
// models in Cassandra's format (SARSOP ships both encodings of Tiger and Hallway), round trips,
// the fully observable form of an MDP, and malformed files with their messages.
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/model/check_model.hpp>

#include "../support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace dtplan;

namespace {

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

/// Same sizes and the same non-zeros, every value within `eps`.
void require_same_rows(sparse_row_view x, sparse_row_view y, real eps, real& worst) {
  REQUIRE(x.size() == y.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    REQUIRE(x.index(k) == y.index(k));
    worst = std::max(worst, std::abs(x.probability(k) - y.probability(k)));
  }
  (void)eps;
}
void require_same_model(const sparse_pomdp& a, const sparse_pomdp& b, real eps = 1e-12) {
  REQUIRE(a.num_states() == b.num_states());
  REQUIRE(a.num_actions() == b.num_actions());
  REQUIRE(a.num_observations() == b.num_observations());
  CHECK(a.discount() == b.discount());
  real worst_t = 0.0, worst_o = 0.0, worst_r = 0.0, worst_b = 0.0;
  for (state_index s = 0; s < a.num_states(); ++s)
    for (action_index x = 0; x < a.num_actions(); ++x) {
      require_same_rows(a.transition(s, x), b.transition(s, x), eps, worst_t);
      require_same_rows(a.observation(x, s), b.observation(x, s), eps, worst_o);
      worst_r = std::max(worst_r, std::abs(a.reward(s, x) - b.reward(s, x)));
    }
  require_same_rows(a.initial_belief(), b.initial_belief(), eps, worst_b);
  CHECK(worst_t <= eps);
  CHECK(worst_o <= eps);
  CHECK(worst_r <= eps);
  CHECK(worst_b <= eps);
}

std::string pomdpx_error(const std::string& text) {
  try {
    (void)parse_pomdpx(text, "f.pomdpx");
  } catch (const error& e) {
    return e.what();
  }
  return "no error";
}

// Two state variables: a fully observed position (l, r) and a hidden door (open, shut).
const char* factored = R"(<?xml version="1.0"?>
<pomdpx version="1.0">
<Discount>0.9</Discount>
<Variable>
  <StateVar vnamePrev="pos_0" vnameCurr="pos_1" fullyObs="true"><ValueEnum>l r</ValueEnum></StateVar>
  <StateVar vnamePrev="door_0" vnameCurr="door_1"><NumValues>2</NumValues></StateVar>
  <ObsVar vname="hear"><ValueEnum>quiet noise</ValueEnum></ObsVar>
  <ActionVar vname="act"><ValueEnum>stay move</ValueEnum></ActionVar>
  <RewardVar vname="rw"/>
  <RewardVar vname="cost"/>
</Variable>
<InitialStateBelief>
  <CondProb><Var>pos_0</Var><Parent>null</Parent>
    <Parameter type="TBL"><Entry><Instance>-</Instance><ProbTable>1 0</ProbTable></Entry></Parameter></CondProb>
  <CondProb><Var>door_0</Var><Parent>null</Parent>
    <Parameter type="TBL"><Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction>
  <CondProb><Var>pos_1</Var><Parent>act pos_0</Parent>
    <Parameter type="TBL">
      <Entry><Instance>stay - -</Instance><ProbTable>identity</ProbTable></Entry>
      <Entry><Instance>move * -</Instance><ProbTable>0.5 0.5</ProbTable></Entry>
      <Entry><Instance>move l -</Instance><ProbTable>0.2 0.8</ProbTable></Entry>
    </Parameter></CondProb>
  <CondProb><Var>door_1</Var><Parent>door_0</Parent>
    <Parameter type="TBL">
      <Entry><Instance>- -</Instance><ProbTable>0.9 0.1 0.3 0.7</ProbTable></Entry>
    </Parameter></CondProb>
</StateTransitionFunction>
<ObsFunction>
  <CondProb><Var>hear</Var><Parent>door_1</Parent>
    <Parameter type="TBL"><Entry><Instance>s0 -</Instance><ProbTable>0.75 0.25</ProbTable></Entry>
      <Entry><Instance>s1 *</Instance><ProbTable>0.5</ProbTable></Entry></Parameter></CondProb>
</ObsFunction>
<RewardFunction>
  <Func><Var>rw</Var><Parent>act door_0</Parent>
    <Parameter type="TBL"><Entry><Instance>* s1</Instance><ValueTable>4</ValueTable></Entry></Parameter></Func>
  <Func><Var>cost</Var><Parent>pos_1</Parent>
    <Parameter type="TBL"><Entry><Instance>-</Instance><ValueTable>0 -10</ValueTable></Entry></Parameter></Func>
</RewardFunction>
</pomdpx>
)";

}  // namespace

TEST_CASE("a factored POMDPX flattens in the documented order") {
  const sparse_pomdp m = parse_pomdpx(factored, "factored.pomdpx");
  // States: (pos, door) with pos most significant: 0 = (l, s0), 1 = (l, s1), 2 = (r, s0), 3 = (r, s1).
  REQUIRE(m.num_states() == 4);
  REQUIRE(m.num_actions() == 2);
  // Observations: (hear, pos′) = 2 · 2, because pos is fully observed.
  REQUIRE(m.num_observations() == 4);
  CHECK(m.metadata().state_names == std::vector<std::string>{"l-s0", "l-s1", "r-s0", "r-s1"});
  CHECK(m.metadata().observation_names == std::vector<std::string>{"quiet-l", "quiet-r", "noise-l", "noise-r"});
  CHECK(m.discount() == 0.9);
  // T(s′ | (l, s0), move) = P(pos′ | move, l) · P(door′ | s0) = (0.2, 0.8) x (0.9, 0.1).
  const auto& d = m.as_mdp();
  CHECK(t_of(d, 0, 1, 0) == doctest::Approx(0.2 * 0.9));
  CHECK(t_of(d, 0, 1, 1) == doctest::Approx(0.2 * 0.1));
  CHECK(t_of(d, 0, 1, 2) == doctest::Approx(0.8 * 0.9));
  CHECK(t_of(d, 0, 1, 3) == doctest::Approx(0.8 * 0.1));
  // From r, move is the '*' entry (0.5, 0.5); stay is the identity on pos.
  CHECK(t_of(d, 3, 1, 1) == doctest::Approx(0.5 * 0.7));
  CHECK(t_of(d, 3, 0, 3) == doctest::Approx(0.7));
  CHECK(t_of(d, 3, 0, 1) == 0.0);
  // O(hear, pos′ | s′ = (r, s0)) = (0.75, 0.25) on pos′ = r.
  CHECK(o_of(m, 0, 2, 1) == 0.75);
  CHECK(o_of(m, 0, 2, 3) == 0.25);
  CHECK(o_of(m, 0, 2, 0) == 0.0);
  CHECK(o_of(m, 1, 3, 1) == 0.5);
  // R = 4·[door = s1] − 10·P(pos′ = r): from (l, s1) under move, 4 − 10·0.8 = −4.
  CHECK(m.reward(1, 1) == doctest::Approx(-4.0));
  CHECK(m.reward(0, 0) == doctest::Approx(0.0));
  CHECK(m.reward(3, 0) == doctest::Approx(4.0 - 10.0));
  // Start: pos = l, door uniform.
  CHECK(m.initial_belief()[0] == 0.5);
  CHECK(m.initial_belief()[1] == 0.5);
  CHECK(m.initial_belief().size() == 2);
  CHECK(check_model(m).ok());
}

TEST_CASE("SARSOP's Tiger and Hallway read the same from .pomdpx as from .pomdp") {
  for (const char* name : {"Tiger", "Hallway"}) {
    const auto x = test::benchmark_file(std::string("pomdp/sarsop-pomdpx/") + name + ".pomdpx");
    const auto c = test::benchmark_file(std::string("pomdp/sarsop/") + name + ".pomdp");
    DTPLAN_SKIP_UNLESS(x && c, "benchmark files absent");
    const std::string file = name;
    CAPTURE(file);
    require_same_model(read_pomdpx(*x), read_pomdp(*c), 1e-12);
  }
}

TEST_CASE("the POMDPX benchmark files read with SARSOP's sizes") {
  struct expected_sizes {
    const char* file;
    unsigned states, actions, observations, fully_observed_values;
  };
  // |S|, |A|, |O| from facts/sarsop.md; dtplan's |O| also carries the fully observed variables.
  const expected_sizes files[] = {{"Tiger.pomdpx", 2, 3, 2, 1},
                                  {"Hallway.pomdpx", 60, 5, 21, 1},
                                  {"TagAvoid.pomdpx", 870, 5, 30, 29},
                                  {"RockSample_7_8.pomdpx", 12800, 13, 2, 50}};
  for (const auto& f : files) {
    const auto path = test::benchmark_file(std::string("pomdp/sarsop-pomdpx/") + f.file);
    DTPLAN_SKIP_UNLESS(path, "benchmark files absent");
    const std::string file = f.file;
    CAPTURE(file);
    const sparse_pomdp m = read_pomdpx(*path);
    CHECK(m.num_states() == f.states);
    CHECK(m.num_actions() == f.actions);
    CHECK(m.num_observations() == f.observations * f.fully_observed_values);
    CHECK(m.discount() == 0.95);
    CHECK(check_model(m).ok());
    // Round trip through both formats.
    std::ostringstream x, c;
    write_pomdpx(m, x);
    require_same_model(m, parse_pomdpx(x.str(), "written.pomdpx"), 1e-12);
    if (m.num_states() <= 1000) {
      write_pomdp(m, c);
      require_same_model(m, std::get<sparse_pomdp>(parse_cassandra(c.str(), "written.pomdp").model), 1e-12);
    }
  }
  const auto rs = test::benchmark_file("pomdp/sarsop-pomdpx/RockSample_7_8.pomdpx");
  DTPLAN_SKIP_UNLESS(rs, "benchmark files absent");
  // The robot starts in s03 and the eight rocks are uniform: 256 states of probability 1/256.
  const auto b = read_pomdpx(*rs).initial_belief();
  CHECK(b.size() == 256);
  CHECK(b.probability(0) == 1.0 / 256);
}

TEST_CASE("Cassandra files round-trip through POMDPX") {
  const sparse_pomdp tiger = read_pomdp(test::data_dir() / "tiger.pomdp");
  std::ostringstream out;
  write_pomdpx(tiger, out);
  const sparse_pomdp back = parse_pomdpx(out.str(), "tiger.pomdpx");
  require_same_model(tiger, back, 0.0);
  CHECK(back.metadata().state_names == tiger.metadata().state_names);
  for (const char* f : {"cassandra/4x3.95.POMDP", "pomdpfiles-jl/tiger-grid.POMDP", "sarsop/TagAvoid.pomdp",
                        "pomdpfiles-jl/aloha.30.POMDP"}) {
    const auto path = test::benchmark_file(std::string("pomdp/") + f);
    DTPLAN_SKIP_UNLESS(path, "benchmark files absent");
    const std::string file = f;
    CAPTURE(file);
    const sparse_pomdp m = read_pomdp(*path);
    std::ostringstream x;
    write_pomdpx(m, x);
    require_same_model(m, parse_pomdpx(x.str(), "w.pomdpx"), 1e-12);
  }
}

TEST_CASE("an MDP is written in the fully observable form and reads back as a POMDP that observes the state") {
  auto r = parse_cassandra("discount: 0.9 states: 3 actions: 2 start: 0 T: 0 identity T: 1 : * : 2 1 "
                           "T: 1 : 0 0.5 0.5 0 R: 1 : * : * : * -1 R: 0 : 2 : * : * 5");
  const sparse_mdp mdp = std::get<sparse_mdp>(std::move(r.model));
  std::ostringstream out;
  write_pomdpx(mdp, out);
  CHECK(out.str().find("fullyObs=\"true\"") != std::string::npos);
  const sparse_pomdp p = parse_pomdpx(out.str(), "mdp.pomdpx");
  REQUIRE(p.num_states() == 3);
  REQUIRE(p.num_observations() == 3);  // one dummy value x the fully observed state
  for (action_index a = 0; a < 2; ++a)
    for (state_index s = 0; s < 3; ++s) {
      CHECK(o_of(p, a, s, s) == 1.0);
      CHECK(p.observation(a, s).size() == 1);
      CHECK(p.reward(s, a) == mdp.reward(s, a));
      for (state_index s2 = 0; s2 < 3; ++s2) CHECK(t_of(p.as_mdp(), s, a, s2) == t_of(mdp, s, a, s2));
    }
  CHECK(p.initial_belief()[0] == 1.0);
  // read_model picks the reader by extension.
  const auto path = std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / "io-mdp.pomdpx";
  write_pomdpx(mdp, path);
  CHECK(std::holds_alternative<sparse_pomdp>(read_model(path)));
}

TEST_CASE("malformed POMDPX files name the element and what was wrong") {
  // Each file's first line is "<!-- error: MESSAGE -->", the message after "<path>".
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::data_dir() / "bad")) {
    if (entry.path().extension() != ".pomdpx") continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    REQUIRE(first.rfind("<!-- error: ", 0) == 0);
    const std::string expected = entry.path().string() + first.substr(12, first.size() - 12 - 4);
    CAPTURE(entry.path().filename().string());
    std::string got = "no error";
    try {
      (void)read_pomdpx(entry.path());
    } catch (const error& e) {
      got = e.what();
    }
    CHECK(got == expected);
    ++checked;
  }
  CHECK(checked >= 10);
  CHECK(pomdpx_error("<pomdpx><Discount>0.9</Discount>").rfind("f.pomdpx:1: malformed XML", 0) == 0);
}

TEST_CASE("a factored POMDPX document reads without enumerating and writes back at its size, the same model") {
  struct expected {
    const char* file;
    std::size_t states, observed, hidden, observations, actions;
  };
  // Sizes from facts/sarsop.md (|O| as SARSOP counts it: the observation variables alone).
  const expected files[] = {{"Tiger.pomdpx", 2, 1, 2, 2, 3},
                            {"Hallway.pomdpx", 60, 1, 60, 21, 5},
                            {"TagAvoid.pomdpx", 870, 29, 30, 30, 5},
                            {"RockSample_7_8.pomdpx", 12800, 50, 256, 2, 13},
                            {"RockSample_11_11.pomdpx", 249856, 122, 2048, 2, 16}};
  for (const auto& f : files) {
    const auto path = test::benchmark_file(std::string("pomdp/sarsop-pomdpx/") + f.file);
    if (!path) {
      DTPLAN_PARTLY_ABSENT(f.file);
      continue;
    }
    const std::string file = f.file;
    CAPTURE(file);
    const factored_pomdpx doc = read_factored_pomdpx(*path);
    const auto z = sizes_of(doc);
    CHECK(z.states == f.states);
    CHECK(z.observed_states == f.observed);
    CHECK(z.hidden_states == f.hidden);
    CHECK(z.observations == f.observations);
    CHECK(z.actions == f.actions);
    std::ostringstream out;
    write_pomdpx(doc, out);
    const auto original = std::filesystem::file_size(*path);
    MESSAGE(file << ": " << original << " bytes read, " << out.str().size() << " written");
    CHECK(out.str().size() <= 2 * original);
    // The written document is the same model as the file, state for state (flattened only to compare).
    if (f.states <= 20000) {
      const auto again = parse_factored_pomdpx(out.str(), "written.pomdpx");
      require_same_model(flatten_pomdpx(again), read_pomdpx(*path), 0.0);
      // Observed variables make the slices: one per observed joint value, each of the hidden joint values.
      const auto slices = pomdpx_slices(doc);
      CHECK(slices.num_slices() == f.observed);
      for (const auto& m : slices.members) CHECK(m.size() == f.hidden);
    }
  }
}

TEST_CASE("a factored document keeps what the file wrote: names, NumValues, keywords, several action variables") {
  const std::string text = R"(<?xml version="1.0"?>
<pomdpx version="1.0"><Description>a &amp; b</Description><Discount>0.9</Discount>
<Variable>
  <StateVar vnamePrev="pos" vnameCurr="pos_next" fullyObs="true"><NumValues>2</NumValues></StateVar>
  <StateVar vnamePrev="c_0" vnameCurr="c_1"><ValueEnum>x y</ValueEnum></StateVar>
  <ObsVar vname="o"><ValueEnum>u v</ValueEnum></ObsVar>
  <ActionVar vname="left"><ValueEnum>l0 l1</ValueEnum></ActionVar>
  <ActionVar vname="right"><NumValues>3</NumValues></ActionVar>
  <RewardVar vname="r1"/><RewardVar vname="r2"/>
</Variable>
<InitialStateBelief>
  <CondProb><Var>pos</Var><Parent>null</Parent><Parameter><Entry><Instance>-</Instance><ProbTable>1 0</ProbTable></Entry></Parameter></CondProb>
  <CondProb><Var>c_0</Var><Parent>null</Parent><Parameter><Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction>
  <CondProb><Var>pos_next</Var><Parent>left pos</Parent><Parameter>
    <Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>
    <Entry><Instance>l1 s0 -</Instance><ProbTable>0.25 0.75</ProbTable></Entry></Parameter></CondProb>
  <CondProb><Var>c_1</Var><Parent>right c_0</Parent><Parameter>
    <Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>
    <Entry><Instance>a2 * -</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</StateTransitionFunction>
<ObsFunction>
  <CondProb><Var>o</Var><Parent>c_1</Parent><Parameter><Entry><Instance>- -</Instance><ProbTable>0.8 0.2 0.3 0.7</ProbTable></Entry></Parameter></CondProb>
</ObsFunction>
<RewardFunction>
  <Func><Var>r1</Var><Parent>left</Parent><Parameter><Entry><Instance>-</Instance><ValueTable>-1 2</ValueTable></Entry></Parameter></Func>
  <Func><Var>r2</Var><Parent>c_0</Parent><Parameter><Entry><Instance>y</Instance><ValueTable>5</ValueTable></Entry></Parameter></Func>
</RewardFunction>
</pomdpx>)";
  const auto doc = parse_factored_pomdpx(text, "kept.pomdpx");
  CHECK(doc.description == "a & b");
  REQUIRE(doc.states.size() == 2);
  CHECK(doc.states[0].prev() == "pos");
  CHECK(doc.states[0].curr() == "pos_next");
  CHECK(doc.states[0].numbered);
  CHECK(doc.states[0].observed);
  CHECK(doc.states[1].name == "c");
  REQUIRE(doc.actions.size() == 2);
  CHECK(doc.actions[1].values == std::vector<std::string>{"a0", "a1", "a2"});
  CHECK(doc.reward_variables == std::vector<std::string>{"r1", "r2"});
  CHECK(doc.initial[1].entries[0].keyword == "uniform");
  std::ostringstream out;
  write_pomdpx(doc, out);
  const std::string written = out.str();
  CHECK(written.find("vnamePrev=\"pos\" vnameCurr=\"pos_next\"") != std::string::npos);
  CHECK(written.find("<NumValues>3</NumValues>") != std::string::npos);
  CHECK(written.find("<ProbTable>identity</ProbTable>") != std::string::npos);
  CHECK(written.find("a &amp; b") != std::string::npos);
  // Written and read back: the same model as the text; 2 x 2 states, 2 x 3 joint actions.
  const auto m = flatten_pomdpx(parse_factored_pomdpx(written, "again.pomdpx"));
  require_same_model(m, parse_pomdpx(text, "kept.pomdpx"), 0.0);
  REQUIRE(m.num_states() == 4);
  REQUIRE(m.num_actions() == 6);
  // Joint action (left, right) = left * 3 + right; the reward sums r1 (of left) and r2 (c = y).
  CHECK(m.reward(1, 3) == 2.0 + 5.0);  // state (s0, y), action (l1, a0)
  CHECK(m.reward(0, 2) == -1.0);       // state (s0, x), action (l0, a2)
  // (l1, a2) from (s0, x): pos moves with 0.25 / 0.75, c becomes uniform.
  CHECK(t_of(m.as_mdp(), 0, 5, 0) == doctest::Approx(0.125));
  CHECK(t_of(m.as_mdp(), 0, 5, 3) == doctest::Approx(0.375));
  // A document composed in code is checked as a file is: a reward table with a keyword is refused.
  auto bad = doc;
  bad.rewards[0].entries[0] = {.instance = {"-"}, .values = {}, .keyword = "uniform"};
  CHECK_THROWS_WITH_AS((void)flatten_pomdpx(bad, "bad"), doctest::Contains("'uniform' in a <ValueTable>"), error);
}

TEST_CASE("io's one file reader: a POMDPX file kept gzip-compressed reads as itself, also named without .gz") {
  namespace fs = std::filesystem;
  DTPLAN_SKIP_UNLESS_BUILT(std::system("gzip --version > /dev/null 2>&1") == 0, "gzip absent");
  const fs::path d = fs::temp_directory_path() / "dtplan_io_gzip";
  fs::remove_all(d);
  fs::create_directories(d);
  const sparse_pomdp tiger = read_pomdp(test::data_dir() / "tiger.pomdp");
  write_pomdpx(tiger, d / "tiger.pomdpx");
  REQUIRE(std::system(("gzip -c '" + (d / "tiger.pomdpx").string() + "' > '" + (d / "packed.pomdpx.gz").string() + "'")
                          .c_str()) == 0);
  require_same_model(read_pomdpx(d / "packed.pomdpx.gz"), tiger, 0.0);
  require_same_model(read_pomdpx(d / "packed.pomdpx"), tiger, 0.0);  // only packed.pomdpx.gz exists
  CHECK_THROWS_WITH_AS((void)read_pomdpx(d / "absent.pomdpx"), doctest::Contains("cannot open the file"), error);
  fs::remove_all(d);
}
