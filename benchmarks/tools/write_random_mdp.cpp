// Writes a random sparse MDP of the benchmark specification (tests/solver/generators.hpp;
// ../shared/facts/aitoolbox.md) as the .meta/.trans/.rew text that AI-Toolbox's mdp_bench reads, so that
// both tools sweep the same model in the same run (benchmarks/sweep_vs_aitoolbox.sh).
//
//   write_random_mdp STATES BASE     writes BASE.meta, BASE.trans, BASE.rew (16 actions, 8 successors,
//                                    seed 20240601, discount 0.95)
#include "../../tests/solver/generators.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s STATES BASE\n", argv[0]);
    return 2;
  }
  const long states = std::strtol(argv[1], nullptr, 10);
  if (states <= 0 || states > 100'000'000) {
    std::fprintf(stderr, "write_random_mdp: STATES must be a count from 1 to 1e8, got '%s'\n", argv[1]);
    return 2;
  }
  const std::string base = argv[2];
  constexpr dtplan::action_index actions = 16;
  const dtplan::sparse_mdp m =
      dtplan::test::random_sparse_mdp(static_cast<dtplan::state_index>(states), actions, 8, 20240601);
  const auto open = [](const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f) {
      std::perror(path.c_str());
      std::exit(1);
    }
    return f;
  };
  std::vector<char> buffer(1 << 22);
  FILE* trans = open(base + ".trans");
  std::setvbuf(trans, buffer.data(), _IOFBF, buffer.size());
  for (dtplan::state_index s = 0; s < m.num_states(); ++s)
    for (dtplan::action_index a = 0; a < actions; ++a)
      for (auto [t, p] : m.transition(s, a)) std::fprintf(trans, "%u %u %u %.17g\n", a, s, t, p);
  FILE* rew = open(base + ".rew");
  for (dtplan::state_index s = 0; s < m.num_states(); ++s)
    for (dtplan::action_index a = 0; a < actions; ++a) std::fprintf(rew, "%u %u %.17g\n", a, s, m.reward(s, a));
  FILE* meta = open(base + ".meta");
  std::fprintf(meta, "S=%u\nA=%u\ndiscount=%.17g\ngenerator=random K=8 seed=20240601\nnnz=%zu\n", m.num_states(),
               actions, m.discount(), m.num_transitions());
  const bool ok = std::fclose(trans) == 0 && std::fclose(rew) == 0 && std::fclose(meta) == 0;
  if (!ok) std::perror("write_random_mdp");
  return ok ? 0 : 1;
}
