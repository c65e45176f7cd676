// Verifying POMDP policies: the policy graph of an alpha-vector policy, its .dot round trip, the
// product chain of a POMDP and a finite-state controller, and sound bounds for the belief policy.
//
// Independent truth: tiger_outcome.pomdp (tests/data/policy) is the tiger problem whose doors end the
// episode in "eaten" or "won". Under the threshold policy (listen until one side has been heard twice
// more than the other, then open the other door) the difference of the hearings is a random walk that
// moves towards the truth with probability 0.85, absorbed at ±2: by gambler's ruin the tiger's door is
// opened with probability r² / (1 + r²), r = 0.15 / 0.85, that is 9/298. The beliefs it meets are
// 1/2, 0.85 (and 0.15) and 0.85² / (0.85² + 0.15²) = 289/298 (and 9/298).
#include "../support.hpp"

#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/controller_dot.hpp>
#include <dtplan/io/state_labels.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/controller_product.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <doctest/doctest.h>

#include <sstream>
#include <string>

using namespace dtplan;

namespace {

const real eaten_exact = 9.0 / 298.0;  // r² / (1 + r²), r = 0.15 / 0.85
const real won_exact = 289.0 / 298.0;

std::filesystem::path policy_data(const std::string& name) { return test::data_dir() / "policy" / name; }

sparse_pomdp tiger_outcome() { return read_pomdp(policy_data("tiger_outcome.pomdp")); }
alpha_vector_policy thresholds() { return read_appl_policy(policy_data("thresholds.policy")); }
state_labels outcome_labels(const sparse_pomdp& m) {
  return read_state_labels(policy_data("tiger_outcome.labels"), m.num_states(), m.metadata().state_names);
}

/// A hand-made controller for tiger_outcome: the threshold policy's five memory states
/// (difference of hearings −1, 0, +1 and the two "open" nodes), then one node for the end.
finite_state_controller threshold_controller() {
  finite_state_controller c;
  const controller_node zero = c.add_node(0), left1 = c.add_node(0), right1 = c.add_node(0);
  const controller_node open_right = c.add_node(2), open_left = c.add_node(1), done = c.add_node(0);
  c.add_edge(zero, 0, left1), c.add_edge(zero, 1, right1);
  c.add_edge(left1, 0, open_right), c.add_edge(left1, 1, zero);
  c.add_edge(right1, 1, open_left), c.add_edge(right1, 0, zero);
  for (controller_node n : {open_right, open_left, done}) c.add_edge(n, 0, done), c.add_edge(n, 1, done);
  return c;
}

}  // namespace

TEST_CASE("the labels file: names, indices, comments, and errors with line and column") {
  const auto m = tiger_outcome();
  const state_labels labels = outcome_labels(m);
  REQUIRE(labels.size() == 3);
  CHECK(labels[0].first == "unsafe");
  CHECK(labels[0].second.members() == std::vector<state_index>{2});
  CHECK(labels[1].first == "goal");
  CHECK(labels[1].second.members() == std::vector<state_index>{3});
  CHECK(labels[2].second.members() == std::vector<state_index>{0, 1});
  const auto& names = m.metadata().state_names;
  CHECK(parse_state_labels("empty:\n", 4, names).front().second.none());

  auto fails_at = [&](const std::string& text, std::size_t line, std::size_t column, const std::string& expected_part) {
    CAPTURE(text);
    try {
      (void)parse_state_labels(text, 4, names, "L.labels");
      FAIL("no error");
    } catch (const error& e) {
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(what.find("L.labels:" + std::to_string(line) + ":" + std::to_string(column)) != std::string::npos);
      CHECK(what.find(expected_part) != std::string::npos);
    }
  };
  fails_at("unsafe eaten\n", 1, 8, "':'");
  fails_at("# c\n\nunsafe: eaten lion\n", 3, 15, "state name");
  fails_at("unsafe: 4\n", 1, 9, "below 4");
  fails_at("unsafe: eaten\nunsafe: won\n", 2, 1, "one line per label");
  fails_at("1abc: won\n", 1, 1, "label name");
  fails_at(": won\n", 1, 1, "label name");
  CHECK_THROWS_AS((void)read_state_labels(policy_data("no-such.labels"), 4, names), error);
}

TEST_CASE("the policy graph of the threshold policy on tiger_outcome: beliefs, actions, merges") {
  const auto m = tiger_outcome();
  const policy_graph g = make_policy_graph(m, thresholds());
  CHECK(g.complete());
  // b0, 0.85, 0.15, 289/298, 9/298, and the end (eaten or won, 9/298 : 289/298).
  REQUIRE(g.nodes.size() == 6);
  CHECK(g.depth == 3);
  CHECK(g.edges.size() == 12);  // two observations from every node
  // Merged: back to b0 from 0.85 and 0.15 (2); into the end node, all but its first arrival (3); the
  // end's two self-loops (2).
  CHECK(g.merged == 7);
  CHECK(g.nodes[0].action == 0);
  CHECK(g.nodes[1].b[0] == doctest::Approx(0.85));
  CHECK(g.nodes[2].b[0] == doctest::Approx(0.15));
  CHECK(g.nodes[3].b[0] == doctest::Approx(won_exact));
  CHECK(g.nodes[3].action == 2);  // open-right
  CHECK(g.nodes[4].action == 1);  // open-left
  CHECK(g.nodes[5].b[2] == doctest::Approx(eaten_exact));
  CHECK(g.nodes[5].b[3] == doctest::Approx(won_exact));
  // P(hear left | b = 0.85, listen) = 0.85² + 0.15².
  for (const auto& e : g.edges)
    if (e.from == 1 && e.observation == 0) CHECK(e.probability == doctest::Approx(0.745));

  SUBCASE("depth limit: the nodes at the limit stay open") {
    const policy_graph d1 = make_policy_graph(m, thresholds(), {.max_depth = 1});
    CHECK(d1.nodes.size() == 3);
    CHECK(d1.expanded == 1);
    CHECK(d1.open_nodes() == 2);
    CHECK(d1.depth == 1);
    CHECK(d1.edges.size() == 2);
    const auto c = d1.controller();
    CHECK(c.is_open(1));
    CHECK_FALSE(c.is_open(0));
  }
  SUBCASE("size limit: the number of expanded beliefs") {
    const policy_graph s3 = make_policy_graph(m, thresholds(), {.max_beliefs = 3});
    CHECK(s3.expanded == 3);
    CHECK(s3.nodes.size() == 5);
  }
  SUBCASE("a policy for another model is refused") {
    auto tiger = read_pomdp(test::data_dir() / "tiger.pomdp");
    CHECK_THROWS_WITH_AS((void)make_policy_graph(tiger, thresholds()), doctest::Contains("do not fit the model"), error);
    CHECK_THROWS_AS((void)make_policy_graph(m, thresholds(), {.merge_tolerance = -1}), error);
  }
}

TEST_CASE("a policy graph written as .dot reads back as the same controller") {
  const auto m = tiger_outcome();
  const policy_graph g = make_policy_graph(m, thresholds(), {.max_depth = 2});
  const finite_state_controller c = g.controller();
  std::ostringstream out;
  controller_dot_style style{.graph_name = "tiger", .action_names = m.metadata().action_names,
                             .observation_names = m.metadata().observation_names, .node_notes = {},
                             .edge_probabilities = {}};
  for (const auto& e : g.edges) style.edge_probabilities.push_back(e.probability);
  write_controller_dot(out, c, style);
  const std::string text = out.str();
  CHECK(text.find("digraph \"tiger\"") != std::string::npos);
  CHECK(text.find("probability=0.74") != std::string::npos);  // 0.85² + 0.15², rounded
  const finite_state_controller back = parse_controller_dot(text, "tiger.dot");
  REQUIRE(back.num_nodes() == c.num_nodes());
  CHECK(back.initial() == c.initial());
  CHECK(back.num_edges() == c.num_edges());
  for (controller_node n = 0; n < c.num_nodes(); ++n) {
    CHECK(back.action(n) == c.action(n));
    CHECK(back.is_open(n) == c.is_open(n));
    for (const auto& e : c.edges(n)) CHECK(back.successor(n, e.observation) == e.next);
  }
}

TEST_CASE("the .dot reader: DOT syntax it takes, and errors with line and column") {
  const auto c = parse_controller_dot(R"(/* a comment */ strict digraph G {
    graph [initial=b]; node [shape=circle]
    a [action=1] b [action="2", open=true]
    # a comment line
    b -> a -> b [observation=0, label="x"]; // two edges
  })");
  REQUIRE(c.num_nodes() == 2);
  CHECK(c.initial() == 1);
  CHECK(c.action(0) == 1);
  CHECK(c.is_open(1));
  CHECK(c.successor(1, 0) == 0u);
  CHECK(c.successor(0, 0) == 1u);

  auto fails_at = [](const std::string& text, std::size_t line, std::size_t column, const std::string& part) {
    CAPTURE(text);
    try {
      (void)parse_controller_dot(text, "c.dot");
      FAIL("no error");
    } catch (const error& e) {
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(what.find("c.dot:" + std::to_string(line) + ":" + std::to_string(column)) != std::string::npos);
      CHECK(what.find(part) != std::string::npos);
    }
  };
  fails_at("graph { a [action=0] }", 1, 1, "digraph");
  fails_at("digraph {\n a [action=0]\n a -> a\n}", 3, 2, "observation=INDEX");
  fails_at("digraph {\n a [label=x]\n}", 2, 2, "action=INDEX");
  fails_at("digraph { a [action=-1] }", 1, 21, "non-negative integer");
  fails_at("digraph { a [action=0] a -> a [observation=0] a -> a [observation=0] }", 1, 47, "one edge per node");
  fails_at("digraph { initial=z; a [action=0] }", 1, 19, "name of a node");
  fails_at("digraph { a [action=0 }", 1, 23, "']'");
  fails_at("digraph { a [label=\"x ]", 1, 20, "closing");
  fails_at("digraph { a [action=0]", 1, 23, "'}'");
  fails_at("digraph { subgraph s { a } }", 1, 11, "subgraph");
  fails_at("digraph { a -> { b } }", 1, 16, "subgraph");
  fails_at("digraph { a [action=0] } x", 1, 26, "end of the file");
  fails_at("digraph { a @ }", 1, 13, "unexpected character");
}

TEST_CASE("the product of tiger_outcome and a hand-made controller: P(F eaten) = 9/298 in closed form") {
  const auto m = tiger_outcome();
  const state_labels labels = outcome_labels(m);
  const product_chain p = make_product(m, threshold_controller(), labels);
  const verify_options tight{.precision = 1e-12};
  // Reachable pairs: (tl|tr) × {0, ±1, both open nodes}, then (eaten|won) × end.
  CHECK(p.states.size() == 12);
  CHECK(p.frontier_states == 0);
  const auto eaten = check(p.dtmc, "P=? [ F \"unsafe\" ]", tight);
  CHECK(eaten.value == doctest::Approx(eaten_exact).epsilon(1e-9));
  CHECK(eaten.error_bound <= 1e-12);
  const auto won = check(p.dtmc, "P=? [ F \"goal\" ]", tight);
  CHECK(won.value == doctest::Approx(won_exact).epsilon(1e-9));
  // Within two steps the tiger's door is opened only after two wrong hearings, 0.15² in either world.
  CHECK(check(p.dtmc, "P=? [ F<=3 \"unsafe\" ]").value == doctest::Approx(0.15 * 0.15).epsilon(1e-12));
  CHECK(check(p.dtmc, "P=? [ F<=2 \"unsafe\" ]").value == 0.0);
  // The chain carries the rewards R(s, action(n)): listening first costs 1.
  CHECK(p.dtmc.state_rewards()[0] == -1.0);

  SUBCASE("the controller of the policy graph gives the same value") {
    const product_chain q = make_product(m, make_policy_graph(m, thresholds()).controller(), labels);
    CHECK(check(q.dtmc, "P=? [ F \"unsafe\" ]", tight).value == doctest::Approx(eaten_exact).epsilon(1e-9));
  }
  SUBCASE("an incomplete controller is reported, reserved labels refused") {
    finite_state_controller c;
    c.add_node(0);
    c.add_edge(0, 0, 0);  // no edge for observation 1
    CHECK_THROWS_WITH_AS((void)make_product(m, c, labels), doctest::Contains("no edge for observation 1"), error);
    finite_state_controller wrong;
    wrong.add_node(7);
    CHECK_THROWS_WITH_AS((void)make_product(m, wrong, labels), doctest::Contains("action the model does not have"), error);
    state_labels reserved{{"frontier", state_set(4)}};
    CHECK_THROWS_AS((void)make_product(m, threshold_controller(), reserved), error);
  }
}

TEST_CASE("belief-exploration bounds bracket 9/298, are sound at budget 1, and tighten with the budget") {
  const auto m = tiger_outcome();
  const state_labels labels = outcome_labels(m);
  const auto policy = thresholds();
  const pctl::property eaten = pctl::parse("P=? [ F \"unsafe\" ]");

  const auto one = check_policy(m, policy, eaten, labels, {.budget = 1});
  CHECK(one.explored_beliefs == 1);
  CHECK(one.lower <= eaten_exact);
  CHECK(one.upper >= eaten_exact);
  CHECK(one.lower == 0.0);  // nothing is eaten before the first two hearings
  CHECK(one.upper == 1.0);

  real last_lower = 0.0, last_upper = 1.0;
  for (std::size_t budget : {2u, 3u, 4u, 5u, 6u, 100u}) {
    CAPTURE(budget);
    const auto r = check_policy(m, policy, eaten, labels, {.budget = budget});
    CHECK(r.lower <= eaten_exact + 1e-9);
    CHECK(r.upper >= eaten_exact - 1e-9);
    CHECK(r.lower >= last_lower - 1e-9);
    CHECK(r.upper <= last_upper + 1e-9);
    last_lower = r.lower, last_upper = r.upper;
  }
  const auto all = check_policy(m, policy, eaten, labels, {.budget = 100});
  CHECK(all.complete);
  CHECK(all.frontier_beliefs == 0);
  CHECK(all.lower == doctest::Approx(eaten_exact).epsilon(1e-8));
  CHECK(all.upper == doctest::Approx(eaten_exact).epsilon(1e-8));
  CHECK(all.upper - all.lower <= 4e-9);
  CHECK(all.product_states >= 12);

  // At budget 3 (b0, 0.85, 0.15 expanded) the tiger's door is reached only through the open nodes:
  // the lower bound is still 0 and the upper bound is P(two net hearings one way or the other before
  // returning) summed over returns: every path eventually reaches an open node, so it stays 1.
  const auto three = check_policy(m, policy, eaten, labels, {.budget = 3});
  CHECK(three.lower == 0.0);
  CHECK(three.upper == doctest::Approx(1.0));
  // At budget 5 the open nodes are expanded, the end node is not: exact, since "eaten" is reached by
  // the step into the end node, and "won" states cannot reach "eaten" (the frontier filter).
  const auto five = check_policy(m, policy, eaten, labels, {.budget = 5});
  CHECK(five.frontier_beliefs == 1);
  CHECK(five.lower == doctest::Approx(eaten_exact).epsilon(1e-8));
  CHECK(five.upper == doctest::Approx(eaten_exact).epsilon(1e-8));

  SUBCASE("thresholds: holds, violated, undecided") {
    const auto holds = check_policy(m, policy, pctl::parse("P<=0.05 [ F \"unsafe\" ]"), labels, {.budget = 100});
    CHECK(holds.holds);
    CHECK_FALSE(holds.undecided);
    const auto violated = check_policy(m, policy, pctl::parse("P<=0.02 [ F \"unsafe\" ]"), labels, {.budget = 100});
    CHECK_FALSE(violated.holds);
    CHECK_FALSE(violated.undecided);
    const auto open = check_policy(m, policy, pctl::parse("P<=0.05 [ F \"unsafe\" ]"), labels, {.budget = 1});
    CHECK(open.undecided);
  }
  SUBCASE("G and U: the frontier on the right side") {
    // G !unsafe = 1 − F unsafe; "undecided U unsafe": the tiger's door opened before anything else.
    const auto g = check_policy(m, policy, pctl::parse("P=? [ G !\"unsafe\" ]"), labels, {.budget = 1});
    CHECK(g.lower == 0.0);
    CHECK(g.upper == 1.0);
    const auto g_all = check_policy(m, policy, pctl::parse("P=? [ G !\"unsafe\" ]"), labels, {.budget = 100});
    CHECK(g_all.lower == doctest::Approx(won_exact).epsilon(1e-8));
    CHECK(g_all.upper == doctest::Approx(won_exact).epsilon(1e-8));
    const auto u = check_policy(m, policy, pctl::parse("P=? [ \"undecided\" U \"unsafe\" ]"), labels, {.budget = 100});
    CHECK(u.value == doctest::Approx(eaten_exact).epsilon(1e-8));
  }
  SUBCASE("properties outside the fragment are refused") {
    CHECK_THROWS_AS((void)check_policy(m, policy, pctl::parse("R=? [ F \"unsafe\" ]"), labels), error);
    CHECK_THROWS_AS((void)check_policy(m, policy, pctl::parse("P=? [ F P>0.5 [ X \"unsafe\" ] ]"), labels), error);
    CHECK_THROWS_WITH_AS((void)check_policy(m, policy, pctl::parse("P=? [ F \"lion\" ]"), labels),
                         doctest::Contains("unknown label"), error);
    CHECK_THROWS_AS((void)check_policy(m, policy, eaten, labels, {.budget = 0}), error);
  }
}

TEST_CASE("SARSOP's own Tiger policy: its policy graph, run on tiger_outcome, opens the tiger's door with 9/298") {
  const auto model = test::benchmark_file("pomdp/sarsop/Tiger.pomdp");
  const auto file = test::benchmark_file("pomdp/example-policies/Tiger.policy");
  DTPLAN_SKIP_UNLESS(model && file, "pomdp/sarsop/Tiger.pomdp or pomdp/example-policies/Tiger.policy not found");
  const auto tiger = read_pomdp(*model);
  const auto policy = read_appl_policy(*file);
  const policy_graph g = make_policy_graph(tiger, policy);
  // Opening resets the tiger, so the graph closes: b0, 0.85, 0.15 and the two open nodes; the
  // beliefs after an opening are b0 again.
  CHECK(g.complete());
  REQUIRE(g.nodes.size() == 5);
  CHECK(g.nodes[0].action == 0);
  CHECK(g.nodes[1].action == 0);
  CHECK(g.nodes[3].action == 2);
  CHECK(g.nodes[4].action == 1);
  // SARSOP's controller is the threshold controller. Run on the tiger with outcomes (same actions and
  // observations), the first opening ends the game in eaten or won, so P(F eaten) is 9/298.
  const auto outcome = tiger_outcome();
  const state_labels labels = outcome_labels(outcome);
  const product_chain p = make_product(outcome, g.controller(), labels);
  const verify_options tight{.precision = 1e-12};
  CHECK(check(p.dtmc, "P=? [ F \"unsafe\" ]", tight).value == doctest::Approx(eaten_exact).epsilon(1e-9));
  CHECK(check(p.dtmc, "P=? [ F \"goal\" ]", tight).value == doctest::Approx(won_exact).epsilon(1e-9));
  // On Tiger itself the belief chain closes (the beliefs after an opening are b0 bit for bit), and the
  // reset after an opening makes every state certain to be visited.
  state_labels tiger_labels{{"left", state_set(2)}};
  tiger_labels[0].second.insert(0);
  const auto r = check_policy(tiger, policy, pctl::parse("P=? [ F \"left\" ]"), tiger_labels, {.budget = 100});
  CHECK(r.complete);
  CHECK(r.lower == doctest::Approx(1.0));  // the reset makes tiger-left certain eventually
}
