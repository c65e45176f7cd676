#pragma once
/// \file
/// The optional slots of a task config that fix how `mdp<Config>` numbers its states and
/// actions, how the object moves inside the model, and what absorbing states earn.
///
/// A config that names none of them gets the defaults (`sample_major_order`,
/// `advancing_object`, `zero_after_terminal`): dtplan's own catch task. The paper's authors'
/// protocol (their `develop` branch) is the other choice of each:
///
/// ```cpp
/// struct authors_task : paper_task {
///   using state_order = robot_major_order;     // s = robot · K + sample, robot = cell · 2 + grasp
///   using object_motion = static_object;       // nine static-ball problems side by side
///   using terminal_reward = repeat_state_reward;
///   using reward = state_reward<l2>;
/// };
/// ```

namespace dtplan {

/// dtplan's numbering: s = cell + |cells|·(grasp + 2·(K − 1 − sample)), samples backwards so
/// that a Gauss–Seidel sweep meets an advancing object's successors first; a = move + |moves|·grasp;
/// cells as the workspace grid numbers them (x fastest).
struct sample_major_order {};

/// The authors' numbering, every dimension last-fastest: the robot state (x, y, z, grasp) is
/// r = ((i_x·n_y + i_y)·n_z + i_z)·2 + grasp, the combined state s = r·K + sample, and the
/// action a = move·2 + grasp with the moves listed x slowest (the configuration lists them so).
/// Requires `grasp_states::all`.
struct robot_major_order {};

/// The object advances along its trajectory each step (k′ = k + 1 + noise offset), a grasp with
/// the hand open next to it catches it at once (inelastic contact), and the last sample ends
/// the episode.
struct advancing_object {};

/// The object stays at its sample inside the model (the authors' domain): the MDP is K
/// static-object problems side by side; an action moves the hand and sets the grasp flag, and
/// a move the controller leaves in place (off the grid) keeps the whole state, grasp flag
/// included. No sample ends the episode; the noise slot is not used by the transitions.
struct static_object {};

/// Absorbing states earn nothing: R(s, a) = 0 once the episode is over.
struct zero_after_terminal {};

/// Absorbing states keep earning their state reward every step, as the authors' domain file
/// does (R(s, a) = r(s, a, s) there).
struct repeat_state_reward {};

namespace detail {
template <class C> struct state_order_of { using type = sample_major_order; };
template <class C> requires requires { typename C::state_order; }
struct state_order_of<C> { using type = typename C::state_order; };
template <class C> struct object_motion_of { using type = advancing_object; };
template <class C> requires requires { typename C::object_motion; }
struct object_motion_of<C> { using type = typename C::object_motion; };
template <class C> struct terminal_reward_of { using type = zero_after_terminal; };
template <class C> requires requires { typename C::terminal_reward; }
struct terminal_reward_of<C> { using type = typename C::terminal_reward; };
}  // namespace detail

}  // namespace dtplan
