#pragma once
/// \file
/// What PRISM's explicit files are read into (`prism_model`), which files (`prism_files`) and how
/// (`prism_read_options`); apart from the readers so that their internals can name the options.
#include <dtplan/fwd.hpp>
#include <dtplan/model/sparse_dtmc.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dtplan {

/// One named reward structure of a PRISM model: state rewards and transition rewards
/// aligned with the chain's CSR non-zeros (either may be empty: zero).
struct prism_reward_structure {
  std::string name;
  std::vector<real> state_rewards;
  std::vector<real> transition_rewards;
};

/// A DTMC read from PRISM's explicit files.
struct prism_model {
  sparse_dtmc dtmc;                               ///< transitions, labels, initial distribution
  std::vector<prism_reward_structure> rewards;    ///< in the order of the files given
  std::vector<std::string> variables;             ///< from `.sta` (empty without one)
  std::vector<std::int64_t> valuations;           ///< |S| × |variables|, row-major (booleans as 0/1)
  std::vector<std::string> actions;               ///< per transition non-zero: the `.tra` action label (empty when none)
};

/// The files of one model; only `tra` is required.
struct prism_files {
  std::filesystem::path tra{}, lab{}, sta{};
  std::vector<std::filesystem::path> srew{}, trew{};  ///< paired by position when both are given
};

struct prism_read_options {
  real tolerance = 1e-6;  ///< on |Σ_t P(s,t) − 1| per row
  /// A declared state or transition count above this is refused before anything is allocated
  /// (2^28 states hold about 10 GB of chain and values). Counts a file cannot hold are refused
  /// whatever this says: each transition takes a line, and each state at least one transition.
  std::size_t max_states = std::size_t{1} << 28;
  std::size_t max_transitions = std::size_t{1} << 30;
};

}  // namespace dtplan
