#pragma once
// The dtplan tool's subcommand registry. Each cmd_<name>.cpp registers itself
// at static-initialisation time:
//
//   static const bool registered = dtplan::cli::register_command(
//       {.name = "info", .order = 10, .description = "Describe a model file",
//        .setup = [](CLI::App& app) { ... app.add_subcommand("info", "Describe a model file") ... }});
//
// `main` runs the setup only of the subcommand named on the command line: the others appear in
// `dtplan --help` as bare subcommands built from name and description, so a run does not touch
// (page in) the code that builds every other subcommand's options. `description` must be the one
// the setup gives `add_subcommand` (main asserts it); a command without one is set up in full
// in every run, as before.
//
// A subcommand's callback stores its exit status with `set_exit_status`:
// 0 ok, 1 a property that does not hold, 2 bad input or usage. Throwing
// dtplan::error (or any std::exception) is reported as one line on stderr with status 2.
// The first Ctrl-C (SIGINT) asks the running solver to stop at its next check: the subcommand
// prints the bounds it had reached, writes no result file, and the tool exits with status 130
// (128 + SIGINT, the shell's convention); a second Ctrl-C ends it at once.
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/stop_criteria.hpp>
#include <dtplan/io/atomic_file.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dtplan::cli {

enum exit_status : int { ok = 0, property_violated = 1, bad_input = 2, interrupted_by_signal = 130 };

struct command {
  std::string name;
  int order = 100;                          ///< position in `dtplan --help`
  std::string description{};                ///< its line in `dtplan --help`, as the setup gives it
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

/// Set by the first SIGINT; solvers see it through `interrupt_stop()`.
inline std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

extern "C" inline void on_interrupt(int) {
  interrupt_flag().store(true, std::memory_order_relaxed);  // lock-free: async-signal-safe
  std::signal(SIGINT, SIG_DFL);                              // the next Ctrl-C is the default: end now
}

inline void install_interrupt_handler() {
  (void)interrupt_flag();  // constructed here, never first in the handler
  std::signal(SIGINT, on_interrupt);
}

/// Stop criteria that end a solver at its next check once Ctrl-C was pressed.
inline stop_criteria interrupt_stop() {
  stop_criteria s;
  s.cancel = &interrupt_flag();
  return s;
}

/// Thrown by a subcommand that stops on Ctrl-C; its message says what had been reached. `main`
/// prints it and exits with `interrupted_by_signal`; atomic outputs still open are discarded.
struct interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An output file of the tool, numbers at full precision, written whole or not at all: an
/// interrupted or failed run leaves no truncated file under the name a later run would read.
inline atomic_ofstream open_output(const std::filesystem::path& path) {
  atomic_ofstream out(path);
  out.precision(17);
  return out;
}

}  // namespace dtplan::cli
