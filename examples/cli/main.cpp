// dtplan: the command-line face of the library.
#include "command.hpp"

#include <dtplan/core/error.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"dtplan: decision-theoretic planning with verified safety for human-robot interaction",
               "dtplan"};
  app.set_version_flag("--version", "dtplan 0.1.0");
  app.require_subcommand(1);
  auto& commands = dtplan::cli::registry();
  std::stable_sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& c : commands) c.setup(app);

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
