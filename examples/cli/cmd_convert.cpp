// dtplan convert: between Cassandra .pomdp / .mdp and POMDPX, chosen by the file extensions.
//
//   dtplan convert IN OUT
//
// IN is read as dtplan::read_model does (extension and content). OUT's extension picks the writer:
// .pomdp (a POMDP), .mdp (an MDP; a POMDP's observations are dropped, with a warning), .pomdpx
// (a POMDP, or the fully observable form of an MDP). The output goes to a temporary file renamed
// into place, so an interrupted run leaves no half-written file; OUT may not be IN. POMDPX to POMDPX keeps
// the file factored (its variables, tables and entries, never enumerated), so it comes out at about its size.
// Exit status: 0 written, 2 bad input or usage.
#include "command.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/read_model.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <variant>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_convert {

using namespace dtplan;

struct convert_request {
  std::string in, out;
};

int run(const convert_request& req) {
  const std::filesystem::path in = req.in, out = req.out;
  const std::string ext = io_detail::lower_extension(out);
  if (ext != ".pomdp" && ext != ".mdp" && ext != ".pomdpx")
    throw error({.message = "unknown output format", .where = source_location{.file = out.string()},
                 .expected = "an output file ending in .pomdp, .mdp or .pomdpx", .found = "'" + ext + "'"});
  std::error_code ec;
  if (std::filesystem::equivalent(in, out, ec) ||
      std::filesystem::weakly_canonical(in, ec) == std::filesystem::weakly_canonical(out, ec))
    throw error({.message = "refusing to overwrite the input", .where = source_location{.file = out.string()},
                 .hint = "give a different output file"});
  cassandra_options options;
  options.on_warning = [](const std::string& w) { std::fprintf(stderr, "%s\n", w.c_str()); };
  if (ext == ".pomdpx" && io_detail::lower_extension(in) == ".pomdpx") {
    const auto doc = read_factored_pomdpx(in, options);
    write_pomdpx(doc, out);
    const auto z = sizes_of(doc);
    std::cout << "wrote " << out.string() << " (factored: " << doc.states.size() << " state variables, " << z.states
              << " states, " << z.actions << " actions; not enumerated)\n";
    return cli::ok;
  }
  auto model = read_model(in, options);
  if (ext == ".pomdp") {
    if (model.index() != 1)
      throw error({.message = "the input is an MDP; a .pomdp file needs observations", .where = source_location{.file = in.string()},
                   .hint = "write .mdp, or .pomdpx for the fully observable form"});
    write_pomdp(std::get<sparse_pomdp>(model), out);
  } else if (ext == ".mdp") {
    if (model.index() == 1) {
      std::fprintf(stderr, "%s: warning: writing the underlying MDP; the observations are dropped\n", in.string().c_str());
      write_mdp(std::get<sparse_pomdp>(model).as_mdp(), out);
    } else {
      write_mdp(std::get<sparse_mdp>(model), out);
    }
  } else {
    std::visit([&](const auto& m) { write_pomdpx(m, out); }, model);
  }
  std::visit([&](const auto& m) {
    std::cout << "wrote " << out.string() << " (" << m.num_states() << " states, " << m.num_actions() << " actions, "
              << m.num_transitions() << " transitions)\n";
  }, model);
  return cli::ok;
}

const bool registered = dtplan::cli::register_command(
    {.name = "convert", .order = 15, .description = "Convert a model between .pomdp, .mdp and .pomdpx",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<convert_request>();
       CLI::App* cmd = app.add_subcommand("convert", "Convert a model between .pomdp, .mdp and .pomdpx");
       cmd->add_option("IN", req->in, "the input model")->required();
       cmd->add_option("OUT", req->out, "the output file; its extension picks the format")->required();
       cmd->callback([req] { dtplan::cli::set_exit_status(run(*req)); });
     }});

}  // namespace cmd_convert
}  // namespace
