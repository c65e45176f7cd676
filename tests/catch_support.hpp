#pragma once
// Shared by the tests of the catch task with the human arm: a Figure 6 arm row
// (examples/icub_catch/configs/fig6_arm_sN.json) materialised, planned by value iteration, and
// its unsafe states.
#include "support.hpp"

#include <dtplan/io/task_config.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <string>

namespace dtplan::test {

struct arm_case {
  sparse_mdp m;
  deterministic_policy planned;  ///< value iteration's policy (ε = 1e-6, the model's discount)
  state_set unsafe;
};

inline std::filesystem::path catch_config_dir() {
  return data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs";
}

/// The Figure 6 row "with the human arm" at noise σ = `sigma` samples.
inline arm_case load_fig6_arm(int sigma) {
  const task_config c = read_task_config(catch_config_dir() / ("fig6_arm_s" + std::to_string(sigma) + ".json"));
  arm_case out;
  with_task_mdp(c, [&](const auto& task) {
    out.m = materialise(task);
    const mdp_solution s = solve(value_iteration{.epsilon = 1e-6}, out.m);
    REQUIRE(s.status == solver_status::converged);
    out.planned = s.policy;
    out.unsafe = state_set(out.m.num_states());
    for (state_index x = 0; x < out.m.num_states(); ++x)
      if (task.is_unsafe(x)) out.unsafe.insert(x);
  });
  return out;
}

}  // namespace dtplan::test
