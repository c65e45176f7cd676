#pragma once
/// \file
/// What a model remembers of where it came from: names, the reward convention, the source.
#include <string>
#include <vector>

namespace dtplan {

struct model_metadata {
  std::vector<std::string> state_names;        ///< empty when states are anonymous
  std::vector<std::string> action_names;       ///< empty when actions are anonymous
  std::vector<std::string> observation_names;  ///< empty when observations are anonymous
  bool rewards_were_costs = false;             ///< the file said `values: cost`; rewards are the negated costs
  std::string source;                          ///< file or generator the model came from
};

}  // namespace dtplan
