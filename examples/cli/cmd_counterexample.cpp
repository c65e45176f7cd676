// dtplan counterexample: why a DTMC violates P<=p [ F "label" ] (or P<=p [ a U b ], P<p [ ... ]):
// its most probable paths into the label, in order of probability, until their mass exceeds p,
// and a critical subsystem (a set of states whose sub-chain alone exceeds p).
//
//   dtplan counterexample MODEL.tra MODEL.lab 'P<=0.01 [ F "collision" ]'
//          [--max-paths K] [--dot OUT.dot] [--prism BASE] [--json]
//
// --dot writes the subsystem as Graphviz DOT; --prism writes it as BASE.tra and BASE.lab for
// PRISM or Storm (state i of the files is the i-th subsystem state; the last is "outside").
// JSON keys: paths (each with states and probability, in order of probability), mass, threshold,
// violated, subsystem (states, probability), and status, probability, error_bound, time_s.
// Exit status: 0 when the property holds, 1 when it is violated, 2 on bad input.
#include "command.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/verify/counterexample.hpp>
#include <dtplan/verify/pctl_parser.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_counterexample {

using namespace dtplan;

struct counterexample_request {
  std::vector<std::string> positional;
  std::size_t max_paths = 10'000;
  std::string dot, prism;
  bool json = false;
};

using dtplan::cli::open_output;

int run(const counterexample_request& req) {
  if (req.positional.size() != 3)
    throw error({.message = "wrong arguments", .expected = "MODEL.tra MODEL.lab 'PROPERTY'",
                 .found = std::to_string(req.positional.size()) + " arguments"});
  if (req.max_paths == 0) throw error({.message = "--max-paths must be positive", .found = "0"});
  const auto start = std::chrono::steady_clock::now();
  const pctl::property property = pctl::parse(req.positional[2]);  // a bad property fails before a long load
  prism_files files;
  files.tra = req.positional[0];
  files.lab = req.positional[1];
  const prism_model model = read_prism(files);
  counterexample_options options;
  options.max_paths = req.max_paths;
  const counterexample_result r = counterexample(model.dtmc, property, options);
  const double time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!req.dot.empty() && r.subsystem) {
    auto out = open_output(req.dot);
    write_subsystem_dot(out, *r.subsystem);
  }
  if (!req.prism.empty() && r.subsystem) {
    auto tra = open_output(req.prism + ".tra");
    auto lab = open_output(req.prism + ".lab");
    write_subsystem_prism(tra, lab, *r.subsystem);
  }
  if (req.json) {
    nlohmann::json paths = nlohmann::json::array();
    for (const auto& p : r.paths) paths.push_back({{"states", p.states}, {"probability", p.probability}});
    nlohmann::json j{{"property", property.text},
                     {"paths", std::move(paths)},
                     {"mass", r.mass},
                     {"threshold", r.threshold},
                     {"violated", r.violated},
                     {"status", to_string(r.status)},
                     {"probability", r.probability},
                     {"error_bound", r.probability_error},
                     {"states", model.dtmc.num_states()},
                     {"transitions", model.dtmc.num_transitions()},
                     {"time_s", time_s}};
    if (r.subsystem)
      j["subsystem"] = {{"states", r.subsystem->states},
                        {"probability", r.subsystem->probability},
                        {"error_bound", r.subsystem->error_bound}};
    else
      j["subsystem"] = nullptr;
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%s: P = %.17g (error bound %.3g), %s\n", property.text.c_str(), r.probability, r.probability_error,
                r.violated ? "violated" : "holds");
    write_paths_text(std::cout, r);
  }
  return r.violated ? cli::property_violated : cli::ok;
}

const bool registered = dtplan::cli::register_command(
    {.name = "counterexample", .order = 45, .description = "Most probable paths and a critical subsystem for a violated P<=p [ F \"label\" ] of a DTMC",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<counterexample_request>();
       CLI::App* cmd = app.add_subcommand(
           "counterexample", "Most probable paths and a critical subsystem for a violated P<=p [ F \"label\" ] of a DTMC");
       cmd->add_option("ARGS", req->positional, "MODEL.tra MODEL.lab 'PROPERTY'")->required();
       cmd->add_option("--max-paths", req->max_paths, "list at most K paths (default 10000)");
       cmd->add_option("--dot", req->dot, "write the critical subsystem as Graphviz DOT");
       cmd->add_option("--prism", req->prism, "write the critical subsystem as BASE.tra and BASE.lab");
       cmd->add_flag("--json", req->json, "print JSON");
       cmd->callback([req] { dtplan::cli::set_exit_status(run(*req)); });
     }});

}  // namespace cmd_counterexample
}  // namespace
