// The catch task with the human arm (the paper's Figure 7a): the policies planned at σ = 1, 2, 3
// on the Figure 6 configurations, their induced DTMCs, and P(F collision) growing with σ.
// The checker's interval iteration is cross-checked against a direct solve of the absorbing
// chain written here (Eigen's sparse LU on the transient states, no precomputation), and the
// cross-σ matrix (plan at σ, check at σ′) against the same solve.
#include "../catch_support.hpp"
#include "../support.hpp"

#include <dtplan/io/task_config.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/induced_dtmc.hpp>

#include <doctest/doctest.h>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

using test::arm_case;

// P(F unsafe) from the initial state of the chain π induces on m, solved directly: the states
// reachable from the start; unsafe ones 1, those whose only successor is themselves 0 (the
// chain's absorbing ends), the rest transient with (I − Q) x = b by sparse LU.
real direct_risk(const sparse_mdp& m, const deterministic_policy& pi, const state_set& unsafe) {
  const std::size_t n = m.num_states();
  std::vector<int> local(n, -1);
  std::vector<state_index> order{m.initial_state()};
  local[m.initial_state()] = 0;
  auto absorbing = [&](state_index s) {
    for (auto [t, p] : m.transition(s, pi[s]))
      if (p > 0.0 && t != s) return false;
    return true;
  };
  for (std::size_t i = 0; i < order.size(); ++i) {
    const state_index s = order[i];
    if (unsafe.contains(s) || absorbing(s)) continue;
    for (auto [t, p] : m.transition(s, pi[s]))
      if (p > 0.0 && local[t] < 0) local[t] = static_cast<int>(order.size()), order.push_back(t);
  }
  std::vector<Eigen::Triplet<real>> entries;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(order.size()));
  for (std::size_t i = 0; i < order.size(); ++i) {
    const state_index s = order[i];
    const auto row = static_cast<int>(i);
    entries.emplace_back(row, row, 1.0);
    if (unsafe.contains(s)) {
      b[row] = 1.0;
      continue;
    }
    if (absorbing(s)) continue;
    for (auto [t, p] : m.transition(s, pi[s]))
      if (p > 0.0) entries.emplace_back(row, local[t], -p);
  }
  Eigen::SparseMatrix<real> a(b.size(), b.size());
  a.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<real>> lu;
  lu.compute(a);
  REQUIRE(lu.info() == Eigen::Success);
  const Eigen::VectorXd x = lu.solve(b);
  return x[0];
}

check_result checked_risk(const sparse_mdp& m, const deterministic_policy& pi, const state_set& unsafe,
                          solution_method method = solution_method::interval_iteration) {
  const std::vector<state_label> labels{{"collision", [&unsafe](state_index s) { return unsafe.contains(s); }}};
  verify_options o;
  o.precision = 1e-9;
  o.method = method;
  return check(induce(m, pi, labels), "P=? [ F \"collision\" ]", o);
}

}  // namespace

TEST_CASE("catch task with the human arm: P(F collision) of the planned policies grows with sigma (Figure 7a)") {
  std::vector<arm_case> arms;
  for (int sigma : {1, 2, 3}) arms.push_back(test::load_fig6_arm(sigma));
  std::vector<check_result> results;
  for (std::size_t i = 0; i < arms.size(); ++i) {
    CAPTURE(i + 1);
    const check_result r = checked_risk(arms[i].m, arms[i].planned, arms[i].unsafe);
    CHECK(r.error_bound <= 1e-9);
    CHECK(r.value > 0.0);
    CHECK(r.value < 1.0);
    // Independent truth: the direct solve lies within the checker's stated bound (plus rounding).
    const real exact = direct_risk(arms[i].m, arms[i].planned, arms[i].unsafe);
    CHECK(std::abs(r.value - exact) <= r.error_bound + 1e-12);
    // The checker's exact option agrees too.
    const check_result lu = checked_risk(arms[i].m, arms[i].planned, arms[i].unsafe, solution_method::sparse_lu);
    CHECK(std::abs(lu.value - exact) <= lu.error_bound + 1e-12);
    results.push_back(r);
  }
  // Strict growth, proved by the bounds (not only by the midpoints).
  CHECK(results[0].upper[arms[0].m.initial_state()] < results[1].lower[arms[1].m.initial_state()]);
  CHECK(results[1].upper[arms[1].m.initial_state()] < results[2].lower[arms[2].m.initial_state()]);
  MESSAGE("P(F collision) at sigma = 1, 2, 3: " << results[0].value << ", " << results[1].value << ", "
                                                << results[2].value);

  // A policy checked under more noise than it was planned for (Figure 7's cross table): the checker
  // against the direct solve on a chain whose policy and noise model differ.
  for (std::size_t i = 0; i + 1 < arms.size(); ++i) {
    CAPTURE(i + 1);
    const check_result cross = checked_risk(arms[i + 1].m, arms[i].planned, arms[i + 1].unsafe);
    CHECK(std::abs(cross.value - direct_risk(arms[i + 1].m, arms[i].planned, arms[i + 1].unsafe)) <=
          cross.error_bound + 1e-12);
    MESSAGE("planned at sigma = " << i + 1 << ", checked at " << i + 2 << ": " << cross.value);
  }
}
