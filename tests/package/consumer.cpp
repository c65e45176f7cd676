// A user's program: builds a two-state MDP with the public API and checks it.
#include <dtplan/model.hpp>
#include <cstdio>

int main() {
  dtplan::sparse_mdp_builder builder{2, 1};
  builder.add_transition(0, 0, 1, 1.0);
  builder.add_transition(1, 0, 1, 1.0);
  builder.set_reward(0, 0, 1.0);
  builder.set_discount(0.9);
  const dtplan::sparse_mdp m = std::move(builder).build();
  const auto report = dtplan::check_model(m);
  std::printf("consumer: %u states, %u actions, model %s\n", m.num_states(), m.num_actions(),
              report.ok() ? "valid" : "invalid");
  return report.ok() && m.num_states() == 2 ? 0 : 1;
}
