#pragma once
// The dtplan tool's subcommand registry. Each cmd_<name>.cpp registers itself
// at static-initialisation time:
//
//   static const bool registered = dtplan::cli::register_command(
//       {.name = "info", .order = 10, .setup = [](CLI::App& app) { ... }});
//
// A subcommand's callback stores its exit status with `set_exit_status`:
// 0 ok, 1 a property that does not hold, 2 bad input or usage. Throwing
// dtplan::error (or any std::exception) is reported as one line on stderr with status 2.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dtplan::cli {

enum exit_status : int { ok = 0, property_violated = 1, bad_input = 2 };

struct command {
  std::string name;
  int order = 100;                          ///< position in `dtplan --help`
  std::function<void(CLI::App&)> setup;     ///< adds the subcommand, its options and its callback
};

inline std::vector<command>& registry() {
  static std::vector<command> commands;
  return commands;
}

inline bool register_command(command c) {
  registry().push_back(std::move(c));
  return true;
}

inline int& exit_status_slot() {
  static int status = ok;
  return status;
}
inline void set_exit_status(int status) { exit_status_slot() = status; }

}  // namespace dtplan::cli
