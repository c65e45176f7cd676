// The explicit models: builders validate as they go, check_model reports every
// kind of malformation on models built without the builders.
#include <dtplan/model.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace dtplan;

namespace {
// Two states, two actions: "stay" and "move" (to the other state with 0.8).
sparse_mdp two_state_mdp() {
  sparse_mdp_builder b(2, 2);
  b.add_transition(0, 0, 0, 1.0).add_transition(1, 0, 1, 1.0);
  b.add_transition(0, 1, 1, 0.8).add_transition(0, 1, 0, 0.2);
  b.add_transition(1, 1, 0, 0.8).add_transition(1, 1, 1, 0.2);
  b.set_reward(1, 0, 1.0).set_discount(0.9).set_initial_state(0);
  return std::move(b).build();
}

// A hand-written model type, so that check_model can be shown bad rows.
struct raw_mdp {
  real gamma = 0.9;
  std::vector<sparse_distribution> rows;  // rows[s * 1 + 0]
  std::vector<real> r;
  std::size_t num_states() const { return rows.size(); }
  std::size_t num_actions() const { return 1; }
  real discount() const { return gamma; }
  real reward(state_index s, action_index) const { return r[s]; }
  sparse_row_view transition(state_index s, action_index) const { return rows[s]; }
  state_index initial_state() const { return 0; }
};
static_assert(Mdp<raw_mdp>);

sparse_distribution row(std::initializer_list<weighted_index> entries) {
  sparse_distribution d;
  for (auto e : entries) d.add(e.index, e.probability);
  return d;
}
}  // namespace

TEST_CASE("sparse_mdp_builder: CSR layout, sorted rows, summed duplicates") {
  const sparse_mdp m = two_state_mdp();
  CHECK(m.num_states() == 2);
  CHECK(m.num_actions() == 2);
  CHECK(m.num_transitions() == 6);
  CHECK(m.discount() == 0.9);
  CHECK(m.reward(1, 0) == 1.0);
  CHECK(m.reward(0, 1) == 0.0);
  const auto t = m.transition(0, 1);
  REQUIRE(t.size() == 2);
  CHECK(t.index(0) == 0);  // sorted although added in reverse
  CHECK(t.probability(0) == doctest::Approx(0.2));
  CHECK(m.row_offsets().size() == 5);
  CHECK(m.initial_state() == 0);
  CHECK(check_model(m).ok());

  sparse_mdp_builder dup(1, 1);
  dup.add_transition(0, 0, 0, 0.5).add_transition(0, 0, 0, 0.5);
  const sparse_mdp d = std::move(dup).build();
  CHECK(d.transition(0, 0).size() == 1);
  CHECK(d.transition(0, 0).probability(0) == 1.0);
}

TEST_CASE("sparse_mdp_builder: every error names what and where") {
  sparse_mdp_builder b(2, 1);
  CHECK_THROWS_WITH_AS(b.add_transition(2, 0, 0, 1.0), "state index out of range: expected an index below 2, found 2", error);
  CHECK_THROWS_WITH_AS(b.add_transition(0, 1, 0, 1.0), "action index out of range: expected an index below 1, found 1", error);
  CHECK_THROWS_WITH_AS(b.add_transition(0, 0, 5, 1.0), doctest::Contains("next-state index out of range"), error);
  CHECK_THROWS_WITH_AS(b.add_transition(0, 0, 1, -0.1),
                       "invalid probability for T(1 | 0, 0): expected a value in [0, 1], found -0.10000000000000001", error);
  CHECK_THROWS_WITH_AS(b.set_reward(0, 0, std::numeric_limits<real>::infinity()), doctest::Contains("non-finite value for R(0, 0)"), error);
  CHECK_THROWS_WITH_AS(b.set_discount(0.0), "invalid discount: expected a value in (0, 1], found 0", error);
  CHECK_THROWS_WITH_AS(b.set_discount(1.5), doctest::Contains("invalid discount"), error);
  CHECK_THROWS_AS(sparse_mdp_builder(0, 1), error);

  sparse_mdp_builder short_row(2, 1);
  short_row.add_transition(0, 0, 1, 1.0).add_transition(1, 0, 0, 0.7);
  CHECK_THROWS_WITH_AS((void)std::move(short_row).build(),
                       "probabilities of row (state 1, action 0) do not sum to one: expected 1 within 1.0000000000000001e-09, found 0.69999999999999996",
                       error);
  sparse_mdp_builder loose(1, 1, 1e-3);
  loose.add_transition(0, 0, 0, 0.9995);
  CHECK_NOTHROW((void)std::move(loose).build());

  sparse_distribution bad_start;
  bad_start.add(0, 0.5);
  CHECK_THROWS_WITH_AS(sparse_mdp_builder(2, 1).set_initial_distribution(bad_start),
                       doctest::Contains("the start distribution do not sum to one"), error);
}

TEST_CASE("sparse_mdp: raw CSR arrays must fit together") {
  CHECK_THROWS_WITH_AS(sparse_mdp(2, 1, {0, 1}, {0}, {1.0}, {0.0, 0.0}, 0.9, sparse_distribution::point(0)),
                       doctest::Contains("inconsistent CSR arrays"), error);
  CHECK_THROWS_WITH_AS(sparse_mdp(2, 1, {0, 1, 1}, {0}, {1.0, 0.0}, {0.0, 0.0}, 0.9, sparse_distribution::point(0)),
                       doctest::Contains("inconsistent CSR arrays"), error);
  CHECK_THROWS_WITH_AS(sparse_mdp(2, 1, {0, 1, 0}, {}, {}, {0.0, 0.0}, 0.9, sparse_distribution::point(0)),
                       "row offsets decrease at row 1", error);
}

TEST_CASE("check_model reports every kind of malformed MDP") {
  SUBCASE("row sum") {
    const raw_mdp m{.rows = {row({{0, 0.5}, {1, 0.4}}), row({{1, 1.0}})}, .r = {0, 0}};
    const auto report = check_model(m);
    REQUIRE(report.num_problems == 1);
    CHECK(report.problems[0].to_string() == "action 0, state 0: the transition row sums to 0.90000000000000002, not 1 (tolerance 1.0000000000000001e-09)");
    CHECK(check_model(m, {.tolerance = 0.2}).ok());
  }
  SUBCASE("index out of range") {
    const raw_mdp m{.rows = {row({{0, 0.5}, {2, 0.5}}), row({{1, 1.0}})}, .r = {0, 0}};
    const auto report = check_model(m);
    REQUIRE(report.num_problems == 1);
    CHECK(report.problems[0].what == "state index 2 out of range (2 states)");
    CHECK(report.problems[0].state == 0u);
  }
  SUBCASE("negative probability") {
    const raw_mdp m{.rows = {row({{0, 1.5}, {1, -0.5}}), row({{1, 1.0}})}, .r = {0, 0}};
    const auto report = check_model(m);
    REQUIRE(report.num_problems == 2);
    CHECK(report.problems[0].what == "probability 1.5 of state 0 is not in [0, 1]");
    CHECK(report.problems[1].what == "probability -0.5 of state 1 is not in [0, 1]");
  }
  SUBCASE("discount") {
    const raw_mdp m{.gamma = 1.2, .rows = {row({{0, 1.0}})}, .r = {0}};
    const auto report = check_model(m);
    REQUIRE(report.num_problems == 1);
    CHECK(report.problems[0].what == "discount 1.2 is not in (0, 1]");
  }
  SUBCASE("non-finite reward") {
    const raw_mdp m{.rows = {row({{0, 1.0}})}, .r = {std::numeric_limits<real>::quiet_NaN()}};
    CHECK(check_model(m).problems.at(0).what == "reward nan is not finite");
  }
  SUBCASE("repeated index in a CSR row") {
    const sparse_mdp m(1, 1, {0, 2}, {0, 0}, {0.5, 0.5}, {0.0}, 0.9, sparse_distribution::point(0));
    const auto report = check_model(m);
    REQUIRE(report.num_problems == 1);
    CHECK(report.problems[0].what == "state index 0 repeated or out of order in the transition row");
  }
  SUBCASE("bad start distribution") {
    const sparse_mdp m(1, 1, {0, 1}, {0}, {1.0}, {0.0}, 0.9, sparse_distribution::point(3));
    const auto report = check_model(m);
    REQUIRE(report.num_problems == 1);
    CHECK(report.problems[0].what == "state index 3 out of range (1 states)");
  }
  SUBCASE("no states") {
    const raw_mdp m{};
    CHECK(check_model(m).problems.at(0).what == "the model has no states");
  }
  SUBCASE("the list is capped, the count is not") {
    raw_mdp m;
    for (int s = 0; s < 500; ++s) m.rows.push_back(row({{0, 0.5}})), m.r.push_back(0);
    const auto report = check_model(m, {.max_problems = 10});
    CHECK(report.problems.size() == 10);
    CHECK(report.num_problems == 500);
    CHECK(report.to_string().find("... and 490 more") != std::string::npos);
  }
}

TEST_CASE("sparse_pomdp: observations in CSR per action over next states") {
  // Tiger (Cassandra's tiger.aaai): states tiger-left/right; listen, open-left, open-right.
  sparse_pomdp_builder b(2, 3, 2);
  for (state_index s = 0; s < 2; ++s) {
    b.add_transition(s, 0, s, 1.0);
    for (action_index a = 1; a < 3; ++a)
      for (state_index t = 0; t < 2; ++t) b.add_transition(s, a, t, 0.5);
  }
  b.add_observation(0, 0, 0, 0.85).add_observation(0, 0, 1, 0.15);
  b.add_observation(0, 1, 1, 0.85).add_observation(0, 1, 0, 0.15);
  for (action_index a = 1; a < 3; ++a)
    for (state_index s = 0; s < 2; ++s)
      for (observation_index o = 0; o < 2; ++o) b.add_observation(a, s, o, 0.5);
  b.set_reward(0, 0, -1).set_reward(1, 0, -1).set_reward(0, 1, -100).set_reward(1, 1, 10);
  b.set_reward(0, 2, 10).set_reward(1, 2, -100).set_discount(0.95);
  const sparse_pomdp m = std::move(b).build();
  CHECK(m.num_observations() == 2);
  CHECK(m.observation(0, 1).size() == 2);
  CHECK(m.observation(0, 1).probability(1) == doctest::Approx(0.85));
  CHECK(m.initial_belief()[1] == doctest::Approx(0.5));
  CHECK(m.num_observation_entries() == 12);
  CHECK(check_model(m).ok());

  sparse_pomdp_builder bad(1, 1, 2);
  bad.add_transition(0, 0, 0, 1.0).add_observation(0, 0, 1, 0.6);
  CHECK_THROWS_WITH_AS((void)std::move(bad).build(),
                       doctest::Contains("observation row (action 0, next state 0) do not sum to one"), error);
  CHECK_THROWS_WITH_AS(sparse_pomdp_builder(1, 1, 2).add_observation(0, 0, 2, 1.0),
                       doctest::Contains("observation index out of range"), error);

  const sparse_mdp inner(1, 1, {0, 1}, {0}, {1.0}, {0.0}, 0.9, sparse_distribution::point(0));
  const sparse_pomdp unchecked(inner, 2, {0, 1}, {0}, {0.3});
  const auto report = check_model(unchecked);
  REQUIRE(report.num_problems == 1);
  CHECK(report.problems[0].to_string() == "action 0, state 0: the observation row sums to 0.29999999999999999, not 1 (tolerance 1.0000000000000001e-09)");
}

TEST_CASE("sparse_dtmc: labels, rewards, initial distribution from \"init\"") {
  // The Knuth-Yao die is larger; a three-state chain suffices here.
  sparse_dtmc_builder b(3);
  b.add_transition(0, 1, 0.5).add_transition(0, 2, 0.5).add_transition(1, 1, 1.0).add_transition(2, 2, 1.0);
  b.add_label("init", 0).add_label("goal", 2).declare_label("deadlock");
  b.set_state_reward(0, 1.0);
  const sparse_dtmc d = std::move(b).build();
  CHECK(d.num_states() == 3);
  CHECK(d.num_transitions() == 4);
  CHECK(d.successors(0).size() == 2);
  CHECK(d.label("goal").members() == std::vector<state_index>{2});
  CHECK(d.label("deadlock").none());
  CHECK_FALSE(d.has_label("collision"));
  CHECK_THROWS_WITH_AS((void)d.label("collision"),
                       "unknown label \"collision\": expected one of \"init\", \"goal\", \"deadlock\"", error);
  CHECK(d.initial_distribution() == sparse_distribution::point(0));
  CHECK(d.state_rewards().size() == 3);
  CHECK(check_model(d).ok());

  sparse_dtmc_builder bad(2);
  bad.add_transition(0, 1, 1.0);
  CHECK_THROWS_WITH_AS((void)std::move(bad).build(), doctest::Contains("row (state 1) do not sum to one"), error);

  const sparse_dtmc raw(2, {0, 1, 2}, {1, 1}, {1.0, 0.5}, sparse_distribution::point(0));
  const auto report = check_model(raw);
  REQUIRE(report.num_problems == 1);
  CHECK(report.problems[0].state == 1u);
  CHECK_THROWS_WITH_AS(sparse_dtmc(2, {0, 1, 2}, {1, 1}, {1.0, 1.0}, sparse_distribution::point(0), {{"x", state_set(3)}}),
                       doctest::Contains("wrong universe size"), error);
}

#include <dtplan/concepts/policy.hpp>
#include <dtplan/policy.hpp>

static_assert(PolicyFor<deterministic_policy, state_index>);
static_assert(PolicyFor<randomised_policy, state_index>);

TEST_CASE("tabular policies") {
  deterministic_policy p(3, 1);
  p.set(2, 0);
  CHECK(action(p, 0) == 1);
  CHECK(action(p, 2) == 0);
  sparse_distribution mix;
  mix.add(0, 0.3);
  mix.add(2, 0.7);
  const randomised_policy r({mix, sparse_distribution::point(1)});
  CHECK(action(r, 0) == 2);
  CHECK(action(r, 1) == 1);
  CHECK(action(randomised_policy(p), 2) == 0);
  sparse_distribution bad;
  bad.add(0, 0.3);
  CHECK_THROWS_WITH_AS(randomised_policy({bad}), doctest::Contains("randomised policy row of state 0"), error);
}

static_assert(PolicyFor<alpha_vector_policy, sparse_distribution>);

TEST_CASE("alpha_vector_policy: value and action at a belief") {
  // Tiger after one listen: the two "open" vectors and the "listen" vector cross.
  const alpha_vector_policy p({{.action = 1, .values = {-100, 10}}, {.action = 2, .values = {10, -100}},
                               {.action = 0, .values = {-1, -1}}});
  CHECK(action(p, sparse_distribution::point(1)) == 1);
  CHECK(value(p, sparse_distribution::point(1)) == 10);
  CHECK(action(p, sparse_distribution::uniform(2)) == 0);
  CHECK(value(p, sparse_distribution::uniform(2)) == -1);
  CHECK_THROWS_AS(alpha_vector_policy(std::vector<alpha_vector>{}), error);
  CHECK_THROWS_WITH_AS(alpha_vector_policy({{.action = 0, .values = {1}}, {.action = 0, .values = {1, 2}}}),
                       doctest::Contains("wrong length"), error);
}
