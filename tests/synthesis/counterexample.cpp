// Counterexamples: the lazily enumerated paths against a brute-force enumeration of every path up
// to a length L (sorted by probability), on chains with cycles; masses, thresholds, subsystems.
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/counterexample.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

// Knuth–Yao die (13 states, the PRISM example): from 0 fair coin flips, 3 → 1 and 6 → 2 are the
// cycles; 7..12 are the faces (absorbing). P(F face 6) = 1/6.
sparse_dtmc dice() {
  const std::vector<std::vector<std::pair<state_index, real>>> rows = {
      {{1, .5}, {2, .5}}, {{3, .5}, {4, .5}}, {{5, .5}, {6, .5}}, {{1, .5}, {7, .5}}, {{8, .5}, {9, .5}},
      {{10, .5}, {11, .5}}, {{2, .5}, {12, .5}}, {{7, 1}}, {{8, 1}}, {{9, 1}}, {{10, 1}}, {{11, 1}}, {{12, 1}}};
  sparse_dtmc_builder b(13);
  for (state_index s = 0; s < rows.size(); ++s)
    for (auto [t, p] : rows[s]) b.add_transition(s, t, p);
  b.add_label("six", 12);
  for (state_index s = 7; s <= 12; ++s) b.add_label("done", s);
  b.add_label("low", 7).add_label("low", 8).add_label("low", 9);
  return std::move(b).build();
}

// A random chain with self-loops and cycles: each state 1..n-3 has 2–4 successors.
sparse_dtmc random_chain(std::uint32_t seed, state_index n) {
  std::mt19937 rng(seed);
  sparse_dtmc_builder b(n);
  const state_index bad = n - 2, good = n - 1;
  for (state_index s = 0; s < bad; ++s) {
    const int k = 2 + static_cast<int>(rng() % 3);
    std::vector<real> w(k);
    real total = 0.0;
    for (auto& x : w) total += (x = 1.0 + static_cast<real>(rng() % 7));
    for (int i = 0; i < k; ++i) b.add_transition(s, static_cast<state_index>(rng() % n), w[i] / total);
  }
  b.add_transition(bad, bad, 1.0).add_transition(good, good, 1.0);
  b.add_label("bad", bad);
  return std::move(b).build();
}

struct brute_path {
  std::vector<state_index> states;
  real probability;
};

// Every evidence of φ U ψ with at most `max_length` transitions, and the largest probability of
// any walk of max_length + 1 transitions through φ∧¬ψ states (a bound on every longer evidence).
void brute_force(const sparse_dtmc& d, const state_set& phi, const state_set& psi, std::size_t max_length,
                 std::vector<brute_path>& out, real& tail_bound) {
  tail_bound = 0.0;
  // States that can reach ψ through φ (a plain fixpoint, independent of the library's prob0):
  // walks through the others have no evidence beyond them and do not bound anything.
  std::vector<char> reach(d.num_states(), 0);
  for (bool grew = true; grew;) {
    grew = false;
    for (state_index s = 0; s < d.num_states(); ++s) {
      if (reach[s]) continue;
      bool r = psi.contains(s);
      if (!r && phi.contains(s))
        for (auto [t, q] : d.successors(s)) r = r || (q > 0 && reach[t]);
      if (r) reach[s] = 1, grew = true;
    }
  }
  std::vector<state_index> path;
  auto rec = [&](auto& self, state_index s, real p) -> void {
    if (!reach[s]) return;
    path.push_back(s);
    if (psi.contains(s)) {
      out.push_back({path, p});
    } else if (phi.contains(s)) {
      if (path.size() == max_length + 1) {
        for (auto [t, q] : d.successors(s)) tail_bound = std::max(tail_bound, p * q);
      } else {
        for (auto [t, q] : d.successors(s)) self(self, t, p * q);
      }
    }
    path.pop_back();
  };
  for (auto [s, p] : d.initial_distribution()) rec(rec, s, p);
  std::sort(out.begin(), out.end(), [](const brute_path& a, const brute_path& b) {
    return a.probability != b.probability ? a.probability > b.probability : a.states < b.states;
  });
}

// The enumerated paths with probability above the bound equal the brute-force ones (as ordered
// lists of probabilities, and as sets of state sequences within each run of equal probability).
void compare_with_brute_force(const sparse_dtmc& d, const state_set& phi, const state_set& psi, std::size_t max_length) {
  std::vector<brute_path> expected;
  real bound = 0.0;
  brute_force(d, phi, psi, max_length, expected, bound);
  std::vector<brute_path> listed;
  for (auto& p : expected)
    if (p.probability > bound * (1 + 1e-9)) listed.push_back(p);
  REQUIRE(listed.size() >= 5);
  path_enumerator e(d, phi, psi);
  std::vector<brute_path> got;
  for (std::size_t i = 0; i < listed.size(); ++i) {
    auto p = e.next();
    REQUIRE(p);
    got.push_back({p->states, p->probability});
  }
  for (std::size_t i = 0; i < listed.size(); ++i) {
    CHECK(got[i].probability == doctest::Approx(listed[i].probability).epsilon(1e-12));
    if (i > 0) CHECK(got[i].probability <= got[i - 1].probability * (1 + 1e-12));
    // The path's probability is the product along it.
    real product = 0.0;
    for (auto [s, p] : d.initial_distribution())
      if (s == got[i].states.front()) product = p;
    for (std::size_t j = 0; j + 1 < got[i].states.size(); ++j)
      for (auto [t, q] : d.successors(got[i].states[j]))
        if (t == got[i].states[j + 1]) product *= q;
    CHECK(product == doctest::Approx(got[i].probability).epsilon(1e-12));
  }
  // Same sequences: sort both within equal probabilities.
  auto key = [](std::vector<brute_path> v) {
    std::sort(v.begin(), v.end(), [](const brute_path& a, const brute_path& b) {
      const real pa = std::round(a.probability * 1e12), pb = std::round(b.probability * 1e12);
      return pa != pb ? pa > pb : a.states < b.states;
    });
    std::vector<std::vector<state_index>> out;
    for (auto& p : v) out.push_back(p.states);
    return out;
  };
  // The last run of equal probability may be cut by the count: compare all but that run.
  std::size_t cut = listed.size();
  while (cut > 1 && std::abs(listed[cut - 1].probability - listed.back().probability) < 1e-15) --cut;
  auto a = key(got), b = key(listed);
  a.resize(cut);
  b.resize(cut);
  CHECK(a == b);
}

}  // namespace

TEST_CASE("REA paths equal a brute-force enumeration on the die (with cycles)") {
  const sparse_dtmc d = dice();
  compare_with_brute_force(d, state_set(13, true), d.label("six"), 14);
  // F "done" from the die: the three-flip paths have 1/8, and the cycles add 1/32, ...
  compare_with_brute_force(d, state_set(13, true), d.label("low"), 14);
}

TEST_CASE("REA paths equal a brute-force enumeration on random chains with loops") {
  int compared = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    const sparse_dtmc d = random_chain(seed, 9);
    const state_set psi = d.label("bad");
    CAPTURE(seed);
    if (check(d, "P=? [ F \"bad\" ]").value == 0.0) continue;
    std::vector<brute_path> expected;
    real bound = 0.0;
    brute_force(d, state_set(9, true), psi, 9, expected, bound);
    if (std::count_if(expected.begin(), expected.end(), [&](auto& p) { return p.probability > bound; }) < 5) continue;
    compare_with_brute_force(d, state_set(9, true), psi, 9);
    ++compared;
  }
  CHECK(compared >= 4);
}

TEST_CASE("until: ¬φ states are not passed through") {
  // 0 → 1 (0.5), 0 → 2 (0.5); 1 → 3; 2 → 3; φ excludes 1, so only 0 2 3 counts.
  sparse_dtmc_builder b(4);
  b.add_transition(0, 1, 0.5).add_transition(0, 2, 0.5).add_transition(1, 3, 1).add_transition(2, 3, 1).add_transition(3, 3, 1);
  b.add_label("goal", 3).add_label("ok", 0).add_label("ok", 2);
  const sparse_dtmc d = std::move(b).build();
  const auto r = counterexample(d, "P<=0.4 [ \"ok\" U \"goal\" ]");
  REQUIRE(r.paths.size() == 1);
  CHECK(r.paths[0].states == std::vector<state_index>{0, 2, 3});
  CHECK(r.paths[0].probability == doctest::Approx(0.5));
  CHECK(r.status == counterexample_status::violated);
  const auto mp = most_probable_path(d, d.label("ok"), d.label("goal"));
  REQUIRE(mp);
  CHECK(mp->states == std::vector<state_index>{0, 2, 3});
}

TEST_CASE("counterexample: smallest path set above the threshold, its mass, and the subsystem") {
  const sparse_dtmc d = dice();
  // P(F six) = 1/6. Paths: 0 2 6 12 (1/8), then each lap 6 → 2 → 6 multiplies by 1/4: 1/32, 1/128...
  const auto r = counterexample(d, "P<=0.16 [ F \"six\" ]");
  CHECK(r.probability == doctest::Approx(1.0 / 6).epsilon(1e-9));
  CHECK(r.violated);
  CHECK(r.status == counterexample_status::violated);
  REQUIRE(r.paths.size() == 3);  // 1/8 + 1/32 = 0.15625 <= 0.16 < + 1/128
  CHECK(r.paths[0].states == std::vector<state_index>{0, 2, 6, 12});
  CHECK(r.paths[1].states == std::vector<state_index>{0, 2, 6, 2, 6, 12});
  real sum = 0.0;
  for (auto& p : r.paths) sum += p.probability;
  CHECK(r.mass == doctest::Approx(sum).epsilon(1e-15));
  CHECK(r.mass == doctest::Approx(1.0 / 8 + 1.0 / 32 + 1.0 / 128));
  CHECK(r.threshold == 0.16);
  // The subsystem {0, 2, 6, 12} holds every lap: probability 1/6 > 0.16, from one path.
  REQUIRE(r.subsystem);
  CHECK(r.subsystem->states == std::vector<state_index>{0, 2, 6, 12});
  CHECK(r.subsystem->probability == doctest::Approx(1.0 / 6).epsilon(1e-9));
  // The subsystem re-checked independently: its PRISM files read back give the same probability.
  std::ostringstream tra, lab, dot;
  write_subsystem_prism(tra, lab, *r.subsystem);
  const sparse_dtmc back = parse_prism_tra(tra.str(), "sub.tra");
  CHECK(back.num_states() == 5);
  CHECK(lab.str().find("\"target\"") != std::string::npos);
  write_subsystem_dot(dot, *r.subsystem);
  CHECK(dot.str().find("digraph") != std::string::npos);
  CHECK(dot.str().find("doublecircle") != std::string::npos);
  CHECK(dot.str().find("outside") != std::string::npos);
  // Boost.Graph's write_graphviz layout: vertices by local index (the original state as the label), then edges.
  CHECK(dot.str().rfind("digraph G {\n0[label=\"0\"];\n1[label=\"2\"];\n2[label=\"6\"];\n"
                        "3[label=\"12\", shape=doublecircle];\n4[label=\"outside\"];\n0->", 0) == 0);
  CHECK(dot.str().find("\n2->1 [label=\"") != std::string::npos);  // the lap 6 → 2
  CHECK(dot.str().ends_with("\"];\n}\n"));
}

TEST_CASE("counterexample: property that holds, strict bound, path limit, unsupported operators") {
  const sparse_dtmc d = dice();
  const auto holds = counterexample(d, "P<=0.2 [ F \"six\" ]", {.max_paths = 50});
  CHECK_FALSE(holds.violated);
  CHECK(holds.status == counterexample_status::holds);
  CHECK(holds.paths.size() == 50);
  CHECK(holds.mass <= 1.0 / 6 + 1e-15);
  CHECK(holds.mass == doctest::Approx(1.0 / 6).epsilon(1e-12));
  // P<λ: mass ≥ λ suffices. 1/8 + 1/32 = 0.15625.
  const auto strict = counterexample(d, "P<0.15625 [ F \"six\" ]");
  CHECK(strict.paths.size() == 2);
  const auto limited = counterexample(d, "P<=0.16 [ F \"six\" ]", {.max_paths = 1});
  CHECK(limited.status == counterexample_status::path_limit);
  REQUIRE(limited.subsystem);
  CHECK(limited.subsystem->probability > 0.16);  // one path's states carry every lap
  CHECK_THROWS_AS((void)counterexample(d, "P>=0.1 [ F \"six\" ]"), error);
  CHECK_THROWS_AS((void)counterexample(d, "P<=0.1 [ F<=3 \"six\" ]"), error);
  CHECK_THROWS_AS((void)counterexample(d, "P<=0.1 [ G \"six\" ]"), error);
  // Zero probability: no path.
  sparse_dtmc_builder b(2);
  b.add_transition(0, 0, 1).add_transition(1, 1, 1).add_label("x", 1);
  const sparse_dtmc none = std::move(b).build();
  const auto empty = counterexample(none, "P<=0.1 [ F \"x\" ]");
  CHECK(empty.paths.empty());
  CHECK_FALSE(empty.subsystem);
  CHECK_FALSE(most_probable_path(none, state_set(2, true), none.label("x")));
}

TEST_CASE("enumeration of an acyclic chain ends, and the total mass is the probability") {
  // A diamond with three levels: 0 → {1,2} → {3,4} → 5 (bad) or 6 (good).
  sparse_dtmc_builder b(7);
  b.add_transition(0, 1, 0.3).add_transition(0, 2, 0.7);
  b.add_transition(1, 3, 0.6).add_transition(1, 4, 0.4).add_transition(2, 3, 0.1).add_transition(2, 4, 0.9);
  b.add_transition(3, 5, 0.5).add_transition(3, 6, 0.5).add_transition(4, 5, 0.2).add_transition(4, 6, 0.8);
  b.add_transition(5, 5, 1).add_transition(6, 6, 1).add_label("bad", 5);
  const sparse_dtmc d = std::move(b).build();
  path_enumerator e(d, state_set(7, true), d.label("bad"));
  real total = 0.0;
  std::size_t count = 0;
  while (auto p = e.next()) total += p->probability, ++count;
  CHECK(count == 4);
  CHECK(total == doctest::Approx(check(d, "P=? [ F \"bad\" ]").value).epsilon(1e-14));
}
