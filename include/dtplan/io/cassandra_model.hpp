#pragma once
/// \file
/// What the Cassandra reader takes and gives: `cassandra_options`, the file's reward statements
/// (`cassandra_reward`) and the result (`cassandra_model`). Apart from the parser so that the other
/// readers that share the options (POMDPX) need not include it.
#include <dtplan/fwd.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace dtplan {

/// How `read_pomdp`, `read_mdp` and `read_cassandra` treat what they read.
struct cassandra_options {
  /// A row of T or O, or the start belief, whose sum is further than this from one is an error.
  real tolerance = 1e-5;
  /// Rows and start beliefs within the tolerance but not exactly one are rescaled to sum one
  /// (and a warning says so). Off: the probabilities are kept exactly as written.
  bool renormalise = true;
  /// Called once per warning (missing discount, renormalised rows, ...); warnings are also
  /// kept in `cassandra_model::warnings`.
  std::function<void(const std::string&)> on_warning{};
  /// Bound on the table cells (rows and entries) the file may make the reader store or visit.
  /// It keeps a short hostile file (`states: 100000000`, `T: * uniform`) from exhausting memory.
  std::size_t max_entries = std::size_t{1} << 28;
};

/// One reward statement R(a, s, s′, o) as the file wrote it; `any` marks a `*`.
/// Row and matrix forms are stored as one entry per value. Values are rewards (costs already negated).
struct cassandra_reward {
  static constexpr std::uint32_t any = std::numeric_limits<std::uint32_t>::max();
  action_index action = any;
  state_index state = any;
  state_index next = any;
  observation_index observation = any;
  real value = 0.0;
  std::size_t line = 0;
};

/// What `read_cassandra` returns: the model, the file's R(a, s, s′, o) statements and the warnings.
///
/// The model's `reward(s, a)` is the expected immediate reward
/// R(s, a) = Σ_s′ T(s′|s,a) Σ_o O(o|a,s′) R(a,s,s′,o) (for an MDP, Σ_s′ T(s′|s,a) R(a,s,s′));
/// `file_reward(a, s, s′, o)` gives the file's own four-argument value.
struct cassandra_model {
  std::variant<sparse_mdp, sparse_pomdp> model;
  std::vector<cassandra_reward> rewards;  ///< in file order; the last statement that matches a cell holds
  std::vector<std::string> warnings;

  [[nodiscard]] bool is_pomdp() const noexcept { return model.index() == 1; }

  /// R(a, s, s′, o) as written (0 where no statement covers the cell). O(#reward statements).
  [[nodiscard]] real file_reward(action_index a, state_index s, state_index next,
                                 observation_index o = cassandra_reward::any) const {
    for (auto it = rewards.rbegin(); it != rewards.rend(); ++it) {
      const auto match = [](std::uint32_t field, std::uint32_t x) {
        return field == cassandra_reward::any || x == cassandra_reward::any || field == x;
      };
      if (match(it->action, a) && match(it->state, s) && match(it->next, next) && match(it->observation, o))
        return it->value;
    }
    return 0.0;
  }
};

}  // namespace dtplan
