// dtplan: the command-line face of the library.
#include "command.hpp"

#include <dtplan/core/error.hpp>

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <exception>
#include <string_view>

int main(int argc, char** argv) {
  CLI::App app{"dtplan: decision-theoretic planning with verified safety for human-robot interaction",
               "dtplan"};
  app.set_version_flag("--version", "dtplan 0.1.0");
  app.require_subcommand(1);
  auto& commands = dtplan::cli::registry();
  std::stable_sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  // Only a subcommand named on the command line is set up with its options: the others are bare
  // (name and description, all `dtplan --help` shows of them), so that a run does not page in the
  // code that builds every subcommand (fault-around maps 64 KB of text per touched page). Any
  // argument equal to a name counts, whatever its position: the top level has no option that
  // takes a value, so the parser can enter no other subcommand than those set up in full, and the
  // help texts, messages and exit statuses are those of the whole tool.
  for (const auto& c : commands) {
    bool named = false;
    for (int i = 1; i < argc; ++i) named = named || std::string_view(argv[i]) == c.name;
    if (named || c.description.empty()) {
      c.setup(app);
      assert(c.description.empty() || app.get_subcommand(c.name)->get_description() == c.description);
    } else {
      app.add_subcommand(c.name, c.description);
    }
  }

  dtplan::cli::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "dtplan: %s\n", e.what());
    if (dynamic_cast<const CLI::RequiredError*>(&e) && app.get_subcommands().empty())
      std::fprintf(stderr, "run 'dtplan --help' for the list of subcommands\n");
    return dtplan::cli::bad_input;
  } catch (const dtplan::cli::interrupted& e) {
    std::fprintf(stderr, "dtplan: interrupted: %s\n", e.what());
    return dtplan::cli::interrupted_by_signal;
  } catch (const dtplan::error& e) {
    std::fprintf(stderr, "dtplan: error: %s\n", e.what());
    return dtplan::cli::bad_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dtplan: error: %s\n", e.what());
    return dtplan::cli::bad_input;
  }
  return dtplan::cli::exit_status_slot();
}
