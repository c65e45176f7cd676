// The README's example: a catch task composed from components (the paper's, with the L1 distance
// cost in the reward slot), planned, checked for safety and simulated. Prints one line per stage.
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/sim.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/induced_dtmc.hpp>

#include <cstdio>

using namespace dtplan;

struct my_task : paper_task {  // one slot changed; workspace, trajectory, noise, human, controller as the paper's
  using reward = weighted_sum<distance_cost<l1>, unsafe_penalty, goal_bonus>;
};

int main() {
  const auto paper = paper_parameters(/*sigma=*/1.0, /*human_arm=*/true);
  mdp<my_task>::parameters p{.workspace = paper.workspace, .trajectory = paper.trajectory, .noise = paper.noise,
                             .human = paper.human, .controller = paper.controller, .catching = paper.catching,
                             .start_hand = paper.start_hand};
  p.reward.term<0>().scale = diagonal<l1>(p.workspace.region());
  p.reward.term<1>().cost = 50.0;
  p.reward.term<2>().bonus = 500.0;
  const mdp<my_task> task(p);

  const sparse_mdp m = materialise(task);                                   // the explicit tables
  const mdp_solution plan = solve(value_iteration{.epsilon = 1e-6}, m);     // plan
  auto chain = induce(m, plan.policy);                                      // the policy's DTMC
  state_set unsafe(m.num_states());
  for (state_index s = 0; s < m.num_states(); ++s)
    if (task.is_unsafe(s)) unsafe.insert(s);
  chain.add_label("unsafe", unsafe);
  const real risk = check(chain, "P=? [ F \"unsafe\" ]").value;            // check
  const auto sim = simulate(task, grid_agent{}, plan.policy, {.episodes = 1000, .seed = 1, .sigma = 0.02});

  std::printf("%zu states, %zu actions; value iteration %s in %zu sweeps\n", static_cast<std::size_t>(m.num_states()),
              static_cast<std::size_t>(m.num_actions()),
              std::string(to_string(plan.status)).c_str(), plan.iterations);
  std::printf("P(F unsafe) = %.4f; simulated: catch rate %.3f, collision rate %.3f\n", risk, sim.catch_rate,
              sim.collision_rate);
  return plan.status == solver_status::converged ? 0 : 1;
}
