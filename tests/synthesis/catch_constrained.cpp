// Constrained synthesis on the catch task with the human arm (the Figure 6 configurations at
// σ = 1, 2): the synthesised policy meets ε by the verifier's own check on its induced DTMC, and its
// expected reward is at least that of every policy the Figure 4 repair loop visits that meets ε.
#include "../catch_support.hpp"
#include "../support.hpp"

#include <dtplan/io/task_config.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/repair.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

using test::arm_case;

// P(F unsafe) of a policy by the verifier, from its own induced chain (not the synthesis's numbers).
template <class P>
check_result verified_risk(const arm_case& a, const P& policy) {
  const std::vector<state_label> labels{{"unsafe", [&a](state_index s) { return a.unsafe.contains(s); }}};
  verify_options o;
  o.precision = 1e-12;
  return check(induce(a.m, policy, labels), "P=? [ F \"unsafe\" ]", o);
}

}  // namespace

TEST_CASE("constrained synthesis on the catch task with the human arm: meets epsilon, rewards at least the repaired policy") {
  for (int sigma : {1, 2}) {
    CAPTURE(sigma);
    const arm_case a = test::load_fig6_arm(sigma);
    // Both loops optimise the undiscounted reward (their default): start repair from that optimum.
    const deterministic_policy optimal = detail::solve_relaxed(a.m, a.unsafe, 0.0, 1.0, 1e-10, 100'000).policy;
    const real optimal_risk = verified_risk(a, optimal).value;
    // A bound the reward-optimal policy violates by 5 %.
    const real eps = 0.95 * optimal_risk;
    const constrained_result c = solve_constrained(a.m, a.unsafe, {.epsilon = eps});
    CHECK(c.status == constrained_status::constrained);
    CHECK(c.meets_epsilon);
    const check_result v = verified_risk(a, c.policy);
    CHECK(v.value + v.error_bound <= eps * (1 + 1e-9) + 2e-12);  // the unfavourable end
    CHECK(c.risk == doctest::Approx(eps).epsilon(1e-6));  // the constraint is active
    CHECK(c.reward <= c.upper_bound + 1e-6 * std::max(1.0, std::abs(c.upper_bound)));

    const repair_result r = repair_policy(a.m, a.unsafe, optimal, {.epsilon = eps, .max_iterations = 3, .max_paths = 1000});
    MESSAGE("sigma " << sigma << ": eps " << eps << ", optimal risk " << optimal_risk << "; synthesised reward "
                     << c.reward << " risk " << v.value << "; repair " << to_string(r.status) << " reward " << r.reward
                     << " risk " << r.risk << " after " << r.steps.size() - 1 << " steps");
    // Every deterministic policy the repair loop visits that meets ε is one synthesis optimises over.
    // (On this task the loop does not certify within its bound: forbidding the entering actions makes
    // re-planning pick other risky ones; the loop then says so.)
    for (const repair_step& step : r.steps)
      if (step.risk <= eps) CHECK(c.reward >= step.reward - 1e-9 * std::max(1.0, std::abs(step.reward)));
    if (r.risk > eps) CHECK(r.status == repair_status::not_repaired);
    else CHECK(c.reward >= r.reward - 1e-9 * std::max(1.0, std::abs(r.reward)));
    CHECK(verified_risk(a, r.policy).value == doctest::Approx(r.risk).epsilon(1e-9));
  }
}
