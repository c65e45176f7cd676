#pragma once
/// \file
/// `check_model(m)`: every way a model can be malformed, reported, not thrown.
///
/// Works on any `Mdp`, `Pomdp` or `Dtmc` (explicit or implicit: it enumerates
/// through the concept's expressions). Checks: the discount lies in (0, 1]; every
/// row of T, O and the start distribution has indices in range, strictly
/// increasing, probabilities in [0, 1] and a sum within `tolerance` of one;
/// rewards are finite; DTMC labels and rewards cover every state. At most
/// `max_problems` problems are listed, then the count alone goes on.
/// Complexity: one pass over every row, O(non-zeros).
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/detail/validate.hpp>

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace dtplan {

/// One problem found by `check_model`, with the row it was found in.
struct model_problem {
  std::string what;                     ///< "row sums to 0.9", "index 7 out of range (|S| = 5)", ...
  std::optional<state_index> state;     ///< the row's state (s, or s′ for observation rows)
  std::optional<action_index> action;   ///< the row's action, if any
  [[nodiscard]] std::string to_string() const {
    std::string out;
    if (action) out += "action " + std::to_string(*action) + ", ";
    if (state) out += "state " + std::to_string(*state) + ": ";
    return out + what;
  }
};

struct model_report {
  std::vector<model_problem> problems;  ///< the first `max_problems` problems
  std::size_t num_problems = 0;         ///< all problems found
  [[nodiscard]] bool ok() const noexcept { return num_problems == 0; }
  /// One problem per line; "ok" when there are none.
  [[nodiscard]] std::string to_string() const {
    if (ok()) return "ok";
    std::string out;
    for (const auto& p : problems) out += p.to_string() + "\n";
    if (num_problems > problems.size())
      out += "... and " + std::to_string(num_problems - problems.size()) + " more\n";
    return out;
  }
};

struct check_options {
  real tolerance = default_sum_tolerance;
  std::size_t max_problems = 100;
};

namespace detail {

class report_writer {
 public:
  report_writer(model_report& r, std::size_t max) : report_(r), max_(max) {}
  void add(std::string what, std::optional<state_index> s = {}, std::optional<action_index> a = {}) {
    if (report_.problems.size() < max_) report_.problems.push_back({std::move(what), s, a});
    ++report_.num_problems;
  }

  template <Distribution D>
  void check_row(const D& row, std::size_t bound, const char* index_name, real tolerance, const std::string& row_name,
                 std::optional<state_index> s, std::optional<action_index> a) {
    real sum = 0.0;
    bool first = true;
    std::uint32_t previous = 0;
    for (auto [i, p] : row) {
      if (i >= bound)
        add(std::string(index_name) + " index " + std::to_string(i) + " out of range (" + std::to_string(bound) +
                " " + index_name + "s)", s, a);
      else if (!first && i <= previous)
        add(std::string(index_name) + " index " + std::to_string(i) + " repeated or out of order in " + row_name, s, a);
      if (!(p >= 0.0 && p <= 1.0))
        add("probability " + number(p) + " of " + index_name + " " + std::to_string(i) + " is not in [0, 1]", s, a);
      sum += p;
      previous = i;
      first = false;
    }
    if (!(std::abs(sum - 1.0) <= tolerance))
      add(row_name + " sums to " + number(sum) + ", not 1 (tolerance " + number(tolerance) + ")", s, a);
  }

 private:
  model_report& report_;
  std::size_t max_;
};

}  // namespace detail

template <class M>
  requires Mdp<M> || Dtmc<M>
[[nodiscard]] model_report check_model(const M& m, check_options options = {}) {
  model_report report;
  detail::report_writer out(report, options.max_problems);
  const std::size_t num_states = m.num_states();
  if constexpr (Mdp<M>) {
    const real g = m.discount();
    if (!(g > 0.0 && g <= 1.0)) out.add("discount " + detail::number(g) + " is not in (0, 1]");
    const std::size_t num_actions = m.num_actions();
    if (num_states == 0) out.add("the model has no states");
    if (num_actions == 0) out.add("the model has no actions");
    for (std::size_t s = 0; s < num_states; ++s)
      for (std::size_t a = 0; a < num_actions; ++a) {
        const auto si = static_cast<state_index>(s);
        const auto ai = static_cast<action_index>(a);
        out.check_row(m.transition(si, ai), num_states, "state", options.tolerance, "the transition row", si, ai);
        const real r = m.reward(si, ai);
        if (!std::isfinite(r)) out.add("reward " + detail::number(r) + " is not finite", si, ai);
      }
    if constexpr (Pomdp<M>) {
      const std::size_t num_observations = m.num_observations();
      if (num_observations == 0) out.add("the model has no observations");
      for (std::size_t a = 0; a < num_actions; ++a)
        for (std::size_t s = 0; s < num_states; ++s) {
          const auto si = static_cast<state_index>(s);
          const auto ai = static_cast<action_index>(a);
          out.check_row(m.observation(ai, si), num_observations, "observation", options.tolerance,
                        "the observation row", si, ai);
        }
      out.check_row(m.initial_belief(), num_states, "state", options.tolerance, "the start belief", {}, {});
    } else if constexpr (TabularMdp<M>) {
      out.check_row(m.initial_distribution(), num_states, "state", options.tolerance, "the start distribution", {}, {});
    } else {
      if (m.initial_state() >= num_states)
        out.add("initial state " + std::to_string(m.initial_state()) + " out of range");
    }
  } else {
    if (num_states == 0) out.add("the chain has no states");
    for (std::size_t s = 0; s < num_states; ++s) {
      const auto si = static_cast<state_index>(s);
      out.check_row(m.successors(si), num_states, "state", options.tolerance, "the transition row", si, {});
    }
    out.check_row(m.initial_distribution(), num_states, "state", options.tolerance, "the start distribution", {}, {});
    const auto rewards = m.state_rewards();
    if (!rewards.empty() && rewards.size() != num_states)
      out.add("state rewards cover " + std::to_string(rewards.size()) + " states, not " + std::to_string(num_states));
    for (std::size_t s = 0; s < rewards.size(); ++s)
      if (!std::isfinite(rewards[s]))
        out.add("state reward " + detail::number(rewards[s]) + " is not finite", static_cast<state_index>(s));
  }
  return report;
}

}  // namespace dtplan
