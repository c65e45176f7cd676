#pragma once
/// \file
/// `check_policy(m, policy, property, labels, options)`: sound bounds on a probability or an
/// expected reward under an alpha-vector policy of a POMDP itself (the agent updating its belief
/// and playing the best vector's action), and `check_controller` for a finite-state controller.
///
/// Method: the belief-space Markov chain of the policy is explored from b0
/// (verify/belief_exploration.hpp: the likeliest beliefs first by default, stored compactly) until
/// `budget` beliefs are expanded or the memory estimate reaches `max_memory_bytes`; beliefs left
/// unexpanded form the frontier. The product of the POMDP with this partial controller
/// (controller_product.hpp) is checked twice by the ordinary checker, with the frontier read at
/// either end of what it could hide.
///
/// Probabilities (`P`): the frontier is read as never satisfying the path formula and as always
/// satisfying it. For `φ U ψ` (and `F ψ`, bounded or not) these are `φ U ψ` and `φ U (ψ ∨ frontier)`;
/// for `G φ`, `G (φ ∧ ¬frontier)` and `G φ`; `X φ` needs neither (the labels of a frontier pair are
/// those of its state, and one step never leaves the explored part). Every value the frontier
/// could hide lies in [0, 1], and these operators are monotone in their target, so the two answers
/// (each widened by the checker's own error bound) bracket the exact probability. A frontier pair
/// whose state cannot reach the target under any actions (a backward search on the model's graph)
/// is decided there and widens nothing (`frontier_options`).
///
/// Expected rewards (`R`; the reward of a pair (s, n) is the model's R(s, action(n)), as the
/// product chain carries it). A frontier pair at model state s is given an interval [L(s), U(s)] for
/// the reward still to come, chosen to be sound whatever the policy does after it:
///   * `C<=k` and `I=k`: every step left earns a reward in [r_min, r_max], the smallest and largest
///     R(s, a) of the model; the frontier pair becomes absorbing with reward r_min (lower chain) or
///     r_max (upper chain) per step, which is exactly "each remaining step at one end";
///   * `F ψ` (PRISM's semantics: infinite where ψ is reached with probability below 1; rewards must
///     be non-negative, as the checker requires): with d_min(s) the fewest steps from s to ψ and
///     d_max(s) the most (over every action sequence, on the model's graph: d_max is infinite when a
///     cycle outside ψ is reachable from s outside ψ, d_min when ψ cannot be reached),
///     L(s) = d_min(s)·r_min and U(s) = d_max(s)·r_max, U infinite when d_max is; L is infinite
///     exactly when ψ is unreachable from s, where the reward is indeed infinite. A finite value is
///     put on the pair as its reward before one step into an absorbing target; an infinite one
///     leaves the pair absorbing outside ψ, so the checker returns infinity when it is reached.
///     For a task with a horizon (the catch task's ball leaves in a known number of steps) U is
///     finite; for a model with cycles it is usually [d_min·r_min, ∞): the bound is sound but the
///     upper end says nothing until the exploration closes.
/// The answers are bounds on the expected reward at b0; lower ≤ upper, both may be infinite.
///
/// The contract is `dtplan check`'s: `value` ± `error_bound`; for `P⋈p` and `R⋈r`, `holds` is proved
/// when both ends agree, and `undecided` is set when the bound lies between them.
///
/// Beliefs are computed in floating point, as the policy runs them; with `merge_tolerance` 0 (the
/// default) two beliefs are one node only when every probability is bit-for-bit equal, so no merge
/// changes the chain. A positive tolerance merges nearly equal beliefs (a smaller chain, but then
/// the bounds are for the merged controller, an approximation of the policy).
///
/// Operands of the path formula (and the target of `R [ F ψ ]`) are Boolean combinations of labels
/// (no nested P or R: their value at the frontier is unknown).
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/finite_state_controller.hpp>
#include <dtplan/verify/belief_exploration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/controller_product.hpp>
#include <dtplan/verify/detail/frontier_steps.hpp>
#include <dtplan/verify/pctl.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>

namespace dtplan {

struct policy_check_options {
  std::size_t budget = 100'000;  ///< beliefs expanded at most (at least 1)
  real merge_tolerance = 0.0;    ///< see the file comment: 0 keeps the chain exact
  std::size_t max_memory_bytes = 0;  ///< cap on the exploration's memory estimate (0: none); see belief_exploration.hpp
  exploration_order order = exploration_order::most_probable_first;
  verify_options verify = {.precision = 1e-9};  ///< the checker's options on the product chain
  product_options product = {};
};

struct policy_check_result {
  real lower = 0.0, upper = 1.0;  ///< sound bounds on the probability (or expected reward) at b0
  real value = 0.5;               ///< (lower + upper) / 2
  real error_bound = 0.5;         ///< (upper − lower) / 2
  bool is_query = true;
  bool is_reward = false;  ///< an `R` property: lower and upper may be infinite
  bool holds = false;      ///< P⋈p: the bound holds (proved unless `undecided`, else the midpoint's answer)
  bool undecided = false;  ///< P⋈p: the bound lies within [lower, upper]
  std::size_t explored_beliefs = 0;  ///< beliefs expanded
  std::size_t frontier_beliefs = 0;  ///< beliefs reached and not expanded
  std::size_t merged = 0;            ///< successor beliefs found equal to an explored one
  std::size_t memory_bytes = 0;      ///< the exploration's memory estimate at its end (belief_exploration.hpp)
  exploration_stop stop = exploration_stop::complete;  ///< why the exploration stopped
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
      throw error({.message = "unknown label \"" + f.name + "\"", .where = source_location{"property", 1, f.column},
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
  throw error({.message = "a nested P or R operator", .where = source_location{"property", 1, f.column}});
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


/// [L(s), U(s)] of the file comment for the reward formula of `top`.
template <Pomdp M>
frontier_reward_bounds reward_frontier(const M& m, const pctl::state_formula& top,
                                       std::span<const std::pair<std::string, state_set>> labels) {
  const auto [rmin, rmax] = reward_range(m);
  const std::size_t n = m.num_states();
  frontier_reward_bounds out;
  if (top.reward.op != pctl::reward_formula::kind::reachability) {
    out.per_step = true;
    out.lower.assign(n, rmin);
    out.upper.assign(n, rmax);
    return out;
  }
  if (rmin < 0.0)
    throw error({.message = "expected rewards to reach a target need non-negative rewards",
                 .where = source_location{"property", 1, top.column}, .expected = "every R(s, a) >= 0",
                 .found = "a smallest reward of " + std::to_string(rmin),
                 .hint = "check R=? [ C<=k ] or R=? [ I=k ], which take rewards of any sign"});
  state_set target(n);
  for (state_index s = 0; s < n; ++s) target.set(s, holds_at(*top.reward.target, labels, s));
  const auto [dmin, dmax] = steps_to(m, target);
  constexpr real inf = std::numeric_limits<real>::infinity();
  out.lower.resize(n), out.upper.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    out.lower[s] = dmin[s] == inf ? inf : dmin[s] * rmin;
    out.upper[s] = dmax[s] == inf ? inf : dmax[s] * rmax;
  }
  return out;
}

/// The product with each frontier pair (labelled `frontier`) given `value` of its model state: on
/// an absorbing pair per step (`per_step`), or as its reward before one step into the absorbing
/// state labelled `done` (appended last); an infinite value leaves the pair absorbing, without reward.
inline sparse_dtmc with_frontier_values(const product_chain& product, const std::string& frontier,
                                        std::span<const real> value, bool per_step, const std::string& done) {
  const sparse_dtmc& d = product.dtmc;
  const state_index n = d.num_states();
  const state_set& open = d.label(frontier);
  const auto offsets = d.row_offsets();
  const auto columns = d.columns();
  const auto probabilities = d.probabilities();
  std::vector<nnz_index> new_offsets{0};
  std::vector<state_index> new_columns;
  std::vector<real> new_probabilities;
  new_columns.reserve(columns.size() + 1), new_probabilities.reserve(columns.size() + 1);
  std::vector<real> rewards(n + 1, 0.0);
  const auto old_rewards = d.state_rewards();
  for (state_index i = 0; i < n; ++i) {
    if (!open.contains(i)) {
      for (nnz_index k = offsets[i]; k < offsets[i + 1]; ++k)
        new_columns.push_back(columns[k]), new_probabilities.push_back(probabilities[k]);
      if (!old_rewards.empty()) rewards[i] = old_rewards[i];
    } else {
      const real v = value[product.states[i].state];
      const bool finite = std::isfinite(v);
      new_columns.push_back(per_step || !finite ? i : n);
      new_probabilities.push_back(1.0);
      rewards[i] = finite ? v : 0.0;
    }
    new_offsets.push_back(new_columns.size());
  }
  new_columns.push_back(n), new_probabilities.push_back(1.0);
  new_offsets.push_back(new_columns.size());
  std::vector<std::pair<std::string, state_set>> labels;
  for (const auto& [name, set] : d.labels()) {
    state_set grown(n + 1);
    for (state_index i : set.members()) grown.insert(i);
    labels.emplace_back(name, std::move(grown));
  }
  state_set last(n + 1);
  last.insert(n);
  labels.emplace_back(done, std::move(last));
  return sparse_dtmc(n + 1, std::move(new_offsets), std::move(new_columns), std::move(new_probabilities),
                     d.initial_distribution(), std::move(labels), std::move(rewards));
}

/// Bounds on an `R` property over the product (see the file comment).
inline policy_check_result check_product_reward_bounds(const product_chain& product, const pctl::property& property,
                                                       const frontier_reward_bounds& bounds,
                                                       const policy_check_options& options) {
  const pctl::state_formula& top = *property.formula;
  using k = pctl::state_formula::kind;
  if (top.reward.op == pctl::reward_formula::kind::reachability && has_operator(*top.reward.target))
    throw error({.message = "a nested P or R operator in the reward's target", .where = source_location{"property", 1, top.reward.target->column},
                 .expected = "labels combined with !, &, |, =>", .found = pctl::to_string(*top.reward.target),
                 .hint = "its value at unexplored beliefs is unknown, so no sound bound follows"});
  const std::string& frontier = options.product.frontier_label;
  const std::string done = frontier + "_done";
  auto query = std::make_shared<pctl::state_formula>(top);
  query->cmp = pctl::comparison::query;
  if (!bounds.per_step) query->reward.target = binary(k::disjunction, top.reward.target, frontier_formula(done));
  const pctl::property q{query, property.text};
  constexpr real inf = std::numeric_limits<real>::infinity();
  auto end = [&](const std::vector<real>& value, bool upper) {
    const sparse_dtmc chain = with_frontier_values(product, frontier, value, bounds.per_step, done);
    const check_result r = check(chain, q, options.verify);
    const real v = std::isinf(r.value) ? r.value : (upper ? r.value + r.error_bound : r.value - r.error_bound);
    return std::pair{v, r.status};
  };
  const auto [lo, lo_status] = end(bounds.lower, false);
  const auto [hi, hi_status] = end(bounds.upper, true);
  policy_check_result r;
  r.is_reward = true;
  r.lower = lo;
  r.upper = std::max(hi, lo);
  if (std::isinf(r.lower) || std::isinf(r.upper)) {
    r.value = r.lower == r.upper ? r.lower : (std::isinf(r.upper) ? inf : r.lower);
    r.error_bound = r.lower == r.upper ? 0.0 : inf;
  } else {
    r.value = r.lower + (r.upper - r.lower) / 2;
    r.error_bound = (r.upper - r.lower) / 2;
  }
  r.status = static_cast<int>(lo_status) > static_cast<int>(hi_status) ? lo_status : hi_status;
  return r;
}

}  // namespace detail

/// Bounds on `property` over a product chain whose frontier pairs carry
/// `options.product.frontier_label`: a `P` operator, or an `R` operator when `rewards` gives the
/// frontier's reward intervals (and the product has one frontier state per model state,
/// `product_options::frontier_per_state`). Throws for properties outside the fragment in the file comment.
[[nodiscard]] inline policy_check_result check_product_bounds(const product_chain& product, const pctl::property& property,
                                                              const policy_check_options& options = {},
                                                              const detail::frontier_reward_bounds* rewards = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  if (!property.formula) throw error("empty property");
  const pctl::state_formula& top = *property.formula;
  using k = pctl::state_formula::kind;
  if (top.op != k::probability && top.op != k::reward)
    throw error({.message = "check-policy bounds a P or an R operator", .where = source_location{"property", 1, top.column},
                 .expected = "P=? [ ... ], P~p [ ... ], R=? [ F ... ], R~r [ C<=k ] ...", .found = pctl::to_string(top),
                 .hint = "put the Boolean combination inside P [ ... ]"});
  policy_check_result r;
  if (top.op == k::reward) {
    if (!rewards)
      throw error({.message = "bounds on an expected reward need the frontier's reward intervals",
                   .where = source_location{"property", 1, top.column},
                   .hint = "use check_policy or check_controller, which compute them from the model"});
    r = detail::check_product_reward_bounds(product, property, *rewards, options);
  } else {
    const pctl::path_formula& path = top.path;
    for (const auto* operand : {path.left.get(), path.right.get()})
      if (operand && detail::has_operator(*operand))
        throw error({.message = "a nested P or R operator inside the path formula", .where = source_location{"property", 1, operand->column},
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
    r.lower = std::clamp(lo.value - lo.error_bound, real{0}, real{1});
    r.upper = std::clamp(hi.value + hi.error_bound, real{0}, real{1});
    r.upper = std::max(r.upper, r.lower);
    r.value = r.lower + (r.upper - r.lower) / 2;
    r.error_bound = (r.upper - r.lower) / 2;
    r.status = static_cast<int>(lo.status) > static_cast<int>(hi.status) ? lo.status : hi.status;
  }
  r.is_query = property.is_query();
  if (!r.is_query) {
    const bool at_lower = pctl::satisfies(r.lower, top.cmp, top.bound), at_upper = pctl::satisfies(r.upper, top.cmp, top.bound);
    r.undecided = at_lower != at_upper;
    // With an infinite end the midpoint is that end (check_product_reward_bounds), so this stays defined.
    r.holds = r.undecided ? pctl::satisfies(r.value, top.cmp, top.bound) : at_lower;
  }
  r.product_states = product.states.size();
  r.product_transitions = product.dtmc.num_transitions();
  r.frontier_states = product.frontier_states;
  r.complete = product.frontier_states == 0;
  r.check_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.time_s = r.check_s;
  return r;
}

namespace detail {

/// The product options and, for an `R` property, the frontier's reward intervals, for `property` on `m`.
template <Pomdp M>
std::pair<product_options, std::optional<frontier_reward_bounds>> prepare_bounds(
    const M& m, const pctl::property& property, std::span<const std::pair<std::string, state_set>> labels,
    const product_options& options) {
  if (!property.formula) throw error("empty property");
  if (property.formula->op != pctl::state_formula::kind::reward) return {frontier_options(m, property, labels, options), {}};
  product_options o = options;
  o.frontier_per_state = true;
  o.frontier_filter = {};  // every open pair carries its interval (those are exact where the target is decided)
  return {std::move(o), reward_frontier(m, *property.formula, labels)};
}

}  // namespace detail

/// Bounds on `property` for the POMDP `m` run by the controller `c` (exact when no node is open).
template <Pomdp M>
[[nodiscard]] policy_check_result check_controller(const M& m, const finite_state_controller& c, const pctl::property& property,
                                                   std::span<const std::pair<std::string, state_set>> labels,
                                                   const policy_check_options& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  const auto [product_opts, rewards] = detail::prepare_bounds(m, property, labels, options.product);
  const product_chain product = make_product(m, c, labels, product_opts);
  const double built = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  policy_check_result r = check_product_bounds(product, property, options, rewards ? &*rewards : nullptr);
  r.exploration_s = built;
  r.time_s = built + r.check_s;
  for (controller_node n = 0; n < c.num_nodes(); ++n) (c.is_open(n) ? r.frontier_beliefs : r.explored_beliefs) += 1;
  r.stop = r.frontier_beliefs > 0 ? exploration_stop::budget : exploration_stop::complete;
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
  // The property and labels first: a bad property is reported before a long exploration.
  const auto [product_opts, rewards] = detail::prepare_bounds(m, property, labels, options.product);
  const belief_exploration x = explore_beliefs(m, policy,
                                               {.max_beliefs = options.budget,
                                                .max_memory_bytes = options.max_memory_bytes,
                                                .merge_tolerance = options.merge_tolerance,
                                                .order = options.order});
  const product_chain product = make_product(m, x.controller, labels, product_opts);
  const double built = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  policy_check_result r = check_product_bounds(product, property, options, rewards ? &*rewards : nullptr);
  r.explored_beliefs = x.expanded;
  r.frontier_beliefs = x.frontier;
  r.merged = x.merged;
  r.memory_bytes = x.memory_bytes;
  r.stop = x.stop;
  r.exploration_s = built;
  r.time_s = built + r.check_s;
  return r;
}

}  // namespace dtplan
