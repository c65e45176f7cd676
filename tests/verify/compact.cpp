// Interval iteration over a compact (float, rounded-down) copy of the checker's equation system: its
// bounds hold for the chain as read (closed forms, hand-solved chains with probabilities float cannot
// hold, the double engine), and when rounding keeps them from closing the status says so.
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/verify.hpp>
#include <dtplan/verify/engine/compact_fixpoint_system.hpp>
#include <dtplan/verify/engine/compact_interval_iteration.hpp>

#include "../cli_support.hpp"
#include "../support.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace dtplan;

namespace {
const verify_options float_storage{.storage = storage_precision::float_precision};

// Gambler's ruin on 0..n: from 0 < i < n up with `up`, down with `down`, stay otherwise; 0 and n absorbing.
sparse_dtmc gamblers_ruin(state_index n, real up, real down, state_index start) {
  sparse_dtmc_builder b(n + 1);
  b.add_transition(0, 0, 1.0).add_transition(n, n, 1.0);
  for (state_index i = 1; i < n; ++i) {
    b.add_transition(i, i + 1, up).add_transition(i, i - 1, down);
    if (up + down < 1.0) b.add_transition(i, i, 1.0 - up - down);
  }
  b.add_label("win", n).add_label("ruin", 0);
  b.set_initial_distribution(sparse_distribution::point(start));
  return std::move(b).build();
}

// P_i(F win) = (1 − rⁱ)/(1 − rⁿ), r = down/up ≠ 1 (in long double, far below the tolerances used).
real ruin_closed_form(state_index n, real up, real down, state_index i) {
  const long double r = static_cast<long double>(down) / static_cast<long double>(up);
  return static_cast<real>((1.0L - std::pow(r, static_cast<long double>(i))) / (1.0L - std::pow(r, static_cast<long double>(n))));
}

// Every state's interval holds `exact[s]` (up to the rounding of the closed form itself).
void check_brackets(const check_result& r, const std::vector<real>& exact, real slack = 1e-15) {
  REQUIRE(r.lower.size() == exact.size());
  for (std::size_t s = 0; s < exact.size(); ++s) {
    CAPTURE(s);
    CAPTURE(exact[s]);
    CHECK(r.lower[s] <= exact[s] + slack);
    CHECK(r.upper[s] >= exact[s] - slack);
  }
}

// A random chain: `absorbing` states every `stride`-th (labelled "target" or "bad" in turn), the others with
// `successors` random successors and random weights (almost never float numbers).
sparse_dtmc random_chain(state_index n, int successors, state_index stride, std::uint64_t seed) {
  auto next = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return seed >> 11;
  };
  sparse_dtmc_builder b(n);
  for (state_index s = 0; s < n; ++s) {
    if (s % stride == 0) {
      b.add_transition(s, s, 1.0).add_label((s / stride) % 2 == 0 ? "target" : "bad", s);
      continue;
    }
    std::vector<real> w(static_cast<std::size_t>(successors));
    real sum = 0.0;
    for (real& x : w) sum += x = 1.0 + static_cast<real>(next() % 1000);
    for (int k = 0; k < successors; ++k)
      b.add_transition(s, static_cast<state_index>(next() % n), w[static_cast<std::size_t>(k)] / sum);
  }
  b.set_initial_distribution(sparse_distribution::point(1));
  return std::move(b).build();
}
}  // namespace

TEST_CASE("compact_fixpoint_system: entries rounded down, deficits bracketing what rounding removed") {
  engine::fixpoint_system m;
  m.global = {0, 1, 2};
  m.offsets = {0, 2, 4, 5};
  m.columns = {1, 2, 0, 2, 2};
  m.values = {1.0 / 3, 0.1, 0.5, 0.25, 2.0 / 3};  // 1/3, 0.1, 2/3 are not floats; 0.5 and 0.25 are
  m.b = {0.2, 0.25, 1.0 / 3};
  m.components = {0, 2, 3};
  const engine::compact_fixpoint_system<> c(m);
  REQUIRE(c.size() == 3);
  REQUIRE(c.num_entries() == 5);
  for (std::size_t e = 0; e < m.values.size(); ++e) {
    CAPTURE(e);
    const real stored = static_cast<real>(c.values()[e]);
    CHECK(stored <= m.values[e]);
    // The largest float not above the entry: the next float up exceeds it.
    CHECK(static_cast<real>(std::nextafter(c.values()[e], 2.0f)) > m.values[e]);
  }
  // Row 1's entries are floats: nothing removed, nothing added.
  CHECK(c.deficit_lo()[1] == 0.0f);
  CHECK(c.deficit_hi()[1] == 0.0f);
  for (std::size_t i : {0u, 2u}) {
    CAPTURE(i);
    real removed = 0.0;
    for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) removed += m.values[e] - static_cast<real>(c.values()[e]);
    CHECK(removed > 0.0);
    CHECK(static_cast<real>(c.deficit_lo()[i]) <= removed);
    CHECK(static_cast<real>(c.deficit_hi()[i]) >= removed);
    CHECK(static_cast<real>(c.deficit_hi()[i]) <= removed * (1.0 + 1e-6));  // one float step, not more
  }
  CHECK(c.b()[2] == 1.0 / 3);  // b stays double
  CHECK(c.components().size() == 3);
  // 8 bytes per non-zero, 20 per row (offset, b, two deficits), one offset more.
  CHECK(c.memory_bytes() == 5 * 8 + 3 * 20 + 4);
}

TEST_CASE("compact_fixpoint_system: offsets too narrow for the non-zeros are refused with the count") {
  engine::fixpoint_system m;
  m.global = {0};
  m.offsets = {0, 300};
  m.columns.assign(300, 0);
  m.values.assign(300, 1.0 / 600);
  m.b = {0.5};
  m.components = {0, 1};
  CHECK_THROWS_WITH_AS((engine::compact_fixpoint_system<float, std::uint8_t>(m)),
                       doctest::Contains("expected at most 255 non-zeros, found 300"), error);
  m.values[7] = -0.1;
  CHECK_THROWS_WITH_AS((engine::compact_fixpoint_system<>(m)), doctest::Contains("found -0.1"), error);
}

TEST_CASE("compact interval iteration: a gambler's ruin with probabilities float cannot hold, against its closed form") {
  // up 0.4, down 0.45, stay 0.15: none is a float, so every row of the copy loses mass.
  constexpr state_index n = 30;
  constexpr real up = 0.4, down = 0.45;
  const sparse_dtmc d = gamblers_ruin(n, up, down, 10);
  std::vector<real> exact(n + 1);
  for (state_index i = 0; i <= n; ++i) exact[i] = ruin_closed_form(n, up, down, i);
  {
    const check_result f = check(d, "P=? [ F \"win\" ]", float_storage);
    CHECK(f.status == check_status::converged);
    CHECK(f.error_bound <= 1e-6);
    CHECK(std::abs(f.value - exact[10]) <= f.error_bound + 1e-15);
    check_brackets(f, exact);
    // The double engine on the same chain: the same answer within both bounds.
    const check_result g = check(d, "P=? [ F \"win\" ]");
    CHECK(std::abs(f.value - g.value) <= f.error_bound + g.error_bound);
  }
  {
    // ~200 steps in the component and 2⁻²⁴ lost per entry: about 1e-7 is as close as float storage gets
    // here. At 1e-9 the double engine converges and the float one says it did not, with sound bounds.
    verify_options o = float_storage;
    o.precision = 1e-9;
    const check_result f = check(d, "P=? [ F \"win\" ]", o);
    CHECK(f.status == check_status::iteration_limit);
    CHECK(f.error_bound > 1e-9);
    CHECK(f.error_bound < 1e-6);
    check_brackets(f, exact);
    CHECK(check(d, "P=? [ F \"win\" ]", {.precision = 1e-9}).status == check_status::converged);
  }
  // G and U reach the same engine: P(G !ruin) = P(F win); P(!ruin U win) = P(F win).
  const check_result g = check(d, "P=? [ G !\"ruin\" ]", float_storage);
  CHECK(g.status == check_status::converged);
  CHECK(std::abs(g.value - exact[10]) <= g.error_bound + 1e-15);
  const check_result u = check(d, "P=? [ !\"ruin\" U \"win\" ]", float_storage);
  CHECK(std::abs(u.value - exact[10]) <= u.error_bound + 1e-15);
}

TEST_CASE("compact interval iteration: the biased walk with 1/3 and 2/3 (1/7, 3/7), reported as bracketing them") {
  // From 1 and 2 up with 1/3, down with 2/3 (as check.cpp's walk): P_1(F top) = 1/7, P_2 = 3/7.
  sparse_dtmc_builder b(4);
  b.add_transition(0, 0, 1.0).add_transition(3, 3, 1.0);
  b.add_transition(1, 0, 2.0 / 3).add_transition(1, 2, 1.0 / 3);
  b.add_transition(2, 1, 2.0 / 3).add_transition(2, 3, 1.0 / 3);
  b.add_label("top", 3);
  b.set_initial_distribution(sparse_distribution::point(1));
  const sparse_dtmc d = std::move(b).build();
  for (real precision : {1e-6, 1e-10, 1e-13}) {
    CAPTURE(precision);
    verify_options o = float_storage;
    o.precision = precision;
    const check_result f = check(d, "P=? [ F \"top\" ]", o);
    CHECK(f.error_bound <= precision);
    CHECK(f.status == check_status::converged);
    check_brackets(f, {0.0, 1.0 / 7, 3.0 / 7, 1.0});
  }
  // A bound 2e-9 below 1/7, inside the interval at the default precision, is decided by refinement.
  const check_result bound = check(d, "P>=0.142857141 [ F \"top\" ]", float_storage);
  CHECK(bound.holds);
  CHECK_FALSE(bound.undecided);
}

TEST_CASE("compact interval iteration: random chains agree with the double engine, per state") {
  const sparse_dtmc d = random_chain(5000, 6, 40, 42);
  for (const char* property : {"P=? [ F \"target\" ]", "P=? [ !\"bad\" U \"target\" ]", "P=? [ G !\"bad\" ]"}) {
    CAPTURE(property);
    const check_result f = check(d, property, float_storage);
    const check_result g = check(d, property);
    CHECK(f.status == check_status::converged);
    CHECK(g.status == check_status::converged);
    REQUIRE(f.lower.size() == g.lower.size());
    std::size_t apart = 0;
    for (std::size_t s = 0; s < f.lower.size(); ++s)
      if (f.lower[s] > g.upper[s] || g.lower[s] > f.upper[s]) ++apart;  // disjoint intervals: one is unsound
    CHECK(apart == 0);
    CHECK(std::abs(f.value - g.value) <= f.error_bound + g.error_bound);
  }
}

TEST_CASE("compact interval iteration: a slow-mixing chain at a tiny precision ends iteration_limit, still sound") {
  // The fair walk on 0..100 (up and down 0.3, stay 0.4: the rows sum to one exactly, so P_i(F win) = i/100
  // for the chain as read). About 4,000 steps on average in one component: float's 2⁻²⁴ per step, times the
  // spread of the values over a row, leaves the bounds ~1e-6 apart, far above 2·1e-10.
  constexpr state_index n = 100;
  const sparse_dtmc d = gamblers_ruin(n, 0.3, 0.3, 50);
  std::vector<real> exact(n + 1);
  for (state_index i = 0; i <= n; ++i) exact[i] = static_cast<real>(i) / n;
  // Double storage certifies that precision: it is the rounding that stops the float engine.
  const check_result g = check(d, "P=? [ F \"win\" ]", {.precision = 1e-10});
  CHECK(g.status == check_status::converged);
  check_brackets(g, exact, 1e-14);

  verify_options o = float_storage;
  o.precision = 1e-10;
  const check_result f = check(d, "P=? [ F \"win\" ]", o);
  CHECK(f.status == check_status::iteration_limit);
  CHECK(f.error_bound > 1e-10);  // reported wider than asked, not hidden
  CHECK(f.error_bound < 1e-4);   // but the iteration went on to the floor
  CHECK(f.iterations < 10'000'000);  // stopped when the sweeps stopped moving, not at max_iterations
  check_brackets(f, exact, 1e-14);
  CHECK(std::abs(f.value - 0.5) <= f.error_bound + 1e-14);
  // At a precision above the floor the same chain converges in float.
  o.precision = 1e-4;
  const check_result coarse = check(d, "P=? [ F \"win\" ]", o);
  CHECK(coarse.status == check_status::converged);
  check_brackets(coarse, exact, 1e-14);
}

TEST_CASE("compact interval iteration: an iteration limit keeps the bounds sound, rewards and LU as before") {
  constexpr state_index n = 30;
  const sparse_dtmc d = gamblers_ruin(n, 0.4, 0.45, 10);
  std::vector<real> exact(n + 1);
  for (state_index i = 0; i <= n; ++i) exact[i] = ruin_closed_form(n, 0.4, 0.45, i);
  verify_options o = float_storage;
  o.max_iterations = 3;
  const check_result f = check(d, "P=? [ F \"win\" ]", o);
  CHECK(f.status == check_status::iteration_limit);
  CHECK(f.error_bound > 1e-2);
  check_brackets(f, exact);
  // Expected rewards are solved in double whatever the storage: the same numbers.
  sparse_dtmc_builder b(4);
  b.add_transition(0, 0, 1.0).add_transition(3, 3, 1.0);
  b.add_transition(1, 0, 2.0 / 3).add_transition(1, 2, 1.0 / 3);
  b.add_transition(2, 1, 2.0 / 3).add_transition(2, 3, 1.0 / 3);
  b.add_label("end", 0).add_label("end", 3);
  b.set_state_reward(1, 1.0).set_state_reward(2, 1.0);
  b.set_initial_distribution(sparse_distribution::point(1));
  const sparse_dtmc w = std::move(b).build();
  const check_result rf = check(w, "R=? [ F \"end\" ]", float_storage);
  const check_result rd = check(w, "R=? [ F \"end\" ]");
  CHECK(rf.value == rd.value);
  CHECK(std::abs(rf.value - 12.0 / 7) <= rf.error_bound + 1e-15);
  // Sparse LU factorises the chain as read: float storage is refused there, not ignored.
  CHECK_THROWS_WITH_AS(check(d, "P=? [ F \"win\" ]",
                             {.method = solution_method::sparse_lu, .storage = storage_precision::float_precision}),
                       doctest::Contains("float storage is interval iteration's"), error);
}

TEST_CASE("dtplan check --storage: float bounds hold for the chain as read, a bad value is exit 2") {
  DTPLAN_SKIP_UNLESS_BUILT(std::filesystem::exists(dtplan::test::tool()), "the dtplan tool is not built");
  using dtplan::test::quoted;
  using dtplan::test::run;
  // The biased walk with 1/3 and 2/3 written as PRISM reads it: P_1(F "top") = 1/7.
  const auto dir = std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / "verify_compact";
  std::filesystem::create_directories(dir);
  {
    std::FILE* tra = std::fopen((dir / "walk.tra").c_str(), "w");
    REQUIRE(tra != nullptr);
    std::fputs("4 6\n0 0 1\n1 0 0.6666666666666666\n1 2 0.3333333333333334\n2 1 0.6666666666666666\n"
               "2 3 0.3333333333333334\n3 3 1\n",
               tra);
    std::fclose(tra);
    std::FILE* lab = std::fopen((dir / "walk.lab").c_str(), "w");
    REQUIRE(lab != nullptr);
    std::fputs("0=\"init\" 1=\"top\"\n1: 0\n3: 1\n", lab);
    std::fclose(lab);
  }
  const std::string files = quoted(dir / "walk.tra") + " " + quoted(dir / "walk.lab");
  const dtplan::test::run_result f = run("check " + files + " 'P=? [ F \"top\" ]' --storage float --precision 1e-10 --json");
  REQUIRE(f.status == 0);
  const auto j = nlohmann::json::parse(f.out);
  CHECK(j["storage"] == "float");
  CHECK(j["status"] == "converged");
  CHECK(j["method"] == "interval_iteration");
  CHECK(std::abs(j["value"].get<double>() - 1.0 / 7) <= j["error_bound"].get<double>() + 1e-15);
  const dtplan::test::run_result d = run("check " + files + " 'P=? [ F \"top\" ]' --json");
  REQUIRE(d.status == 0);
  CHECK(nlohmann::json::parse(d.out)["storage"] == "double");
  CHECK(run("check " + files + " 'P>=0.14 [ F \"top\" ]' --storage float").status == 0);
  CHECK(run("check " + files + " 'P>=0.15 [ F \"top\" ]' --storage float").status == 1);
  CHECK(run("check " + files + " 'P=? [ F \"top\" ]' --storage half").status == 2);
  CHECK(run("check " + files + " 'P=? [ F \"top\" ]' --storage float --exact").status == 2);
  CHECK(dtplan::test::shell_output(dtplan::test::tool().string() + " check " + files +
                                   " 'P=? [ F \"top\" ]' --storage half")
            .find("expected double or float, found half") != std::string::npos);
}
