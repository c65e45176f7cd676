// dtplan policy-graph and dtplan check-policy: verifying a POMDP policy as the agent runs it.
//
//   dtplan policy-graph MODEL POLICY [--dot OUT.dot] [--depth D] [--max-beliefs N] [--tolerance T] [--json]
//   dtplan check-policy MODEL POLICY 'PROPERTY' [--labels FILE] [--budget N] [--max-memory BYTES]
//                       [--order probable|breadth] [--merge-tolerance T] [--precision E] [--json]
//
// MODEL is a POMDP (.pomdp, .pomdpx); POLICY an APPL .policy file (alpha vectors, as pomdpsol and
// dtplan solve write them) or, for check-policy, a controller in the .dot that policy-graph writes.
//
// policy-graph: the beliefs reached from b0 under the policy, merged within --tolerance (default 1e-9),
// each with its action, edges by observation with probability; nodes at --depth or beyond
// --max-beliefs expanded ones stay open (drawn dashed). JSON keys: nodes, edges, depth, merged,
// open_nodes, complete, time_s.
//
// check-policy: sound bounds on P(path), or on an expected reward (R=? [ F "label" ], R [ C<=k ],
// R [ I=k ], with R<=r / R>=r thresholds), at b0 under the policy itself: the belief chain is explored
// from b0, the likeliest beliefs first (--order breadth: shortest histories first), until --budget
// beliefs are expanded (default 100000) or the memory estimate reaches --max-memory (bytes, with an
// optional K, M or G suffix; default none), and the frontier is read at both ends of what it could
// hide: [0, 1] for a probability, the reward bounds of dtplan/verify/check_policy.hpp for R. With a .dot controller, the
// product of the model and the controller is checked (exact when no node is open). Labels: each
// state name of the model is a label of that state; --labels FILE adds lines "LABEL: STATE STATE ..."
// (names or 0-based indices). JSON keys: lower, upper, value, error_bound, explored_beliefs,
// frontier_beliefs, product_states, product_transitions, complete, time_s, memory_bytes (the
// exploration's estimate), stop (complete, budget or memory), order (and holds, undecided for
// P~p / R~r); an infinite reward bound is null, with lower_infinite / upper_infinite true. Exit status as dtplan check: 0 for a query or a bound that holds, 1 when it does not hold,
// 2 on bad input, 3 when the bound lies between lower and upper (undecided; raise --budget).
#include "command.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/controller_dot.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/io/state_labels.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/policy_graph.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_policy_verify {

using namespace dtplan;

constexpr int exit_undecided = 3;  // as dtplan check

// A POMDPX model keeps its observed variables' slices, so that an APPL MOMDP policy of it acts on the flat model.
sparse_pomdp read_pomdp_model(const std::string& path, std::shared_ptr<const state_slices>& slices) {
  auto read = read_model_with_slices(path);
  slices = read.slices;
  if (auto* m = std::get_if<sparse_pomdp>(&read.model)) return std::move(*m);
  throw error({.message = "not a POMDP", .where = source_location{path}, .expected = "a .pomdp or .pomdpx model",
               .hint = "policies of an MDP are checked with dtplan check --model M --policy P"});
}

std::string belief_note(const belief& b, const std::vector<std::string>& names) {
  std::string out;
  std::size_t shown = 0;
  for (auto [s, p] : b) {
    if (shown++ == 4) {
      out += " ...";
      break;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4g", p);
    out += (out.empty() ? "" : " ") + (s < names.size() ? names[s] : std::to_string(s)) + ":" + buffer;
  }
  return out;
}

// ---- policy-graph ----

struct graph_request {
  std::string model, policy, dot;
  std::optional<std::size_t> depth, max_beliefs;
  double tolerance = 1e-9;
  bool json = false;
};

int run_graph(const graph_request& req) {
  std::shared_ptr<const state_slices> slices;
  const sparse_pomdp m = read_pomdp_model(req.model, slices);
  const alpha_vector_policy policy = read_appl_policy_for(req.policy, m, slices);
  policy_graph_options options{.merge_tolerance = req.tolerance};
  if (req.depth) options.max_depth = *req.depth;
  if (req.max_beliefs) options.max_beliefs = *req.max_beliefs;
  const policy_graph g = make_policy_graph(m, policy, options);
  if (!req.dot.empty()) {
    std::ofstream out(req.dot);
    if (!out) throw error({.message = "cannot write " + req.dot, .hint = "check that the directory exists and is writable"});
    controller_dot_style style{.graph_name = "policy_graph",
                               .action_names = m.metadata().action_names,
                               .observation_names = m.metadata().observation_names,
                               .node_notes = {},
                               .edge_probabilities = {}};
    for (const auto& n : g.nodes) style.node_notes.push_back(belief_note(n.b, m.metadata().state_names));
    for (const auto& e : g.edges) style.edge_probabilities.push_back(e.probability);
    write_controller_dot(out, g.controller(), style);
  }
  if (req.json) {
    nlohmann::json j{{"nodes", g.nodes.size()}, {"edges", g.edges.size()},   {"depth", g.depth},
                     {"merged", g.merged},      {"open_nodes", g.open_nodes()}, {"complete", g.complete()},
                     {"time_s", g.time_s}};
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%zu nodes, %zu edges, depth %zu, %zu merged, %zu open%s (%.6f s)\n", g.nodes.size(), g.edges.size(),
                g.depth, g.merged, g.open_nodes(), g.complete() ? ": a complete controller" : "", g.time_s);
  }
  return cli::ok;
}

// ---- check-policy ----

struct check_policy_request {
  std::string model, policy, property, labels, max_memory, order = "probable";
  std::optional<std::size_t> budget;
  double merge_tolerance = 0.0;
  std::optional<double> precision;
  bool json = false;
};

void label_names(const pctl::state_formula& f, std::set<std::string>& out) {
  if (f.op == pctl::state_formula::kind::label) out.insert(f.name);
  for (const auto* g : {f.left.get(), f.right.get(), f.path.left.get(), f.path.right.get(), f.reward.target.get()})
    if (g) label_names(*g, out);
}

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// "123", "512K", "8M", "16G" (powers of 1024) as bytes.
std::size_t parse_bytes(const std::string& text) {
  auto bad = [&] {
    return error({.message = "invalid --max-memory", .expected = "a positive number of bytes, optionally with K, M or G",
                  .found = "\"" + text + "\"", .hint = "for example --max-memory 4G"});
  };
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    throw bad();
  }
  std::string suffix = text.substr(used);
  double scale = 1.0;
  if (suffix == "K" || suffix == "k") scale = 1024.0;
  else if (suffix == "M" || suffix == "m") scale = 1024.0 * 1024.0;
  else if (suffix == "G" || suffix == "g") scale = 1024.0 * 1024.0 * 1024.0;
  else if (!suffix.empty()) throw bad();
  const double bytes = x * scale;
  if (!(bytes >= 1.0) || !(bytes < 1.8e19)) throw bad();
  return static_cast<std::size_t>(bytes);
}

int run_check(const check_policy_request& req) {
  const pctl::property property = pctl::parse(req.property);
  std::shared_ptr<const state_slices> slices;
  const sparse_pomdp m = read_pomdp_model(req.model, slices);
  const auto& names = m.metadata().state_names;
  state_labels labels;
  if (!req.labels.empty()) labels = read_state_labels(req.labels, m.num_states(), names);
  // A state's name is a label of it, for the names the property uses and the file does not define.
  std::set<std::string> used;
  label_names(*property.formula, used);
  for (const std::string& name : used) {
    bool defined = false;
    for (const auto& [n, set] : labels) defined = defined || n == name;
    for (std::size_t s = 0; s < names.size() && !defined; ++s)
      if (names[s] == name) {
        labels.emplace_back(name, state_set(m.num_states()));
        labels.back().second.insert(s);
        defined = true;
      }
  }
  policy_check_options options;
  if (req.budget) options.budget = *req.budget;
  options.merge_tolerance = req.merge_tolerance;
  if (req.precision) options.verify.precision = *req.precision;
  if (!req.max_memory.empty()) options.max_memory_bytes = parse_bytes(req.max_memory);
  options.order = req.order == "breadth" ? exploration_order::breadth_first : exploration_order::most_probable_first;
  policy_check_result r;
  if (req.policy.ends_with(".dot")) {
    r = check_controller(m, read_controller_dot(req.policy), property, labels, options);
  } else {
    r = check_policy(m, read_appl_policy_for(req.policy, m, slices), property, labels, options);
  }
  if (req.json) {
    nlohmann::json j{{"property", property.text},
                     {"lower", number_or_null(r.lower)},
                     {"upper", number_or_null(r.upper)},
                     {"value", number_or_null(r.value)},
                     {"error_bound", number_or_null(r.error_bound)},
                     {"explored_beliefs", r.explored_beliefs},
                     {"frontier_beliefs", r.frontier_beliefs},
                     {"product_states", r.product_states},
                     {"product_transitions", r.product_transitions},
                     {"frontier_states", r.frontier_states},
                     {"complete", r.complete},
                     {"status", to_string(r.status)},
                     {"exploration_s", r.exploration_s},
                     {"check_s", r.check_s},
                     {"time_s", r.time_s},
                     {"memory_bytes", r.memory_bytes},
                     {"stop", to_string(r.stop)},
                     {"order", to_string(options.order)}};
    if (std::isinf(r.lower)) j["lower_infinite"] = true;
    if (std::isinf(r.upper)) j["upper_infinite"] = true;
    if (!r.is_query) {
      j["holds"] = r.holds;
      j["undecided"] = r.undecided;
    }
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%zu beliefs explored, %zu on the frontier; product chain %zu states, %zu transitions\n",
                r.explored_beliefs, r.frontier_beliefs, r.product_states, r.product_transitions);
    const char* open = r.is_reward ? "frontier bounded by the model's reward bounds" : "frontier bounded by [0, 1]";
    const char* why = r.stop == exploration_stop::memory ? " (stopped at the memory cap)" : "";
    std::printf("%s: %s in [%.17g, %.17g] (value %.17g, error bound %.3g, %s%s, %.6f s)\n", property.text.c_str(),
                r.is_reward ? "R" : "P", r.lower, r.upper, r.value, r.error_bound,
                r.complete ? "exploration complete" : open, r.complete ? "" : why, r.time_s);
    if (!r.is_query)
      std::printf("%s: %s\n", property.text.c_str(),
                  r.undecided ? "undecided: the bound lies between the lower and the upper bound"
                              : (r.holds ? "true" : "false"));
  }
  if (r.undecided) {
    std::fprintf(stderr, "dtplan check-policy: %s is undecided with this budget (exit status %d); raise --budget\n",
                 property.text.c_str(), exit_undecided);
    return exit_undecided;
  }
  return r.is_query || r.holds ? cli::ok : cli::property_violated;
}

const bool registered_graph = dtplan::cli::register_command(
    {.name = "policy-graph", .order = 46, .description = "The policy graph of a POMDP policy (beliefs from b0), as .dot",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<graph_request>();
       CLI::App* cmd = app.add_subcommand("policy-graph", "The policy graph of a POMDP policy (beliefs from b0), as .dot");
       cmd->add_option("MODEL", req->model, "the POMDP (.pomdp, .pomdpx)")->required();
       cmd->add_option("POLICY", req->policy, "the alpha-vector policy (APPL .policy)")->required();
       cmd->add_option("--dot", req->dot, "write the graph as Graphviz .dot (read back by check-policy)");
       cmd->add_option("--depth", req->depth, "leave the nodes at this depth open (default: no limit)");
       cmd->add_option("--max-beliefs", req->max_beliefs, "expand at most N beliefs (default 100000)");
       cmd->add_option("--tolerance", req->tolerance, "merge beliefs closer than T (default 1e-9; 0: equal only)");
       cmd->add_flag("--json", req->json, "print a JSON summary");
       cmd->callback([req] { dtplan::cli::set_exit_status(run_graph(*req)); });
     }});

const bool registered_check = dtplan::cli::register_command(
    {.name = "check-policy", .order = 47, .description = "Sound bounds on P(path) or an expected reward under a POMDP policy itself",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<check_policy_request>();
       CLI::App* cmd = app.add_subcommand("check-policy", "Sound bounds on P(path) or an expected reward under a POMDP policy itself");
       cmd->add_option("MODEL", req->model, "the POMDP (.pomdp, .pomdpx)")->required();
       cmd->add_option("POLICY", req->policy, "an APPL .policy file, or a controller .dot from policy-graph")->required();
       cmd->add_option("PROPERTY", req->property,
                       "P=? [ F \"label\" ], P<=p [ ... ] (F, U, G, X, bounded or not); R=? [ F \"label\" ], R<=r [ C<=k ], R [ I=k ]")
           ->required();
       cmd->add_option("--labels", req->labels, "labels file: LABEL: STATE STATE ... per line");
       cmd->add_option("--budget", req->budget, "expand at most N beliefs (default 100000)");
       cmd->add_option("--max-memory", req->max_memory,
                       "stop exploring when the memory estimate reaches BYTES (K, M, G suffixes; default no cap)");
       cmd->add_option("--order", req->order, "probable (default: the likeliest beliefs first) or breadth")
           ->check(CLI::IsMember({"probable", "breadth"}));
       cmd->add_option("--merge-tolerance", req->merge_tolerance,
                       "merge beliefs closer than T (default 0: the chain stays exact)");
       cmd->add_option("--precision", req->precision, "the checker's precision on the product (default 1e-9)");
       cmd->add_flag("--json", req->json, "print a JSON summary");
       cmd->callback([req] { dtplan::cli::set_exit_status(run_check(*req)); });
     }});

}  // namespace cmd_policy_verify
}  // namespace
