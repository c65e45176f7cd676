#pragma once
/// \file
/// `check_policy(m, policy, property, labels, options)`: sound bounds on a probability under an
/// alpha-vector policy of a POMDP itself (the agent updating its belief and playing the best
/// vector's action), and `check_controller` for a finite-state controller.
///
/// Method: the belief-space Markov chain of the policy is explored from b0, breadth first, until
/// `budget` beliefs are expanded (`make_policy_graph` with no depth limit); beliefs left unexpanded
/// form the frontier. The product of the POMDP with this partial controller (controller_product.hpp)
/// is checked twice by the ordinary checker: with the frontier read as never satisfying the path
/// formula and as always satisfying it. For `φ U ψ` (and `F ψ`, bounded or not) these are `φ U ψ`
/// and `φ U (ψ ∨ frontier)`; for `G φ`, `G (φ ∧ ¬frontier)` and `G φ`; `X φ` needs neither (the
/// labels of a frontier pair are those of its state, and one step never leaves the explored part).
/// Every value the frontier could hide lies in [0, 1], and these operators are monotone in their
/// target, so the two answers (each widened by the checker's own error bound) bracket the exact
/// probability. They meet once the exploration closes (no frontier left). A frontier pair whose
/// state cannot reach the target under any actions (a backward search on the model's graph) is
/// decided there and widens nothing (`frontier_options`).
///
/// The contract is `dtplan check`'s: `value` ± `error_bound`; for `P⋈p`, `holds` is proved when both
/// ends agree, and `undecided` is set when p lies between them.
///
/// Beliefs are computed in floating point, as the policy runs them; with `merge_tolerance` 0 (the
/// default) two beliefs are one node only when every probability is bit-for-bit equal, so no merge
/// changes the chain. A positive tolerance merges nearly equal beliefs (a smaller chain, but then
/// the bounds are for the merged controller, an approximation of the policy).
///
/// Operands of the path formula are Boolean combinations of labels (no nested P or R: their value
/// at the frontier is unknown); rewards (`R`) are not bounded yet.
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/finite_state_controller.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/controller_product.hpp>
#include <dtplan/verify/pctl.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <algorithm>
#include <chrono>
#include <memory>
#include <span>
#include <string>
#include <utility>

namespace dtplan {

struct policy_check_options {
  std::size_t budget = 100'000;  ///< beliefs expanded at most (at least 1)
  real merge_tolerance = 0.0;    ///< see the file comment: 0 keeps the chain exact
  verify_options verify = {.precision = 1e-9};  ///< the checker's options on the product chain
  product_options product = {};
};

struct policy_check_result {
  real lower = 0.0, upper = 1.0;  ///< sound bounds on the probability at b0
  real value = 0.5;               ///< (lower + upper) / 2
  real error_bound = 0.5;         ///< (upper − lower) / 2
  bool is_query = true;
  bool holds = false;      ///< P⋈p: the bound holds (proved unless `undecided`, else the midpoint's answer)
  bool undecided = false;  ///< P⋈p: the bound lies within [lower, upper]
  std::size_t explored_beliefs = 0;  ///< beliefs expanded
  std::size_t frontier_beliefs = 0;  ///< beliefs reached and not expanded
  std::size_t merged = 0;            ///< successor beliefs found equal to an explored one
  std::size_t product_states = 0, product_transitions = 0, frontier_states = 0;
  bool complete = false;             ///< no frontier: lower and upper differ by the checker's error only
  check_status status = check_status::exact;
  double exploration_s = 0.0, check_s = 0.0, time_s = 0.0;
};

namespace detail {

inline bool has_operator(const pctl::state_formula& f) {
  using k = pctl::state_formula::kind;
  if (f.op == k::probability || f.op == k::reward) return true;
  return (f.left && has_operator(*f.left)) || (f.right && has_operator(*f.right));
}

inline pctl::formula_ptr frontier_formula(const std::string& name) {
  auto f = std::make_shared<pctl::state_formula>();
  f->op = pctl::state_formula::kind::label;
  f->name = name;
  return f;
}

inline pctl::formula_ptr binary(pctl::state_formula::kind op, pctl::formula_ptr a, pctl::formula_ptr b) {
  auto f = std::make_shared<pctl::state_formula>();
  f->op = op;
  f->left = std::move(a);
  f->right = std::move(b);
  f->column = f->left->column;
  return f;
}

/// The query P=? [ path ] of `top` with `path` in place of its own.
inline pctl::property probability_query(const pctl::state_formula& top, pctl::path_formula path, const std::string& text) {
  auto f = std::make_shared<pctl::state_formula>(top);
  f->cmp = pctl::comparison::query;
  f->path = std::move(path);
  return {f, text};
}

/// The truth of a Boolean combination of labels at model state s.
inline bool holds_at(const pctl::state_formula& f, std::span<const std::pair<std::string, state_set>> labels, state_index s) {
  using k = pctl::state_formula::kind;
  switch (f.op) {
    case k::constant: return f.value;
    case k::label:
      for (const auto& [name, set] : labels)
        if (name == f.name) return set.contains(s);
      throw error({.message = "unknown label \"" + f.name + "\"", .where = {"property", 1, f.column},
                   .expected = labels.empty() ? std::string("a label (none is defined)") : "one of the labels given",
                   .hint = "define it in the labels file (LABEL: STATE STATE ...), or name a state of the model"});
    case k::negation: return !holds_at(*f.left, labels, s);
    case k::conjunction: return holds_at(*f.left, labels, s) && holds_at(*f.right, labels, s);
    case k::disjunction: return holds_at(*f.left, labels, s) || holds_at(*f.right, labels, s);
    case k::implication: return !holds_at(*f.left, labels, s) || holds_at(*f.right, labels, s);
    case k::equivalence: return holds_at(*f.left, labels, s) == holds_at(*f.right, labels, s);
    case k::probability:
    case k::reward: break;
  }
  throw error({.message = "a nested P or R operator", .where = {"property", 1, f.column}});
}

/// The model states from which the path formula's outcome is open: for `φ U ψ`, those that reach ψ
/// through φ-states under some actions (elsewhere the probability is 0 whatever the controller
/// does); for `G φ`, those that reach ¬φ. Backward search over every action's transitions.
template <Pomdp M>
state_set undecided_states(const M& m, const pctl::path_formula& path,
                           std::span<const std::pair<std::string, state_set>> labels) {
  const state_index n = m.num_states();
  state_set target(n), through(n, true);
  for (state_index s = 0; s < n; ++s) {
    if (path.op == pctl::path_formula::kind::until) {
      target.set(s, holds_at(*path.right, labels, s));
      if (path.left) through.set(s, holds_at(*path.left, labels, s));
    } else {
      target.set(s, !holds_at(*path.right, labels, s));
    }
  }
  std::vector<std::vector<state_index>> predecessors(n);
  for (state_index s = 0; s < n; ++s)
    for (action_index a = 0; a < m.num_actions(); ++a)
      for (auto [t, p] : m.transition(s, a))
        if (p > 0.0 && t != s) predecessors[t].push_back(s);
  state_set seen = target;
  std::vector<state_index> stack = target.members();
  while (!stack.empty()) {
    const state_index t = stack.back();
    stack.pop_back();
    for (state_index s : predecessors[t])
      if (!seen.contains(s) && through.contains(s)) seen.insert(s), stack.push_back(s);
  }
  return seen;
}

/// Product options whose frontier filter leaves out the states where `property` is decided.
template <Pomdp M>
product_options frontier_options(const M& m, const pctl::property& property,
                                 std::span<const std::pair<std::string, state_set>> labels, product_options options) {
  if (!property.formula || property.formula->op != pctl::state_formula::kind::probability) return options;
  const pctl::path_formula& path = property.formula->path;
  if (path.op == pctl::path_formula::kind::next) return options;
  for (const auto* operand : {path.left.get(), path.right.get()})
    if (operand && has_operator(*operand)) return options;  // check_product_bounds reports it
  state_set open = undecided_states(m, path, labels);
  if (options.frontier_filter.size() != 0) open &= options.frontier_filter;
  options.frontier_filter = std::move(open);
  return options;
}

}  // namespace detail

/// Bounds on `property` (a `P` operator) over a product chain whose frontier pairs carry
/// `options.product.frontier_label`. Throws for properties outside the fragment in the file comment.
[[nodiscard]] inline policy_check_result check_product_bounds(const product_chain& product, const pctl::property& property,
                                                              const policy_check_options& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  if (!property.formula) throw error("empty property");
  const pctl::state_formula& top = *property.formula;
  using k = pctl::state_formula::kind;
  if (top.op != k::probability)
    throw error({.message = "check-policy bounds probabilities only", .where = {"property", 1, top.column},
                 .expected = "P=? [ ... ] or P~p [ ... ]", .found = pctl::to_string(top),
                 .hint = "expected rewards of a POMDP policy are not bounded yet"});
  const pctl::path_formula& path = top.path;
  for (const auto* operand : {path.left.get(), path.right.get()})
    if (operand && detail::has_operator(*operand))
      throw error({.message = "a nested P or R operator inside the path formula", .where = {"property", 1, operand->column},
                   .expected = "labels combined with !, &, |, =>", .found = pctl::to_string(*operand),
                   .hint = "its value at unexplored beliefs is unknown, so no sound bound follows"});
  const std::string& frontier = options.product.frontier_label;
  pctl::path_formula low = path, high = path;
  if (path.op == pctl::path_formula::kind::until) {
    high.right = detail::binary(k::disjunction, path.right, detail::frontier_formula(frontier));
  } else if (path.op == pctl::path_formula::kind::globally) {
    auto not_frontier = std::make_shared<pctl::state_formula>();
    not_frontier->op = k::negation;
    not_frontier->left = detail::frontier_formula(frontier);
    low.right = detail::binary(k::conjunction, path.right, not_frontier);
  }
  const check_result lo = check(product.dtmc, detail::probability_query(top, low, property.text), options.verify);
  const check_result hi = path.op == pctl::path_formula::kind::next
                              ? lo
                              : check(product.dtmc, detail::probability_query(top, high, property.text), options.verify);
  policy_check_result r;
  r.lower = std::clamp(lo.value - lo.error_bound, real{0}, real{1});
  r.upper = std::clamp(hi.value + hi.error_bound, real{0}, real{1});
  r.upper = std::max(r.upper, r.lower);
  r.value = r.lower + (r.upper - r.lower) / 2;
  r.error_bound = (r.upper - r.lower) / 2;
  r.is_query = property.is_query();
  if (!r.is_query) {
    const bool at_lower = pctl::satisfies(r.lower, top.cmp, top.bound), at_upper = pctl::satisfies(r.upper, top.cmp, top.bound);
    r.undecided = at_lower != at_upper;
    r.holds = r.undecided ? pctl::satisfies(r.value, top.cmp, top.bound) : at_lower;
  }
  r.status = static_cast<int>(lo.status) > static_cast<int>(hi.status) ? lo.status : hi.status;
  r.product_states = product.states.size();
  r.product_transitions = product.dtmc.num_transitions();
  r.frontier_states = product.frontier_states;
  r.complete = product.frontier_states == 0;
  r.check_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.time_s = r.check_s;
  return r;
}

/// Bounds on `property` for the POMDP `m` run by the controller `c` (exact when no node is open).
template <Pomdp M>
[[nodiscard]] policy_check_result check_controller(const M& m, const finite_state_controller& c, const pctl::property& property,
                                                   std::span<const std::pair<std::string, state_set>> labels,
                                                   const policy_check_options& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  const product_chain product = make_product(m, c, labels, detail::frontier_options(m, property, labels, options.product));
  const double built = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  policy_check_result r = check_product_bounds(product, property, options);
  r.exploration_s = built;
  r.time_s = built + r.check_s;
  for (controller_node n = 0; n < c.num_nodes(); ++n) (c.is_open(n) ? r.frontier_beliefs : r.explored_beliefs) += 1;
  return r;
}

/// Bounds on `property` under the belief policy of `policy` on `m`, from b0 (see the file comment).
/// Throws when the budget is 0, the policy does not fit the model, or the property is outside the fragment.
template <Pomdp M>
[[nodiscard]] policy_check_result check_policy(const M& m, const alpha_vector_policy& policy, const pctl::property& property,
                                               std::span<const std::pair<std::string, state_set>> labels,
                                               const policy_check_options& options = {}) {
  if (options.budget == 0)
    throw error({.message = "the belief budget must be at least 1", .hint = "budget 1 expands b0 only"});
  const auto start = std::chrono::steady_clock::now();
  const policy_graph g = make_policy_graph(
      m, policy, {.max_beliefs = options.budget, .merge_tolerance = options.merge_tolerance});
  const product_chain product =
      make_product(m, g.controller(), labels, detail::frontier_options(m, property, labels, options.product));
  const double built = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  policy_check_result r = check_product_bounds(product, property, options);
  r.explored_beliefs = g.expanded;
  r.frontier_beliefs = g.open_nodes();
  r.merged = g.merged;
  r.exploration_s = built;
  r.time_s = built + r.check_s;
  return r;
}

}  // namespace dtplan
