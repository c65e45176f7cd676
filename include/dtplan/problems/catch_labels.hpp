#pragma once
/// \file
/// The catch task's labels as sets of model states, for `dtplan check-policy --labels` and any
/// checker that takes a model file without the task: `unsafe` (the hand hits the human's arm),
/// `goal` (grasped where the ball is catchable and the arm is not hit) and `end` (the last ball
/// sample), the same predicates `dtplan catch` labels its induced chain with. A POMDP task is
/// labelled through its underlying MDP (the labels are over states; observations do not change
/// them). `write_catch_labels` writes them in the `LABEL: STATE ...` format of
/// `io/state_labels.hpp`, states by the names the materialised model declares (`state_name`).
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/state_labels.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace dtplan {

namespace catch_labels_detail {
template <class Task>
const auto& labelled(const Task& task) {
  if constexpr (requires { task.underlying(); }) return task.underlying();
  else return task;
}
}  // namespace catch_labels_detail

/// The task's unsafe, goal and end states (in this order), over its `num_states()` states.
template <class Task>
[[nodiscard]] state_labels catch_labels(const Task& task) {
  const auto& m = catch_labels_detail::labelled(task);
  const std::size_t n = task.num_states();
  state_labels out{{"unsafe", state_set(n)}, {"goal", state_set(n)}, {"end", state_set(n)}};
  for (std::size_t s = 0; s < n; ++s) {
    const auto i = static_cast<state_index>(s);
    if (m.is_unsafe(i)) out[0].second.insert(s);
    if (m.is_goal(i)) out[1].second.insert(s);
    if (m.is_end(i)) out[2].second.insert(s);
  }
  return out;
}

/// Writes `catch_labels(task)` with a header comment, states by `task.state_name`.
template <class Task>
void write_catch_labels(std::ostream& out, const Task& task) {
  std::vector<std::string> names(task.num_states());
  for (std::size_t s = 0; s < names.size(); ++s) names[s] = task.state_name(static_cast<state_index>(s));
  out << "# the catch task's labels (dtplan check-policy --labels): unsafe = the hand hits the human's arm,\n"
         "# goal = grasped where the ball is catchable and the arm is not hit, end = the last ball sample\n";
  write_state_labels(out, catch_labels(task), names);
}

}  // namespace dtplan
