#pragma once
// The "repair or synthesise if unsafe" stage of `dtplan catch` (the paper's Figure 4), kept in a
// header so that tests/sim runs exactly what the command runs.
//
// Given the planned policy and its model-checked P(F unsafe):
//   1. P ≤ ε: nothing to do, the planned policy is kept;
//   2. else the repair loop (verify/repair.hpp `repair_policy`): forbid the actions that enter the
//      unsafe states on the counterexample's most probable paths, re-plan, check, up to
//      `max_iterations` rounds;
//   3. if the loop stops above ε although a safe policy exists (Pmin ≤ ε), constrained synthesis
//      (verify/constrained.hpp `solve_constrained`: maximal reward subject to P(F unsafe) ≤ ε).
//      Its optimum may randomise in one state; the policy kept is its deterministic feasible
//      bracket π_hi (risk ≤ ε), which the state simulator can execute;
//   4. if Pmin > ε no policy meets ε under the model's noise: the planned policy is kept and
//      the outcome says so (the paper's "the robot fails").
// Every final policy is checked again by the verifier (`p_after`). "Meets ε" is decided on the unfavourable
// end of a check at precision 1e-12 — the planned policy's too, so a caller's coarse midpoint `p_before`
// is only reported — with the allowance of `constrained_result::meets_epsilon`.
#include <dtplan/core/state_set.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/repair.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::cli {

/// What the safety stage did.
enum class safety_step {
  none,           ///< the planned policy meets ε
  repaired,       ///< the repair loop made it meet ε
  synthesised,    ///< constrained synthesis gave a policy that meets ε
  cannot_assure,  ///< Pmin(F unsafe) > ε: no policy meets ε
  failed,         ///< neither repair nor synthesis reached ε (or synthesis was off)
};

[[nodiscard]] inline const char* to_string(safety_step s) {
  switch (s) {
    case safety_step::none: return "none";
    case safety_step::repaired: return "repaired";
    case safety_step::synthesised: return "synthesised";
    case safety_step::cannot_assure: return "cannot_assure";
    case safety_step::failed: return "failed";
  }
  return "";
}

struct safety_options {
  real epsilon = 0.05;
  std::size_t max_iterations = 10;   ///< repair rounds
  std::optional<real> discount{};    ///< of re-planning and synthesis; default 1 (verify's default)
  std::size_t max_paths = 10'000;    ///< per counterexample of the repair loop
  bool synthesise = true;            ///< fall back to constrained synthesis
  std::function<void(const std::string&)> log{};  ///< progress lines
};

struct safety_outcome {
  safety_step step = safety_step::none;
  deterministic_policy policy;       ///< the policy to execute
  real p_before = 0.0, p_after = 0.0;  ///< P(F unsafe) of the planned and of the final policy
  bool safe = false;                 ///< p_after ≤ ε
  std::optional<repair_result> repair;
  std::optional<constrained_result> synthesis;
  double repair_time_s = 0.0, synthesis_time_s = 0.0;
  std::string reason;
};

/// The stage (see the file comment). `p_before` is the planned policy's checked P(F unsafe).
template <Mdp M>
[[nodiscard]] safety_outcome make_safe(const M& m, const state_set& unsafe, const deterministic_policy& planned,
                                       real p_before, const safety_options& o = {}) {
  using clock = std::chrono::steady_clock;
  const auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  const auto checked = [&](const deterministic_policy& pi) {
    const std::vector<state_label> labels{{"unsafe", [&unsafe](state_index s) { return unsafe.contains(s); }}};
    verify_options precise;
    precise.precision = 1e-12;
    return check(induce(m, pi, labels), "P=? [ F \"unsafe\" ]", precise);
  };
  const auto meets = [&](const check_result& c) {
    return c.value + c.error_bound <= o.epsilon * (1 + 1e-9) + 2e-12;
  };
  safety_outcome r;
  r.policy = planned;
  r.p_before = r.p_after = p_before;
  if (meets(checked(planned))) {
    r.safe = true;
    r.reason = "the planned policy meets epsilon";
    return r;
  }
  log("repair loop (forbid the actions entering \"unsafe\" on the counterexample, re-plan), at most " +
      std::to_string(o.max_iterations) + " rounds");
  auto t0 = clock::now();
  repair_options ro;
  ro.epsilon = o.epsilon;
  ro.max_iterations = o.max_iterations;
  ro.discount = o.discount;
  ro.max_paths = o.max_paths;
  r.repair = repair_policy(m, unsafe, planned, ro);
  r.repair_time_s = std::chrono::duration<double>(clock::now() - t0).count();
  for (const repair_step& s : r.repair->steps)
    log("  round " + std::to_string(s.iteration) + " " + s.action + ": P(unsafe) " + std::to_string(s.risk) +
        ", changed " + std::to_string(s.changed_states) + " states");
  r.reason = r.repair->reason;
  if (r.repair->status == repair_status::certified || r.repair->status == repair_status::certified_after_repair) {
    r.step = safety_step::repaired;
    r.policy = r.repair->policy;
  } else if (r.repair->status == repair_status::cannot_assure) {
    r.step = safety_step::cannot_assure;
    r.safe = false;
    return r;
  } else if (o.synthesise) {
    log("constrained synthesis: max reward subject to P(F unsafe) <= epsilon");
    t0 = clock::now();
    constrained_options co;
    co.epsilon = o.epsilon;
    co.discount = o.discount;
    r.synthesis = solve_constrained(m, unsafe, co);
    r.synthesis_time_s = std::chrono::duration<double>(clock::now() - t0).count();
    if (r.synthesis->status == constrained_status::infeasible) {
      r.step = safety_step::cannot_assure;
      r.reason = "no policy meets epsilon: Pmin(F unsafe) = " + std::to_string(r.synthesis->min_risk);
      return r;
    }
    r.policy = r.synthesis->feasible_policy;
    r.step = safety_step::synthesised;
    r.reason = std::string("constrained synthesis: ") + to_string(r.synthesis->status);
  } else {
    r.step = safety_step::failed;
    return r;
  }
  const check_result after = checked(r.policy);
  r.p_after = after.value;
  r.safe = meets(after);
  if (!r.safe && r.step == safety_step::synthesised) r.step = safety_step::failed;
  return r;
}

}  // namespace dtplan::cli
