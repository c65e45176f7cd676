// The belief exploration behind check_policy: compact storage, the two orders, the memory cap.
//
// Independent truth: tiger_outcome.pomdp under thresholds.policy (see policy_graph.cpp): the chain
// meets six beliefs (1/2, 0.85, 0.15, 289/298, 9/298 and the end), and P(F "unsafe") = 9/298.
#include "../support.hpp"

#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/state_labels.hpp>
#include <dtplan/verify/belief_exploration.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace dtplan;

namespace {

std::filesystem::path policy_data(const std::string& name) { return test::data_dir() / "policy" / name; }
const real eaten_exact = 9.0 / 298.0;

}  // namespace

TEST_CASE("explore_beliefs: the six beliefs of the threshold policy in either order, frontier as one open node") {
  const auto m = read_pomdp(policy_data("tiger_outcome.pomdp"));
  const auto policy = read_appl_policy(policy_data("thresholds.policy"));
  for (auto order : {exploration_order::most_probable_first, exploration_order::breadth_first}) {
    CAPTURE(to_string(order));
    const auto all = explore_beliefs(m, policy, {.order = order});
    CHECK(all.stop == exploration_stop::complete);
    CHECK(all.expanded == 6);
    CHECK(all.frontier == 0);
    CHECK(all.merged == 7);  // as the policy graph counts them (policy_graph.cpp)
    CHECK(all.controller.num_nodes() == 6);
    CHECK(all.controller.num_edges() == 12);
    // 1/2 and the two one-hearing beliefs have support {left, right}; 289/298, 9/298 too; the end {eaten, won}.
    CHECK(all.product_pairs == 12);

    const auto three = explore_beliefs(m, policy, {.max_beliefs = 3, .order = order});
    CHECK(three.stop == exploration_stop::budget);
    CHECK(three.expanded == 3);
    CHECK(three.frontier == 2);  // 289/298 and 9/298
    REQUIRE(three.controller.num_nodes() == 4);
    CHECK(three.controller.is_open(3));  // the one open node of the whole frontier
    // Reach mass: b0 1; the one-hearing beliefs 1/2 each; two agreeing hearings 0.745/2 each.
    CHECK(three.frontier_mass == doctest::Approx(0.745));
  }
  CHECK_THROWS_AS((void)explore_beliefs(m, policy, {.max_beliefs = 0}), error);
  CHECK_THROWS_AS((void)explore_beliefs(m, policy, {.merge_tolerance = -1.0}), error);
}

TEST_CASE("the memory cap stops the exploration cleanly, with bounds that still bracket 9/298") {
  const auto m = read_pomdp(policy_data("tiger_outcome.pomdp"));
  const auto policy = read_appl_policy(policy_data("thresholds.policy"));
  const auto labels = read_state_labels(policy_data("tiger_outcome.labels"), m.num_states(), m.metadata().state_names);
  const auto eaten = pctl::parse("P=? [ F \"unsafe\" ]");

  const auto tiny = check_policy(m, policy, eaten, labels, {.max_memory_bytes = 1});
  CHECK(tiny.stop == exploration_stop::memory);
  CHECK(tiny.explored_beliefs == 1);  // b0 is always expanded
  CHECK(tiny.lower <= eaten_exact);
  CHECK(tiny.upper >= eaten_exact);
  CHECK(tiny.upper == 1.0);

  // A cap between: it stops somewhere, and its bounds are those of the same budget without a cap.
  const auto full = explore_beliefs(m, policy);
  for (std::size_t cap : {full.memory_bytes / 2, full.memory_bytes - 1, full.memory_bytes + 1000}) {
    CAPTURE(cap);
    const auto capped = check_policy(m, policy, eaten, labels, {.max_memory_bytes = cap});
    CHECK(capped.memory_bytes <= std::max(cap, full.memory_bytes));
    // Within the cap once it stopped there, unless b0 alone (always expanded) is over it.
    if (capped.stop == exploration_stop::memory && capped.explored_beliefs > 1) CHECK(capped.memory_bytes <= cap);
    CHECK(capped.lower <= eaten_exact + 1e-9);
    CHECK(capped.upper >= eaten_exact - 1e-9);
    const auto same = check_policy(m, policy, eaten, labels, {.budget = capped.explored_beliefs});
    CHECK(same.lower == capped.lower);
    CHECK(same.upper == capped.upper);
  }
  const auto roomy = check_policy(m, policy, eaten, labels, {.max_memory_bytes = full.memory_bytes + 1000});
  CHECK(roomy.stop == exploration_stop::complete);
  CHECK(roomy.lower == doctest::Approx(eaten_exact).epsilon(1e-8));
}

TEST_CASE("most probable first matches breadth first once complete, and on SARSOP's Tiger policy") {
  const auto m = read_pomdp(policy_data("tiger_outcome.pomdp"));
  const auto labels = read_state_labels(policy_data("tiger_outcome.labels"), m.num_states(), m.metadata().state_names);
  const auto eaten = pctl::parse("P=? [ F \"unsafe\" ]");
  const auto policy = read_appl_policy(policy_data("thresholds.policy"));
  const auto a = check_policy(m, policy, eaten, labels, {.order = exploration_order::most_probable_first});
  const auto b = check_policy(m, policy, eaten, labels, {.order = exploration_order::breadth_first});
  CHECK(a.lower == doctest::Approx(b.lower).epsilon(1e-12));
  CHECK(a.upper == doctest::Approx(b.upper).epsilon(1e-12));
  CHECK(a.product_states == b.product_states);
  // The policy graph (breadth first, stored as beliefs) and the exploration meet the same beliefs.
  const auto g = make_policy_graph(m, policy, {.merge_tolerance = 0.0});
  CHECK(g.nodes.size() == explore_beliefs(m, policy).expanded);
}
