// dtplan generate CONFIG.json OUT.pomdp|OUT.pomdpx|OUT.mdp [--json] [--factored]
//
// The paper's Domain Generator and DDL Generator in one step: reads a catch-task
// configuration, builds the composed task, materialises its tables and writes them in the
// format named by the output's extension. An MDP configuration written as .pomdp or .pomdpx
// becomes a POMDP with full observability (one observation per state), as the paper's system
// wrote its MDPs for APPL; a POMDP configuration written as .mdp keeps its MDP part.
// --factored (OUT.pomdpx only) writes the task factored instead of flat: state variables hand,
// grasp and ball, a table per variable, rewards over the variables they depend on
// (problems/catch_factored.hpp): kilobytes where the flat file takes tens of MB, and what APPL/SARSOP
// loads in seconds. The flat form stays the default, so that existing scripts get the same file.
// Beside a flat model it writes OUT.labels: the task's unsafe, goal and end states as
// "LABEL: STATE ..." lines (problems/catch_labels.hpp), for dtplan check-policy --labels.
#include "command.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/task_config.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_factored.hpp>
#include <dtplan/problems/catch_labels.hpp>
#include <dtplan/problems/catch_task.hpp>
#if __has_include(<dtplan/io/pomdpx.hpp>)
#include <dtplan/io/pomdpx.hpp>
#define DTPLAN_GENERATE_POMDPX 1
#endif

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <variant>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_generate {

struct generate_options {
  std::string config;
  std::string output;
  bool json = false;
  bool factored = false;
};

/// The factored POMDPX: composed from the task without materialising its flat tables.
void run_generate_factored(const generate_options& o, const dtplan::task_config& config,
                           std::chrono::steady_clock::time_point start) {
  namespace fs = std::filesystem;
  std::size_t states = 0, actions = 0, observations = 0;
  const dtplan::factored_pomdpx doc = dtplan::with_task(config, [&](const auto& task) {
    states = task.num_states();
    actions = task.num_actions();
    if constexpr (dtplan::Pomdp<std::decay_t<decltype(task)>>) observations = task.num_observations();
    return dtplan::catch_factored_pomdpx(task);
  });
  const double generation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto write_start = std::chrono::steady_clock::now();
  dtplan::write_pomdpx(doc, fs::path(o.output));
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
  const auto bytes = fs::file_size(o.output);
  std::size_t entries = 0;
  nlohmann::json vars = nlohmann::json::array();
  for (const auto& v : doc.states)
    vars.push_back({{"name", v.name}, {"values", v.values.size()}, {"observed", v.observed}});
  for (const auto* group : {&doc.initial, &doc.transitions, &doc.observation_tables, &doc.rewards})
    for (const auto& t : *group) entries += t.entries.size();
  if (o.json) {
    nlohmann::json out{{"config", o.config},   {"name", config.name},
                       {"model", config.model == "pomdp" ? "pomdp" : "mdp"},
                       {"output", o.output},   {"format", "pomdpx"},
                       {"factored", true},     {"states", states},
                       {"actions", actions},   {"observations", observations},
                       {"state_variables", vars}, {"entries", entries},
                       {"bytes", bytes},       {"time_s", generation_s},
                       {"write_time_s", write_s}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%s: %zu states, %zu actions", config.name.empty() ? o.config.c_str() : config.name.c_str(), states,
                actions);
    if (observations) std::printf(", %zu observations", observations);
    std::printf("; factored:");
    for (const auto& v : doc.states)
      std::printf(" %s %zu%s", v.name.c_str(), v.values.size(), v.observed ? " (observed)" : " (hidden)");
    std::printf(", %zu table entries, %ju bytes; composed in %.3f s, written to %s in %.3f s\n", entries,
                static_cast<std::uintmax_t>(bytes), generation_s, o.output.c_str(), write_s);
  }
  dtplan::cli::set_exit_status(dtplan::cli::ok);
}

void run_generate(const generate_options& o) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(o.output).extension().string();
  if (ext != ".pomdp" && ext != ".pomdpx" && ext != ".mdp")
    throw dtplan::error({.message = "cannot tell the output format from the file name",
                         .expected = "OUT.pomdp, OUT.pomdpx or OUT.mdp", .found = o.output});
#ifndef DTPLAN_GENERATE_POMDPX
  if (ext == ".pomdpx") throw dtplan::error("POMDPX output is not available in this build; write OUT.pomdp");
#endif
  if (o.factored && ext != ".pomdpx")
    throw dtplan::error({.message = "--factored writes POMDPX", .expected = "OUT.pomdpx", .found = o.output});
  const auto start = std::chrono::steady_clock::now();
  const dtplan::task_config config = dtplan::read_task_config(o.config);
  const bool is_pomdp = config.model == "pomdp";
  if (o.factored) {
    run_generate_factored(o, config, start);
    return;
  }
  // The tables: a POMDP for a POMDP configuration, else an MDP.
  // and the task's labels over the same state indices (a POMDP task's states are its MDP's).
  std::variant<dtplan::sparse_mdp, dtplan::sparse_pomdp> tables;
  std::ostringstream labels_text;
  if (is_pomdp && ext != ".mdp") {
    tables = dtplan::with_task(config, [&labels_text](const auto& task) {
      dtplan::write_catch_labels(labels_text, task);
      if constexpr (dtplan::Pomdp<std::decay_t<decltype(task)>>) return dtplan::materialise(task, {.names = true});
      else return dtplan::sparse_pomdp{};  // not reached: the configuration says pomdp
    });
  } else {
    tables = dtplan::with_task_mdp(config, [&labels_text](const auto& task) {
      dtplan::write_catch_labels(labels_text, task);
      return dtplan::materialise(task, {.names = true});
    });
  }
  const double generation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const auto write_start = std::chrono::steady_clock::now();
  std::size_t states = 0, actions = 0, observations = 0, transitions = 0;
  if (auto* m = std::get_if<dtplan::sparse_mdp>(&tables)) {
    states = m->num_states();
    actions = m->num_actions();
    transitions = m->num_transitions();
    if (ext == ".mdp") {
      dtplan::write_mdp(*m, fs::path(o.output));
    } else {
      const dtplan::sparse_pomdp full = dtplan::fully_observable(*m);
      observations = full.num_observations();
      if (ext == ".pomdp") dtplan::write_pomdp(full, fs::path(o.output));
#ifdef DTPLAN_GENERATE_POMDPX
      else dtplan::write_pomdpx(full, fs::path(o.output));
#endif
    }
  } else {
    const auto& p = std::get<dtplan::sparse_pomdp>(tables);
    states = p.num_states();
    actions = p.num_actions();
    observations = p.num_observations();
    transitions = p.num_transitions();
    if (ext == ".pomdp") dtplan::write_pomdp(p, fs::path(o.output));
#ifdef DTPLAN_GENERATE_POMDPX
    else dtplan::write_pomdpx(p, fs::path(o.output));
#endif
  }
  const fs::path labels_path = fs::path(o.output).replace_extension(".labels");
  {
    auto labels = dtplan::cli::open_output(labels_path);
    labels << labels_text.str();
    labels.commit();
  }
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();

  if (o.json) {
    nlohmann::json out{{"config", o.config},
                       {"labels", labels_path.string()},
                       {"name", config.name},
                       {"model", is_pomdp && ext != ".mdp" ? "pomdp" : "mdp"},
                       {"output", o.output},
                       {"format", ext.substr(1)},
                       {"states", states},
                       {"actions", actions},
                       {"observations", observations},
                       {"transitions", transitions},
                       {"fully_observable", !is_pomdp && ext != ".mdp"},
                       {"time_s", generation_s},
                       {"write_time_s", write_s}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%s: %zu states, %zu actions", config.name.empty() ? o.config.c_str() : config.name.c_str(), states,
                actions);
    if (observations) std::printf(", %zu observations", observations);
    std::printf(", %zu transitions; generated in %.3f s, written to %s (labels %s) in %.3f s\n", transitions,
                generation_s, o.output.c_str(), labels_path.string().c_str(), write_s);
  }
  dtplan::cli::set_exit_status(dtplan::cli::ok);
}

const bool registered = dtplan::cli::register_command(
    {.name = "generate", .order = 20, .description = "Generate a catch-task model from a JSON configuration (Domain + DDL Generator)",
     .setup = [](CLI::App& app) {
       auto o = std::make_shared<generate_options>();
       auto* cmd = app.add_subcommand("generate", "Generate a catch-task model from a JSON configuration (Domain + DDL Generator)");
       cmd->add_option("config", o->config, "task configuration (JSON)")->required()->check(CLI::ExistingFile);
       cmd->add_option("output", o->output, "output model: OUT.pomdp, OUT.pomdpx or OUT.mdp")->required();
       cmd->add_flag("--json", o->json, "print the figures as JSON");
       cmd->add_flag("--factored", o->factored,
                     "OUT.pomdpx: write the task factored (hand, grasp, ball variables; what SARSOP loads fast) "
                     "instead of flat");
       cmd->callback([o] { run_generate(*o); });
     }});

}  // namespace cmd_generate
}  // namespace
