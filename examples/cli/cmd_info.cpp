// dtplan info: what a model file holds.
//
//   dtplan info MODEL [--json] [--factored-only]
//
// MODEL is a Cassandra .pomdp / .mdp file or a POMDPX file (chosen by extension and content, as
// dtplan::read_model does). Prints the format, |S|, |A|, |O|, the discount, whether the file gave
// rewards or costs, the non-zeros of T, O and R(s, a), the size of the start belief's support, and
// the result of check_model. The reader's warnings (renormalised rows, missing discount) go to
// stderr. Exit status: 0 when check_model finds nothing, 1 when it reports problems, 2 on bad input.
// JSON keys: file, format, states, actions, observations (null for an MDP), discount, values
// ("reward" or "cost"), transitions_nnz, observations_nnz, rewards_nnz, start_support,
// check ({ok, problems}), warnings. A POMDPX file also gets `factored`: its state, observation and action
// variables (name, values, observed) and the joint sizes (states, observed_states, hidden_states,
// observations, actions, entries), beside the flat ones: the flat observation count is the factored one
// times observed_states, since after a step the agent sees the fully observed state variables too.
// --factored-only reports the factored part of a POMDPX file without enumerating the joint model
// (exit 0: check_model needs the flat model).
#include "command.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/model/check_model.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_info {

using namespace dtplan;

struct info_request {
  std::string model;
  bool json = false;
  bool factored_only = false;
};

nlohmann::json variables_json(const std::vector<pomdpx_variable>& vars) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : vars) {
    nlohmann::json x{{"name", v.name}, {"values", v.values.size()}};
    if (!v.prev_name.empty() || v.observed) x["observed"] = v.observed;
    out.push_back(std::move(x));
  }
  return out;
}

nlohmann::json factored_json(const factored_pomdpx& doc) {
  const auto z = sizes_of(doc);
  std::size_t entries = 0;
  for (const auto* list : {&doc.initial, &doc.transitions, &doc.observation_tables, &doc.rewards})
    for (const auto& t : *list) entries += t.entries.size();
  return {{"state_variables", variables_json(doc.states)},
          {"observation_variables", variables_json(doc.observations)},
          {"action_variables", variables_json(doc.actions)},
          {"states", z.states},
          {"observed_states", z.observed_states},
          {"hidden_states", z.hidden_states},
          {"observations", z.observations},
          {"actions", z.actions},
          {"entries", entries},
          {"flat_observations", "observations x observed_states: the observation variables and the fully observed "
                                "state variables after a step"}};
}

std::string factored_text(const factored_pomdpx& doc) {
  const auto z = sizes_of(doc);
  std::size_t observed = 0;
  for (const auto& v : doc.states) observed += v.observed;
  return std::to_string(doc.states.size()) + " state variables (" + std::to_string(observed) + " observed: " +
         std::to_string(z.observed_states) + " values; " + std::to_string(doc.states.size() - observed) +
         " hidden: " + std::to_string(z.hidden_states) + " values), " + std::to_string(doc.observations.size()) +
         " observation variable(s) (" + std::to_string(z.observations) + " values), " +
         std::to_string(doc.actions.size()) + " action variable(s) (" + std::to_string(z.actions) + " values)";
}

int run(const info_request& req) {
  const std::filesystem::path path = req.model;
  std::vector<std::string> warnings;
  cassandra_options options;
  options.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  io_detail::mapped_text mapped(path);
  const std::string_view text = mapped.view();
  const auto first = text.find_first_not_of(" \t\r\n");
  std::variant<sparse_mdp, sparse_pomdp> model;
  std::string format;
  std::optional<factored_pomdpx> doc;
  if (io_detail::lower_extension(path) == ".pomdpx" || (first != std::string_view::npos && text[first] == '<')) {
    doc = parse_factored_pomdpx(text, path.string(), options);
    format = "pomdpx";
    if (req.factored_only) {
      for (const auto& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
      if (req.json) {
        nlohmann::json j{{"file", path.string()}, {"format", format}, {"discount", doc->discount},
                         {"factored", factored_json(*doc)}, {"warnings", warnings}};
        std::cout << j.dump(2) << '\n';
      } else {
        std::cout << "file:          " << path.string() << "\nformat:        " << format
                  << "\nfactored:      " << factored_text(*doc) << "\ndiscount:      "
                  << io_detail::format_real(doc->discount) << '\n';
      }
      return cli::ok;
    }
    model = flatten_pomdpx(*doc, path.string(), options);
  } else {
    if (req.factored_only)
      throw error({.message = "--factored-only is for POMDPX files", .where = source_location{.file = path.string()}});
    model = io_detail::cassandra_parser(text, path.string(), options,
                                        [&mapped](const char* p) { mapped.release_before(p); })
                .parse()
                .model;
    format = model.index() == 1 ? "cassandra-pomdp" : "cassandra-mdp";
  }
  for (const auto& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());

  const sparse_mdp& mdp = model.index() == 1 ? std::get<sparse_pomdp>(model).as_mdp() : std::get<sparse_mdp>(model);
  const sparse_pomdp* pomdp = model.index() == 1 ? &std::get<sparse_pomdp>(model) : nullptr;
  std::size_t rewards_nnz = 0;
  for (real r : mdp.rewards()) rewards_nnz += r != 0.0;
  const model_report report = pomdp ? check_model(*pomdp) : check_model(mdp);
  const bool costs = mdp.metadata().rewards_were_costs;

  if (req.json) {
    nlohmann::json j;
    j["file"] = path.string();
    j["format"] = format;
    j["states"] = mdp.num_states();
    j["actions"] = mdp.num_actions();
    j["observations"] = pomdp ? nlohmann::json(pomdp->num_observations()) : nlohmann::json(nullptr);
    j["discount"] = mdp.discount();
    j["values"] = costs ? "cost" : "reward";
    j["transitions_nnz"] = mdp.num_transitions();
    j["observations_nnz"] = pomdp ? nlohmann::json(pomdp->num_observation_entries()) : nlohmann::json(nullptr);
    j["rewards_nnz"] = rewards_nnz;
    j["start_support"] = mdp.initial_distribution().size();
    nlohmann::json problems = nlohmann::json::array();
    for (const auto& p : report.problems) problems.push_back(p.to_string());
    j["check"] = {{"ok", report.ok()}, {"num_problems", report.num_problems}, {"problems", problems}};
    j["warnings"] = warnings;
    if (doc) j["factored"] = factored_json(*doc);
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << "file:          " << path.string() << '\n'
              << "format:        " << format << '\n'
              << "states:        " << mdp.num_states() << '\n'
              << "actions:       " << mdp.num_actions() << '\n'
              << "observations:  " << (pomdp ? std::to_string(pomdp->num_observations()) : "- (MDP)")
              << (doc ? " (flat: " + std::to_string(sizes_of(*doc).observations) + " observation values x " +
                            std::to_string(sizes_of(*doc).observed_states) + " observed-state values)"
                      : std::string())
              << '\n';
    if (doc) std::cout << "factored:      " << factored_text(*doc) << '\n';
    std::cout
              << "discount:      " << io_detail::format_real(mdp.discount()) << '\n'
              << "values:        " << (costs ? "cost (negated into rewards)" : "reward") << '\n'
              << "T non-zeros:   " << mdp.num_transitions() << '\n'
              << "O non-zeros:   " << (pomdp ? std::to_string(pomdp->num_observation_entries()) : "-") << '\n'
              << "R(s,a) != 0:   " << rewards_nnz << " of " << mdp.rewards().size() << '\n'
              << "start support: " << mdp.initial_distribution().size() << '\n'
              << "check_model:   " << (report.ok() ? "ok" : std::to_string(report.num_problems) + " problem(s)") << '\n';
    if (!report.ok()) std::cout << report.to_string();
  }
  return report.ok() ? cli::ok : cli::property_violated;
}

const bool registered = dtplan::cli::register_command(
    {.name = "info", .order = 10, .description = "Describe a model file (.pomdp, .mdp, .pomdpx)",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<info_request>();
       CLI::App* cmd = app.add_subcommand("info", "Describe a model file (.pomdp, .mdp, .pomdpx)");
       cmd->add_option("MODEL", req->model, "the model file")->required();
       cmd->add_flag("--json", req->json, "print a JSON object");
       cmd->add_flag("--factored-only", req->factored_only,
                     "POMDPX: the variables and factored sizes only, without enumerating the joint model");
       cmd->callback([req] { dtplan::cli::set_exit_status(run(*req)); });
     }});

}  // namespace cmd_info
}  // namespace
