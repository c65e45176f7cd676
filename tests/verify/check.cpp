// PCTL checking on hand-solved chains (every operator), the policy-induced DTMC as a
// Boost.Graph adapter, prob0/prob1, and the soundness of the stated error bounds.
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify.hpp>

#include <doctest/doctest.h>

#include <boost/graph/graph_concepts.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace dtplan;

namespace {
// Biased walk on 0..3: from 1 and 2 up with 1/3, down with 2/3; 0 and 3 absorbing.
// With r = q/p = 2: P_i(F top) = (1 − rⁱ)/(1 − r³): 1/7 from 1, 3/7 from 2.
// Expected steps to absorption: E_1 = 12/7, E_2 = 15/7.
sparse_dtmc walk(state_index start = 1) {
  sparse_dtmc_builder b(4);
  b.add_transition(0, 0, 1.0).add_transition(3, 3, 1.0);
  b.add_transition(1, 0, 2.0 / 3).add_transition(1, 2, 1.0 / 3);
  b.add_transition(2, 1, 2.0 / 3).add_transition(2, 3, 1.0 / 3);
  b.add_label("top", 3).add_label("bottom", 0).add_label("two", 2).add_label("end", 0).add_label("end", 3);
  b.set_state_reward(1, 1.0).set_state_reward(2, 1.0);
  b.set_initial_distribution(sparse_distribution::point(start));
  return std::move(b).build();
}

// Knuth–Yao die with a transition reward of 1 on every coin flip (states 0–6), as PRISM exports it.
sparse_dtmc dice_with_transition_rewards() {
  const std::vector<std::vector<std::pair<state_index, real>>> rows = {
      {{1, .5}, {2, .5}}, {{3, .5}, {4, .5}}, {{5, .5}, {6, .5}}, {{1, .5}, {7, .5}}, {{8, .5}, {9, .5}},
      {{10, .5}, {11, .5}}, {{2, .5}, {12, .5}}, {{7, 1}}, {{8, 1}}, {{9, 1}}, {{10, 1}}, {{11, 1}}, {{12, 1}}};
  std::vector<nnz_index> offsets{0};
  std::vector<state_index> columns;
  std::vector<real> probabilities, trew;
  for (std::size_t s = 0; s < rows.size(); ++s) {
    for (auto [t, p] : rows[s]) {
      columns.push_back(t);
      probabilities.push_back(p);
      trew.push_back(s <= 6 ? 1.0 : 0.0);
    }
    offsets.push_back(columns.size());
  }
  state_set target(13), done(13), init(13);
  target.insert(12);
  for (state_index s = 7; s <= 12; ++s) done.insert(s);
  init.insert(0);
  return sparse_dtmc(13, offsets, columns, probabilities, sparse_distribution::point(0),
                     {{"init", init}, {"target", target}, {"done", done}}, {}, trew);
}

bool within(const check_result& r, real exact) {
  return std::abs(r.value - exact) <= r.error_bound + 1e-15;
}
}  // namespace

TEST_CASE("check: unbounded until, F and G on a cyclic chain, with a sound error bound") {
  const sparse_dtmc d = walk();
  const check_result f = check(d, "P=? [ F \"top\" ]");
  CHECK(f.is_query);
  CHECK(f.value == doctest::Approx(1.0 / 7).epsilon(1e-6));
  CHECK(within(f, 1.0 / 7));
  CHECK(f.error_bound <= 1e-6);
  CHECK(f.status == check_status::converged);
  CHECK(f.values[2] == doctest::Approx(3.0 / 7).epsilon(1e-6));
  CHECK(f.values[0] == 0.0);  // prob0: exact
  CHECK(f.values[3] == 1.0);  // prob1: exact
  for (state_index s = 0; s < 4; ++s) CHECK(f.lower[s] <= f.upper[s]);
  CHECK(f.lower[1] <= 1.0 / 7);
  CHECK(f.upper[1] >= 1.0 / 7);

  // Tighter precision: the bound shrinks and stays honest.
  const check_result tight = check(d, "P=? [ F \"top\" ]", {.precision = 1e-12});
  CHECK(tight.error_bound <= 1e-12);
  CHECK(within(tight, 1.0 / 7));
  CHECK(tight.iterations > f.iterations);

  // G: P(G !bottom) = P(never reach 0) = P(F top) from 1.
  const check_result g = check(d, "P=? [ G !\"bottom\" ]", {.precision = 1e-10});
  CHECK(within(g, 1.0 / 7));
  // U: P(!two U top) = 0 from 1 (every way up passes state 2).
  CHECK(check(d, "P=? [ !\"two\" U \"top\" ]").value == 0.0);
  // P(true U top) == P(F top)
  CHECK(check(d, "P=? [ true U \"top\" ]", {.precision = 1e-10}).value == doctest::Approx(1.0 / 7).epsilon(1e-9));
}

TEST_CASE("check: bounded operators and next are exact") {
  const sparse_dtmc d = walk();
  // F<=2 top from 1: 1→2→3 = 1/9; F<=3 adds nothing (3 is two steps from 1, the next chance is at step 4).
  CHECK(check(d, "P=? [ F<=2 \"top\" ]").value == doctest::Approx(1.0 / 9).epsilon(1e-15));
  CHECK(check(d, "P=? [ F<=3 \"top\" ]").value == doctest::Approx(1.0 / 9).epsilon(1e-15));
  // Step 4: 1→2→1→2→3 adds (1/3)(2/3)(1/3)(1/3) = 2/81.
  CHECK(check(d, "P=? [ F<=4 \"top\" ]").value == doctest::Approx(1.0 / 9 + 2.0 / 81).epsilon(1e-15));
  CHECK(check(d, "P=? [ F<5 \"top\" ]").value == doctest::Approx(1.0 / 9 + 2.0 / 81).epsilon(1e-15));
  CHECK(check(d, "P=? [ F<=0 \"top\" ]").value == 0.0);
  const check_result b = check(d, "P=? [ \"two\" U<=1 \"top\" ]");
  CHECK(b.status == check_status::exact);
  CHECK(b.error_bound == 0.0);
  CHECK(b.values[2] == doctest::Approx(1.0 / 3).epsilon(1e-15));
  CHECK(b.values[1] == 0.0);
  // G<=2 !bottom from 1: stays away from 0 for two steps: 1→2 (1/3) then 2→1 or 2→3 (1) = 1/3.
  CHECK(check(d, "P=? [ G<=2 !\"bottom\" ]").value == doctest::Approx(1.0 / 3).epsilon(1e-15));
  // X
  const check_result x = check(d, "P=? [ X \"top\" ]");
  CHECK(x.values[2] == doctest::Approx(1.0 / 3).epsilon(1e-15));
  CHECK(x.values[1] == 0.0);
  CHECK(x.values[3] == 1.0);
}

TEST_CASE("check: expected rewards, cumulative and instantaneous") {
  const sparse_dtmc d = walk();
  const check_result e = check(d, "R=? [ F \"end\" ]", {.precision = 1e-9});
  CHECK(within(e, 12.0 / 7));
  CHECK(e.values[2] == doctest::Approx(15.0 / 7).epsilon(1e-8));
  CHECK(e.values[0] == 0.0);
  // The top is not reached almost surely from 1: infinite, as PRISM says.
  const check_result inf = check(d, "R=? [ F \"top\" ]");
  CHECK(std::isinf(inf.value));
  CHECK(inf.values[3] == 0.0);
  // C<=2 from 1: r(1) + P(X_1 = 2)·r(2) = 1 + 1/3.
  CHECK(check(d, "R=? [ C<=2 ]").value == doctest::Approx(4.0 / 3).epsilon(1e-15));
  CHECK(check(d, "R=? [ C<=0 ]").value == 0.0);
  // I=2 from 1: P(X_2 ∈ {1, 2}) = P(1→2→1) = 2/9.
  CHECK(check(d, "R=? [ I=2 ]").value == doctest::Approx(2.0 / 9).epsilon(1e-15));
  CHECK(check(d, "R=? [ I=0 ]").value == 1.0);
  // Bounded R: E_1 = 12/7 ≈ 1.714.
  CHECK(check(d, "R<=2 [ F \"end\" ]").holds);
  CHECK_FALSE(check(d, "R<1.5 [ F \"end\" ]").holds);
}

TEST_CASE("check: transition rewards are counted as PRISM counts them (dice: 11/3 flips)") {
  const sparse_dtmc d = dice_with_transition_rewards();
  const check_result r = check(d, "R=? [ F \"done\" ]", {.precision = 1e-10});
  CHECK(within(r, 11.0 / 3));
  CHECK(r.error_bound <= 1e-10);
  const check_result p = check(d, "P=? [ F \"target\" ]", {.precision = 1e-10});
  CHECK(within(p, 1.0 / 6));
  // Named structures given explicitly: by name, by index, and an unknown name.
  const std::vector<reward_structure> rewards = {{"none", std::vector<real>(13, 0.0), {}},
                                                 {"coin_flips", {}, std::vector<real>(d.transition_rewards().begin(), d.transition_rewards().end())}};
  CHECK(check(d, "R{\"coin_flips\"}=? [ F \"done\" ]", {.rewards = rewards}).value == doctest::Approx(11.0 / 3).epsilon(1e-6));
  CHECK(check(d, "R{2}=? [ F \"done\" ]", {.rewards = rewards}).value == doctest::Approx(11.0 / 3).epsilon(1e-6));
  CHECK(check(d, "R=? [ F \"done\" ]", {.rewards = rewards}).value == 0.0);  // the first structure
  CHECK_THROWS_WITH_AS((void)check(d, "R{\"steps\"}=? [ F \"done\" ]", {.rewards = rewards}),
                       doctest::Contains("property:1:1: unknown reward structure \"steps\": expected one of \"none\", \"coin_flips\""), error);
  CHECK_THROWS_WITH_AS((void)check(d, "R{3}=? [ F \"done\" ]", {.rewards = rewards}),
                       doctest::Contains("index out of range"), error);
}

TEST_CASE("check: Boolean formulas, nested probabilities, thresholds at the initial state") {
  const sparse_dtmc d = walk();
  const check_result holds = check(d, "P<=0.2 [ F \"top\" ]");
  CHECK_FALSE(holds.is_query);
  CHECK(holds.holds);
  CHECK(holds.value == 1.0);
  CHECK(holds.satisfied.contains(1));
  CHECK_FALSE(holds.satisfied.contains(2));  // 3/7 > 0.2
  CHECK(holds.satisfied.contains(0));
  CHECK_FALSE(holds.satisfied.contains(3));
  CHECK_FALSE(check(d, "P>=0.2 [ F \"top\" ]").holds);
  CHECK(check(walk(2), "P>=0.4 [ F \"top\" ]").holds);
  // P>=0.4 [F top] holds in {2, 3}; reaching that set from 1 has probability 1/3.
  const check_result nested = check(d, "P=? [ F P>=0.4 [ F \"top\" ] ]", {.precision = 1e-10});
  CHECK(nested.value == doctest::Approx(1.0 / 3).epsilon(1e-9));
  CHECK(check(d, "!\"top\" & (\"two\" | true)").holds);
  CHECK_FALSE(check(d, "\"two\" => false").satisfied.contains(2));
  CHECK(check(d, "\"two\" => false").satisfied.contains(1));
  CHECK(check(d, "\"two\" <=> \"top\"").satisfied.contains(0));
  CHECK_FALSE(check(d, "\"two\" <=> \"top\"").satisfied.contains(2));
  CHECK_FALSE(check(d, "false").holds);
  // An initial distribution: the value is its average (1/2·1/7 + 1/2·3/7 = 2/7).
  sparse_distribution half;
  half.add(1, 0.5);
  half.add(2, 0.5);
  sparse_dtmc_builder b(4);
  b.add_transition(0, 0, 1.0).add_transition(3, 3, 1.0);
  b.add_transition(1, 0, 2.0 / 3).add_transition(1, 2, 1.0 / 3);
  b.add_transition(2, 1, 2.0 / 3).add_transition(2, 3, 1.0 / 3);
  b.add_label("top", 3);
  b.set_initial_distribution(half);
  const sparse_dtmc two_starts = std::move(b).build();
  const check_result avg = check(two_starts, "P=? [ F \"top\" ]", {.precision = 1e-10});
  CHECK(within(avg, 2.0 / 7));
  CHECK_FALSE(check(two_starts, "P<=0.2 [ F \"top\" ]").holds);  // fails in state 2
}

TEST_CASE("check: unknown labels are located in the property") {
  const sparse_dtmc d = walk();
  CHECK_THROWS_WITH_AS((void)check(d, "P=? [ F \"collision\" ]"),
                       doctest::Contains("property:1:9: unknown label \"collision\": expected one of \"top\", \"bottom\", \"two\", \"end\""),
                       error);
  CHECK_THROWS_WITH_AS((void)check(d, "P=? [ F \"top\" ]", {.precision = 0.0}), doctest::Contains("precision must be positive"), error);
}

TEST_CASE("check: the sparse-LU option agrees, with a certified error bound") {
  const sparse_dtmc d = walk();
  const verify_options lu{.method = solution_method::sparse_lu};
  const check_result p = check(d, "P=? [ F \"top\" ]", lu);
  CHECK(p.value == doctest::Approx(1.0 / 7).epsilon(1e-14));
  CHECK(p.error_bound <= 1e-14);
  CHECK(within(p, 1.0 / 7));
  const check_result r = check(d, "R=? [ F \"end\" ]", lu);
  CHECK(r.value == doctest::Approx(12.0 / 7).epsilon(1e-14));
  CHECK(within(r, 12.0 / 7));
  CHECK(check(dice_with_transition_rewards(), "R=? [ F \"done\" ]", lu).value == doctest::Approx(11.0 / 3).epsilon(1e-14));
}

TEST_CASE("check: an iteration limit keeps the bounds sound and says so") {
  const sparse_dtmc d = walk();
  const check_result p = check(d, "P=? [ F \"top\" ]", {.max_iterations = 2});
  CHECK(p.status == check_status::iteration_limit);
  CHECK(p.lower[1] <= 1.0 / 7);
  CHECK(p.upper[1] >= 1.0 / 7);
  CHECK(p.error_bound > 1e-3);
  const check_result r = check(d, "R=? [ F \"end\" ]", {.max_iterations = 2});
  CHECK(r.status == check_status::iteration_limit);
  CHECK(r.lower[1] <= 12.0 / 7);
}

TEST_CASE("check: acyclic chains are solved exactly by the topological pass") {
  // A four-level tree of fair coins; "win" on the leftmost leaf of 16: 1/16 (and 1 + 1/2 + 1/4 + 1/8 = 15/8 flips).
  sparse_dtmc_builder b(31);
  for (state_index s = 0; s < 15; ++s) b.add_transition(s, 2 * s + 1, 0.5).add_transition(s, 2 * s + 2, 0.5).set_state_reward(s, 1.0);
  for (state_index s = 15; s < 31; ++s) b.add_transition(s, s, 1.0).add_label("leaf", s);
  b.add_label("win", 15);
  const sparse_dtmc d = std::move(b).build();
  const check_result p = check(d, "P=? [ F \"win\" ]");
  CHECK(p.status == check_status::exact);
  CHECK(p.value == 1.0 / 16);
  CHECK(p.error_bound == 0.0);
  const check_result r = check(d, "R=? [ F \"leaf\" ]");
  CHECK(r.status == check_status::exact);
  CHECK(r.value == 4.0);
  const check_result flips_to_win = check(d, "R=? [ F \"win\" ]");
  CHECK(std::isinf(flips_to_win.value));
}

TEST_CASE("prob0 and prob1 by backward search") {
  const sparse_dtmc d = walk();
  const dtmc_graph<sparse_dtmc> g(d);
  const reverse_dtmc rev = make_reverse_dtmc(g);
  const state_set all(4, true);
  const state_set top = d.label("top");
  const state_set no = prob0(rev, all, top);
  CHECK(no.members() == std::vector<state_index>{0});
  const state_set yes = prob1(rev, all, top, no);
  CHECK(yes.members() == std::vector<state_index>{3});
  // Through "two" only: from 1, state 1 itself is not allowed, so P(two U top) = 0 there.
  const state_set two = d.label("two");
  CHECK(prob0(rev, two, top).members() == std::vector<state_index>{0, 1});
  CHECK(prob1(rev, two, top, prob0(rev, two, top)).members() == std::vector<state_index>{3});
  // Reaching {0, 3} is certain everywhere.
  CHECK(prob1(rev, all, d.label("end"), prob0(rev, all, d.label("end"))).count() == 4);
}

// ---------------------------------------------------------------- induced DTMCs

namespace {
// A three-state task: 0 the start, 1 the goal, 2 a collision (both absorbing).
// Action 0 ("careful"): to the goal with 0.5, stay with 0.5. Action 1 ("fast"): goal 0.8, collision 0.2.
// With noise (the "sigma = 2" model), careful becomes: goal 0.4, stay 0.4, collision 0.2.
sparse_mdp task(bool noisy) {
  sparse_mdp_builder b(3, 2);
  if (noisy) b.add_transition(0, 0, 1, 0.4).add_transition(0, 0, 0, 0.4).add_transition(0, 0, 2, 0.2);
  else b.add_transition(0, 0, 1, 0.5).add_transition(0, 0, 0, 0.5);
  b.add_transition(0, 1, 1, 0.8).add_transition(0, 1, 2, 0.2);
  for (state_index s : {1u, 2u})
    for (action_index a : {0u, 1u}) b.add_transition(s, a, s, 1.0);
  b.set_reward(0, 0, 1.0).set_reward(0, 1, 2.0).set_initial_state(0);
  return std::move(b).build();
}

// The same model with labels of its own (as a task model offers "goal", "collision").
struct labelled_task {
  sparse_mdp m;
  std::vector<std::pair<std::string, state_set>> named;
  std::size_t num_states() const { return m.num_states(); }
  std::size_t num_actions() const { return m.num_actions(); }
  real discount() const { return m.discount(); }
  real reward(state_index s, action_index a) const { return m.reward(s, a); }
  sparse_row_view transition(state_index s, action_index a) const { return m.transition(s, a); }
  state_index initial_state() const { return m.initial_state(); }
  const auto& labels() const { return named; }
};
static_assert(Mdp<labelled_task>);

labelled_task labelled(bool noisy) {
  state_set goal(3), collision(3);
  goal.insert(1);
  collision.insert(2);
  return {task(noisy), {{"goal", goal}, {"collision", collision}}};
}
}  // namespace

using induced_det = induced_dtmc<sparse_mdp, deterministic_policy>;
using induced_rand = induced_dtmc<sparse_mdp, randomised_policy>;
static_assert(Dtmc<induced_det>);
static_assert(Dtmc<induced_rand>);
BOOST_CONCEPT_ASSERT((boost::IncidenceGraphConcept<induced_det>));
BOOST_CONCEPT_ASSERT((boost::VertexListGraphConcept<induced_det>));
BOOST_CONCEPT_ASSERT((boost::IncidenceGraphConcept<induced_rand>));
BOOST_CONCEPT_ASSERT((boost::IncidenceGraphConcept<dtmc_graph<sparse_dtmc>>));
BOOST_CONCEPT_ASSERT((boost::VertexListGraphConcept<dtmc_graph<sparse_dtmc>>));

TEST_CASE("induce: a deterministic policy, checked under its own and under a noisier model") {
  const labelled_task planned = labelled(false), noisy = labelled(true);
  const deterministic_policy careful(std::vector<action_index>{0, 0, 0});
  const auto d = induce(planned, careful);
  CHECK(d.num_states() == 3);
  CHECK(d.has_label("goal"));
  CHECK(d.has_label("init"));
  CHECK(d.label("init").members() == std::vector<state_index>{0});
  CHECK(d.state_rewards()[0] == 1.0);
  CHECK(check(d, "P=? [ F \"collision\" ]").value == 0.0);
  CHECK(check(d, "P=? [ F \"goal\" ]").value == 1.0);
  // Expected steps to finish: geometric with 1/2, one unit of reward per step.
  CHECK(check(d, "R=? [ F \"goal\" | \"collision\" ]").value == doctest::Approx(2.0).epsilon(1e-12));
  // Under the noisy model: collision 0.2/(1 − 0.4) = 1/3.
  const auto under_noise = induce(noisy, careful);
  const check_result c = check(under_noise, "P=? [ F \"collision\" ]", {.precision = 1e-12});
  CHECK(within(c, 1.0 / 3));
  CHECK_FALSE(check(under_noise, "P<=0.01 [ F \"collision\" ]").holds);
  CHECK(check(d, "P<=0.01 [ F \"collision\" ]").holds);
  // The fast policy.
  const deterministic_policy fast(std::vector<action_index>{1, 1, 1});
  CHECK(check(induce(planned, fast), "P=? [ F \"collision\" ]").value == doctest::Approx(0.2).epsilon(1e-15));
}

TEST_CASE("induce: a randomised policy mixes the rows, with user predicates as labels") {
  const sparse_mdp m = task(false);
  sparse_distribution mix;
  mix.add(0, 0.5);
  mix.add(1, 0.5);
  const randomised_policy half({mix, sparse_distribution::point(0), sparse_distribution::point(0)});
  const auto d = induce(m, half, {state_label{"collision", [](state_index s) { return s == 2; }},
                                  state_label{"finished", [](state_index s) { return s != 0; }}});
  // From 0: stay 0.25, goal 0.25 + 0.4, collision 0.1: P(collision) = 0.1/0.75 = 2/15.
  const auto row = d.successors(0);
  CHECK(row.size() == 3);
  CHECK(row[0] == doctest::Approx(0.25));
  CHECK(row[1] == doctest::Approx(0.65));
  CHECK(row[2] == doctest::Approx(0.1));
  CHECK(check(d, "P=? [ F \"collision\" ]", {.precision = 1e-12}).value == doctest::Approx(2.0 / 15).epsilon(1e-11));
  // Expected reward 1.5 per visit of 0, 4/3 visits: 2.
  CHECK(check(d, "R=? [ F \"finished\" ]").value == doctest::Approx(2.0).epsilon(1e-12));
  CHECK(d.state_rewards()[0] == 1.5);
  // The graph view: one out-edge per (action, successor), parallel edges to the goal.
  std::size_t edges = 0;
  real mass = 0.0, to_goal = 0.0;
  for (auto [e, end] = out_edges(state_index{0}, d); e != end; ++e) {
    ++edges;
    mass += probability(*e, d);
    CHECK(source(*e, d) == 0);
    if (target(*e, d) == 1) to_goal += (*e).probability;
  }
  CHECK(edges == 4);  // careful: 1, 0; fast: 1, 2
  CHECK(out_degree(state_index{0}, d) == 4);
  CHECK(mass == doctest::Approx(1.0));
  CHECK(to_goal == doctest::Approx(0.65));
  CHECK(num_vertices(d) == 3);
  CHECK(d.num_transitions() == 6);
  // The deterministic policy seen as a randomised one induces the same chain.
  const deterministic_policy careful(std::vector<action_index>{0, 0, 0});
  const randomised_policy as_random(careful);
  const auto a = induce(m, careful);
  const auto b = induce(m, as_random);
  for (state_index s = 0; s < 3; ++s) {
    const auto ra = a.successors(s);
    const auto rb = b.successors(s);
    REQUIRE(ra.size() == rb.size());
    for (std::size_t k = 0; k < ra.size(); ++k) {
      CHECK(ra.index(k) == rb.index(k));
      CHECK(ra.probability(k) == rb.probability(k));
    }
  }
  CHECK(check(a, "P=? [ F<=3 \"init\" ]").value == check(b, "P=? [ F<=3 \"init\" ]").value);
}

TEST_CASE("induce: a policy that does not fit the model is refused") {
  const sparse_mdp m = task(false);
  const deterministic_policy short_policy(std::vector<action_index>{0, 0});
  CHECK_THROWS_WITH_AS((void)induce(m, short_policy), doctest::Contains("expected a policy over 3 states, found 2 states"), error);
  const deterministic_policy bad_action(std::vector<action_index>{0, 5, 0});
  CHECK_THROWS_WITH_AS((void)induce(m, bad_action), doctest::Contains("in state 1: expected an action below 2, found 5"), error);
}

TEST_CASE("check: a bound within the error bound is refined until decided, or reported undecided") {
  // From 1 the walk reaches the top with 1/7 = 0.142857142857142857…; the component {1, 2} is cyclic,
  // so the answer comes from interval iteration, not from an exact pass.
  const sparse_dtmc d = walk(1);
  const auto undecided_at_1 = [](const check_result& r) { return r.undecided && r.undecided_states >= 1; };
  // 1/7 − p = 5.7e-11 and p − 1/7 = 4.3e-11: at the default precision 1e-6 the bound straddles p.
  const check_result above = check(d, "P>=0.1428571428 [ F \"top\" ]");
  CHECK(above.holds);
  CHECK_FALSE(above.undecided);
  CHECK(above.undecided_states == 0);
  CHECK(above.precision <= 1e-10);  // refined
  CHECK(above.precision >= 1e-15);
  const check_result below = check(d, "P>=0.1428571429 [ F \"top\" ]");
  CHECK_FALSE(below.holds);
  CHECK_FALSE(below.undecided);
  CHECK(check(d, "P<0.1428571429 [ F \"top\" ]").holds);
  CHECK_FALSE(check(d, "P<=0.1428571428 [ F \"top\" ]").holds);
  // Without refinement (min_precision = precision) the same property is undecided, decided by the midpoint.
  const check_result plain = check(d, "P>=0.1428571428 [ F \"top\" ]", {.precision = 1e-6, .min_precision = 1e-6});
  CHECK(undecided_at_1(plain));
  CHECK(plain.precision == 1e-6);
  CHECK(plain.lower[1] == plain.upper[1]);  // a Boolean formula's bounds are its truth values
  // p = the double nearest 1/7: no precision a double can carry separates them, so the answer is
  // "undecided" after refining down to the floor, with sound bounds around 1/7; it does not hang.
  const std::string p = pctl::detail::number_text(1.0 / 7);
  const check_result tie = check(d, "P>=" + p + " [ F \"top\" ]");
  CHECK(undecided_at_1(tie));
  CHECK(tie.precision == 1e-15);
  const check_result value = check(d, "P=? [ F \"top\" ]", {.precision = tie.precision});
  CHECK(value.lower[1] <= 1.0 / 7);
  CHECK(value.upper[1] >= 1.0 / 7);
  CHECK(value.upper[1] - value.lower[1] <= 2e-15);
  // Three-valued Boolean connectives: an undecided operand decides nothing unless the other fixes
  // the result (false ∧ ?, true ∨ ?).
  CHECK(undecided_at_1(check(d, "!P>=" + p + " [ F \"top\" ]")));
  CHECK(undecided_at_1(check(d, "P>=" + p + " [ F \"top\" ] & true")));
  const check_result fixed_and = check(d, "P>=" + p + " [ F \"top\" ] & false");
  CHECK_FALSE(fixed_and.undecided);
  CHECK_FALSE(fixed_and.holds);
  const check_result fixed_or = check(d, "P>=" + p + " [ F \"top\" ] | \"top\" | !\"top\"");
  CHECK_FALSE(fixed_or.undecided);
  CHECK(fixed_or.holds);
  CHECK_FALSE(check(d, "\"top\" => P>=" + p + " [ F \"top\" ]").undecided);  // ¬top in state 1: true
  // A value exactly at the bound on a cyclic chain: 0 ↔ 1 with 1/2, each to the goal with 1/4, value
  // 1/2. The iteration's bounds close on 1/2 from both sides without proving either side: undecided.
  sparse_dtmc_builder b(4);
  b.add_transition(0, 1, 0.5).add_transition(0, 2, 0.25).add_transition(0, 3, 0.25);
  b.add_transition(1, 0, 0.5).add_transition(1, 2, 0.25).add_transition(1, 3, 0.25);
  b.add_transition(2, 2, 1.0).add_transition(3, 3, 1.0).add_label("goal", 2);
  b.set_initial_distribution(sparse_distribution::point(0));
  const sparse_dtmc half = std::move(b).build();
  const check_result le = check(half, "P<=0.5 [ F \"goal\" ]");
  CHECK(le.undecided);
  CHECK(le.precision == 1e-15);
  CHECK(check(half, "P<0.5 [ F \"goal\" ]").undecided);
  const check_result q = check(half, "P=? [ F \"goal\" ]", {.precision = 1e-15});
  CHECK(std::abs(q.value - 0.5) <= q.error_bound);
  CHECK_FALSE(check(half, "P<=0.5000001 [ F \"goal\" ]").undecided);  // a little way off: decided
}

TEST_CASE("check: an undecided inner P~p makes the outer answer undecided where it matters") {
  // In the walk, P(F top) is 0, 1/7, 3/7, 1 from 0..3. With p = the double nearest 1/7 the inner
  // formula is a tie at state 1 (undecided), true at 2 and 3, false at 0. From 2 the next state is
  // 1 (2/3) or 3 (1/3): P(X inner) is 1/3 if the inner formula is false at 1, 1 if it is true.
  const sparse_dtmc d = walk(2);
  const std::string inner = "P>=" + pctl::detail::number_text(1.0 / 7) + " [ F \"top\" ]";
  REQUIRE(check(walk(1), inner).undecided);
  // P>=0.5: true if the inner formula holds at 1, false if not — not provable either way.
  CHECK(check(d, "P>=0.5 [ X " + inner + " ]").undecided);
  CHECK(check(d, "P<0.5 [ X " + inner + " ]").undecided);
  // P>=0.3 holds whatever the inner answer at 1 (1/3 ≥ 0.3): decided, and true.
  const check_result sure = check(d, "P>=0.3 [ X " + inner + " ]");
  CHECK_FALSE(sure.undecided);
  CHECK(sure.holds);
  // A query's interval covers both possibilities, [1/3, 1].
  const check_result q = check(d, "P=? [ X " + inner + " ]");
  CHECK(q.lower[2] <= 1.0 / 3 + 1e-15);
  CHECK(q.upper[2] >= 1.0 - 1e-15);
  // Until and globally too. ¬inner is true at 0, unknown at 1: P(F ¬inner) from 2 is 4/7 (to 0) if
  // the inner formula holds at 1, 2/3 (to 1) if not; P(G inner) = 1 − that, 3/7 or 1/3.
  CHECK(check(d, "P>=0.6 [ F !" + inner + " ]").undecided);
  const check_result f = check(d, "P>=0.5 [ F !" + inner + " ]");
  CHECK_FALSE(f.undecided);
  CHECK(f.holds);
  CHECK(check(d, "P>=0.4 [ G " + inner + " ]").undecided);
  CHECK_FALSE(check(d, "P>=0.5 [ G " + inner + " ]").holds);
  CHECK_FALSE(check(d, "P>=0.5 [ G " + inner + " ]").undecided);
}

TEST_CASE("check: undecided reward bounds are refined too") {
  // Expected steps from 1: E_1 = 12/7 = 1.71428571428571428…; the bounds are 8.6e-14 and 1.1e-13 away.
  const sparse_dtmc d = walk(1);
  const check_result r = check(d, "R<=1.7142857142858 [ F \"end\" ]");
  CHECK(r.holds);
  CHECK_FALSE(r.undecided);
  CHECK(r.precision < 1e-12);
  const check_result s = check(d, "R<=1.7142857142856 [ F \"end\" ]");
  CHECK_FALSE(s.holds);
  CHECK_FALSE(s.undecided);
  CHECK(check(d, "R<=1.7142857142858 [ F \"end\" ]", {.min_precision = 1e-6}).undecided);
}
