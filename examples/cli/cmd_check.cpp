// dtplan check: PCTL model checking of a DTMC, from PRISM's explicit files or Storm's DRN,
// or induced from a model and a policy.
//
//   dtplan check MODEL.tra MODEL.lab 'PROPERTY' [--srew R.srew]... [--trew R.trew]... [--sta M.sta]
//   dtplan check MODEL.drn 'PROPERTY'
//   dtplan check --model M.mdp --policy P.csv 'PROPERTY' [--label NAME=S1,S2,...]... [--lab M.lab]
//   common: [--precision E] [--min-precision E] [--exact] [--storage double|float] [--json] [--values OUT.csv]
//           [--export BASE]
//
// The answer is given at the initial state (or distribution) with a sound error bound:
// |value − exact| <= error_bound. Exit status: 0 when a P~p (or any Boolean) property holds in
// the initial states, or for a query (P=?, R=?); 1 when it does not hold; 2 on bad input;
// 3 when it is undecided: a bound p lies within the error bound at an initial state even after
// refining the precision down to --min-precision (default 1e-15); the midpoint's answer is printed.
// `.gz` files are read through gzip (and X.tra is found as X.tra.gz).
//
// Policy files (--policy) are what `dtplan solve --policy` writes: a header line
// "state,action", then one "state,action" row per state, each field a name from the model file
// or an index. A third column "probability" ("state,action,probability" header) gives a randomised
// policy: several rows per state whose probabilities sum to one. Lines starting with '#' are comments.
// The induced DTMC carries the MDP's rewards R(s, π(s)) as state rewards, a label per named state
// (its name), "init", and the --label / --lab labels. --export BASE writes BASE.tra, BASE.lab,
// BASE.pm, BASE.drn (and BASE.srew when the chain has state rewards) for PRISM and Storm.
#include "command.hpp"
#include "mpi_cli.hpp"

#include <dtplan/core/error.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace {
// Its own namespace: the tool compiles its commands together in unity groups (examples/CMakeLists.txt).
namespace cmd_check {

using namespace dtplan;

struct check_request {
  std::vector<std::string> positional;
  std::vector<std::string> srew, trew, labels;
  std::string sta, model, policy, lab, values, export_base, storage;
  std::optional<double> precision, min_precision;
  bool exact = false, json = false;
};

// Beside cli::exit_status (0 ok, 1 violated, 2 bad input): the truth of P~p could not be proved either way.
constexpr int exit_undecided = 3;

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

using dtplan::cli::open_output;

// ---- policy files ----

std::vector<std::string> split_csv(std::string_view line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  for (auto& f : out) {
    const auto first = f.find_first_not_of(" \t");
    const auto last = f.find_last_not_of(" \t");
    f = first == std::string::npos ? std::string() : f.substr(first, last - first + 1);
  }
  return out;
}

std::size_t lookup(const std::string& field, const std::vector<std::string>& names, std::size_t bound, const char* what,
                   const source_location& where) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == field) return i;
  std::size_t value = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (field.empty() || ec != std::errc() || ptr != field.data() + field.size())
    throw error({.message = std::string("unknown ") + what, .where = where,
                 .expected = std::string("a ") + what + " name of the model or an index", .found = "\"" + field + "\""});
  if (value >= bound)
    throw error({.message = std::string(what) + " index out of range", .where = where,
                 .expected = "an index below " + std::to_string(bound), .found = field});
  return value;
}

randomised_policy read_policy(const std::string& path, const sparse_mdp& m) {
  std::ifstream in(path);
  if (!in) throw error({.message = "cannot open the policy file", .where = source_location{path}});
  std::vector<sparse_distribution> rows(m.num_states());
  std::vector<bool> seen(m.num_states(), false);
  std::string line;
  std::size_t line_number = 0;
  bool header = false, with_probability = false;
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> f = split_csv(line);
    const source_location where{path, line_number, 1};
    if (!header) {
      header = true;
      if (f.size() >= 2 && f[0] == "state" && f[1] == "action") {
        with_probability = f.size() == 3 && f[2] == "probability";
        if (f.size() > 2 && !with_probability)
          throw error({.message = "unknown policy header", .where = where, .expected = "state,action or state,action,probability"});
        continue;
      }
      throw error({.message = "missing policy header", .where = where, .expected = "a first line \"state,action\"",
                   .found = "\"" + line + "\"", .hint = "the format is what dtplan solve --policy writes"});
    }
    if (f.size() != (with_probability ? 3u : 2u))
      throw error({.message = "wrong number of fields", .where = where,
                   .expected = with_probability ? "state,action,probability" : "state,action",
                   .found = std::to_string(f.size()) + " fields"});
    const auto s = static_cast<state_index>(lookup(f[0], m.metadata().state_names, m.num_states(), "state", where));
    const auto a = static_cast<action_index>(lookup(f[1], m.metadata().action_names, m.num_actions(), "action", where));
    real p = 1.0;
    if (with_probability) {
      const auto [ptr, ec] = std::from_chars(f[2].data(), f[2].data() + f[2].size(), p);
      if (ec != std::errc() || ptr != f[2].data() + f[2].size() || !(p >= 0.0 && p <= 1.0))
        throw error({.message = "invalid probability", .where = where, .expected = "a value in [0, 1]", .found = f[2]});
    } else if (seen[s]) {
      throw error({.message = "state " + f[0] + " has two actions", .where = where,
                   .hint = "a deterministic policy has one row per state; add a probability column for a randomised one"});
    }
    rows[s].add(a, p);
    seen[s] = true;
  }
  for (state_index s = 0; s < m.num_states(); ++s) {
    if (!seen[s])
      throw error({.message = "the policy has no action for state " + std::to_string(s), .where = source_location{path},
                   .expected = "a row for each of the " + std::to_string(m.num_states()) + " states"});
    try {
      rows[s].check(1e-6);
    } catch (const error& e) {
      throw error({.message = "the action probabilities of state " + std::to_string(s) + " are not a distribution",
                   .where = source_location{path}, .expected = e.expected(), .found = e.found()});
    }
  }
  return randomised_policy(std::move(rows));
}

// ---- output ----

template <class D>
int report(const check_request& req, const D& chain, const pctl::property& property, const verify_options& options,
           std::size_t transitions, double load_s) {
  check_result r;
  cli::mpi_run launcher;  // under mpirun: the distributed checker (mpi_cli.hpp); otherwise inactive
  if (!launcher.check(chain, property, options, r)) r = check(chain, property, options);
  if (!launcher.root()) return r.undecided ? exit_undecided : r.is_query || r.holds ? cli::ok : cli::property_violated;
  if (!req.values.empty()) {
    auto out = open_output(req.values);
    out << "state,value,lower,upper\n";
    for (std::size_t s = 0; s < r.values.size(); ++s) out << s << ',' << r.values[s] << ',' << r.lower[s] << ',' << r.upper[s] << '\n';
  }
  if (req.json) {
    nlohmann::json j{{"property", property.text},
                     {"value", number_or_null(r.value)},
                     {"error_bound", r.error_bound},
                     {"states", r.num_states},
                     {"transitions", transitions},
                     {"time_s", r.time_s},
                     {"load_s", load_s},
                     {"status", to_string(r.status)},
                     {"iterations", r.iterations},
                     {"method", options.method == solution_method::sparse_lu ? "sparse_lu" : "interval_iteration"},
                     {"storage", to_string(options.storage)},
                     {"precision", options.precision}};
    launcher.add_keys(j);
    if (std::isinf(r.value)) j["infinite"] = true;
    if (!r.is_query) {
      j["holds"] = r.holds;
      j["undecided_states"] = r.undecided_states;
      j["undecided"] = r.undecided;
      j["refined_precision"] = r.precision;
    }
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%zu states, %zu transitions (loaded in %.3f s)\n", r.num_states, transitions, load_s);
    if (r.is_query)
      std::printf("%s = %.17g (error bound %.3g, %s, %zu iterations, %.6f s)\n", property.text.c_str(), r.value,
                  r.error_bound, to_string(r.status), r.iterations, r.time_s);
    else if (r.undecided)
      std::printf("%s: undecided in the initial state: the bound lies within [%.17g, %.17g] even at precision %.3g "
                  "(the midpoint says %s; %s, %zu iterations, %.6f s)\n",
                  property.text.c_str(), r.value - r.error_bound, r.value + r.error_bound, r.precision,
                  r.holds ? "true" : "false", to_string(r.status), r.iterations, r.time_s);
    else
      std::printf("%s: %s in the initial state%s (%s, %zu iterations, %.6f s)\n", property.text.c_str(),
                  r.holds ? "true" : "false", r.undecided_states ? " (decided by the midpoint in some other states)" : "",
                  to_string(r.status), r.iterations, r.time_s);
  }
  if (r.undecided) {
    std::fprintf(stderr, "dtplan check: %s is undecided at the initial state (exit status %d)\n", property.text.c_str(),
                 exit_undecided);
    return exit_undecided;
  }
  return r.is_query || r.holds ? cli::ok : cli::property_violated;
}

template <class D>
void export_chain(const std::string& base, const D& chain, std::span<const real> state_rewards) {
  if (base.empty()) return;
  {
    auto out = open_output(base + ".tra");
    write_prism_tra(out, chain);
  }
  {
    auto out = open_output(base + ".lab");
    write_prism_lab(out, chain);
  }
  {
    auto out = open_output(base + ".pm");
    write_prism_pm(out, chain, "dtplan_chain", state_rewards);
  }
  std::vector<prism_reward_structure> rewards;
  if (!state_rewards.empty()) {
    rewards.push_back({"rewards", std::vector<real>(state_rewards.begin(), state_rewards.end()), {}});
    auto out = open_output(base + ".srew");
    write_prism_srew(out, state_rewards, "rewards");
  }
  auto out = open_output(base + ".drn");
  write_drn(out, chain, rewards);
}

int run(const check_request& req) {
  verify_options options;
  if (req.precision) options.precision = *req.precision;
  if (req.min_precision) options.min_precision = *req.min_precision;
  if (!(options.min_precision > 0.0))
    throw error({.message = "invalid --min-precision", .expected = "a positive number"});
  options.min_precision = std::min(options.min_precision, options.precision);
  if (req.exact) options.method = solution_method::sparse_lu;
  const std::string storage = req.storage.empty() ? "double" : req.storage;
  if (storage != "double" && storage != "float")
    throw error({.message = "invalid --storage", .expected = "double or float", .found = storage});
  if (storage == "float") {
    if (req.exact)
      throw error({.message = "--storage float is interval iteration's", .found = "--exact",
                   .hint = "sparse LU factorises the chain as read; drop --exact or --storage float"});
    options.storage = storage_precision::float_precision;
  }
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  if (!req.model.empty() || !req.policy.empty()) {
    if (req.model.empty() || req.policy.empty())
      throw error({.message = "--model and --policy go together", .hint = "dtplan check --model M.mdp --policy P.csv 'PROPERTY'"});
    if (req.positional.size() != 1)
      throw error({.message = "with --model and --policy, give only the property",
                   .expected = "1 argument", .found = std::to_string(req.positional.size()) + " arguments"});
    const pctl::property property = pctl::parse(req.positional[0]);
    auto model = read_model(req.model);
    const sparse_mdp& m = std::holds_alternative<sparse_mdp>(model) ? std::get<sparse_mdp>(model)
                                                                     : std::get<sparse_pomdp>(model).as_mdp();
    const randomised_policy policy = read_policy(req.policy, m);
    std::vector<state_label> labels;
    const auto& names = m.metadata().state_names;
    for (std::size_t s = 0; s < names.size(); ++s)
      labels.push_back({names[s], [s](state_index t) { return t == s; }});
    for (const std::string& spec : req.labels) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos || eq == 0)
        throw error({.message = "invalid --label", .expected = "NAME=STATE,STATE,... (names or indices)", .found = spec});
      auto set = std::make_shared<state_set>(m.num_states());
      for (const std::string& f : split_csv(std::string_view(spec).substr(eq + 1)))
        if (!f.empty()) set->insert(lookup(f, names, m.num_states(), "state", {"--label " + spec}));
      labels.push_back({spec.substr(0, eq), [set](state_index t) { return set->contains(t); }});
    }
    auto chain = induce(m, policy, labels);
    if (!req.lab.empty())
      for (auto& [name, set] : parse_prism_lab(detail::prism_text::read_whole_file(req.lab), req.lab, m.num_states()))
        chain.add_label(name, std::move(set));
    const double load_s = seconds();
    export_chain(req.export_base, chain, chain.state_rewards());
    return report(req, chain, property, options, chain.num_transitions(), load_s);
  }

  prism_model model;
  std::string property_text;
  if (req.positional.size() == 2 && req.positional[0].ends_with(".drn")) {
    model = read_drn(req.positional[0]);
    property_text = req.positional[1];
  } else if (req.positional.size() == 3) {
    prism_files files;
    files.tra = req.positional[0];
    files.lab = req.positional[1];
    files.sta = req.sta;
    for (const auto& s : req.srew) files.srew.emplace_back(s);
    for (const auto& t : req.trew) files.trew.emplace_back(t);
    property_text = req.positional[2];
    (void)pctl::parse(property_text);  // a bad property fails before a long load
    model = read_prism(files);
  } else {
    throw error({.message = "wrong arguments",
                 .expected = "MODEL.tra MODEL.lab 'PROPERTY', MODEL.drn 'PROPERTY', or --model M --policy P 'PROPERTY'",
                 .found = std::to_string(req.positional.size()) + " arguments"});
  }
  const pctl::property property = pctl::parse(property_text);
  std::vector<reward_structure> rewards;
  for (auto& r : model.rewards) rewards.push_back({r.name, std::move(r.state_rewards), std::move(r.transition_rewards)});
  options.rewards = rewards;
  const double load_s = seconds();
  if (!req.export_base.empty())
    export_chain(req.export_base, model.dtmc, rewards.empty() ? std::span<const real>() : std::span<const real>(rewards[0].state_rewards));
  return report(req, model.dtmc, property, options, model.dtmc.num_transitions(), load_s);
}

const bool registered = dtplan::cli::register_command(
    {.name = "check", .order = 40,
     .description = "Check a PCTL property of a DTMC (PRISM files, DRN, or model + policy)",
     .setup = [](CLI::App& app) {
       auto req = std::make_shared<check_request>();
       CLI::App* cmd = app.add_subcommand("check", "Check a PCTL property of a DTMC (PRISM files, DRN, or model + policy)");
       cmd->add_option("ARGS", req->positional, "MODEL.tra MODEL.lab 'PROPERTY' | MODEL.drn 'PROPERTY' | 'PROPERTY'")
           ->required();
       cmd->add_option("--srew", req->srew, "PRISM state rewards (repeatable; paired with --trew by position)");
       cmd->add_option("--trew", req->trew, "PRISM transition rewards (repeatable)");
       cmd->add_option("--sta", req->sta, "PRISM states file (read and checked)");
       cmd->add_option("--model", req->model, "an MDP or POMDP model file (.mdp, .pomdp) to induce the DTMC from");
       cmd->add_option("--policy", req->policy, "the policy: state,action rows as dtplan solve --policy writes them");
       cmd->add_option("--label", req->labels, "with --model: define a label NAME=STATE,STATE,... (repeatable)");
       cmd->add_option("--lab", req->lab, "with --model: labels from a PRISM .lab file");
       cmd->add_option("--precision", req->precision, "guaranteed |value - exact| <= E (default 1e-6)");
       cmd->add_option("--min-precision", req->min_precision,
                       "refine an undecided P~p down to this precision (default 1e-15; = --precision: no refinement)");
       cmd->add_flag("--exact", req->exact, "solve with sparse LU (small models), with a certified bound");
       cmd->add_option("--storage", req->storage,
                       "interval iteration: double (default), or float: sweep a copy with float probabilities rounded "
                       "down and 32-bit offsets (8 bytes per non-zero); the bounds still hold for the chain as read, "
                       "rounding included (status iteration_limit when it keeps them from closing)");
       cmd->add_option("--values", req->values, "write state,value,lower,upper rows");
       cmd->add_option("--export", req->export_base, "write BASE.tra/.lab/.pm/.drn (and .srew) for PRISM and Storm");
       cmd->add_flag("--json", req->json, "print a JSON summary");
       cmd->callback([req] { dtplan::cli::set_exit_status(run(*req)); });
     }});

}  // namespace cmd_check
}  // namespace
