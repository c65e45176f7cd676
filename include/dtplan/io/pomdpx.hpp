#pragma once
/// \file
/// POMDPX (APPL/SARSOP's factored XML format): read as its factored document or into an enumerated
/// `sparse_pomdp`, and write any explicit model, including the fully observable form of an MDP.
///
/// Reading handles the format as SARSOP's examples use it: state variables (`vnamePrev` /
/// `vnameCurr`, `fullyObs`), observation, action and reward variables with `ValueEnum` or
/// `NumValues` (values then named s0, s1, ... / o0, ... / a0, ...), `CondProb` and `Func` tables
/// of type TBL whose `Instance` strings use `*` (every value, the same number) and `-` (every value,
/// numbers in row-major order over the `-` positions), and `uniform` / `identity` tables. Later
/// entries override earlier ones.
///
/// Flattening (the documented order): a joint value of several variables is the mixed-radix number
/// with the first declared variable most significant. States are joint values of the state
/// variables in declaration order; actions of the action variables. Observations are joint
/// values of the observation variables followed by the *fully observed* state variables (after the
/// transition), so that the flat POMDP keeps what a MOMDP agent sees: |O| = Π|obs vars| · Π|fullyObs vars|.
/// Rewards: the sum of all `Func` tables; a table that depends on current-state variables is
/// averaged under T, giving R(s, a). Transition tables may depend on actions and previous-state
/// variables, observation tables on actions and current-state variables.
///
/// Reading is in two steps: the XML becomes a `factored_pomdpx` document (the file's variables,
/// tables and entries as written; `read_factored_pomdpx` stops here, after checking what they mean,
/// so a 400 KB RockSample_11_11 stays 400 KB), and `flatten_pomdpx` enumerates it.
///
/// The XML is parsed by Boost.PropertyTree's XML reader; errors name the element and what was
/// wrong. Writing emits one state variable, one observation variable and one action variable with
/// single-entry tables of the non-zeros (values shortest-exact).
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail_cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/factored_pomdpx.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>
#include <dtplan/policy/state_slices.hpp>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace dtplan {

namespace io_detail {

class pomdpx_reader {
 public:
  using ptree = boost::property_tree::ptree;

  pomdpx_reader(std::string file, const cassandra_options& options) : file_(std::move(file)), options_(options) {}

  /// The XML text as a document: elements, names, instances and numbers as written (the syntax is
  /// checked here, what the names and numbers mean by `compile`).
  factored_pomdpx document(std::string_view text) {
    ptree doc;
    try {
      std::istringstream in{std::string(text)};
      boost::property_tree::read_xml(in, doc);
    } catch (const boost::property_tree::xml_parser_error& e) {
      throw error({.message = "malformed XML: " + e.message(), .where = {.file = file_, .line = e.line()},
                   .hint = "POMDPX is XML; check that every element is closed"});
    }
    const ptree* root = doc.get_child_optional("pomdpx").get_ptr();
    if (root == nullptr) fail("<pomdpx>", "no <pomdpx> root element", "a POMDPX document", first_element(doc));
    factored_pomdpx out;
    out.description = trimmed(root->get<std::string>("Description", ""));
    out.discount = read_discount(*root);
    document_variables(child(*root, "Variable", "<pomdpx>"), out);
    document_section(child(*root, "InitialStateBelief", "<pomdpx>"), "<InitialStateBelief>", true, out.initial);
    document_section(child(*root, "StateTransitionFunction", "<pomdpx>"), "<StateTransitionFunction>", true,
                     out.transitions);
    document_section(child(*root, "ObsFunction", "<pomdpx>"), "<ObsFunction>", true, out.observation_tables);
    if (const auto r = root->get_child_optional("RewardFunction"))
      document_section(*r, "<RewardFunction>", false, out.rewards);
    return out;
  }

  /// Checks what the document means (names, values, table shapes, probabilities) and keeps its
  /// tables for `build`, without enumerating the joint state space.
  void compile(const factored_pomdpx& d) {
    discount_ = d.discount;
    if (!(discount_ > 0.0 && discount_ <= 1.0))
      fail("<Discount>", "invalid discount", "a value in (0, 1]", format_real(discount_));
    declare_variables(d);
    compile_initial(d.initial);
    compile_transitions(d.transitions);
    compile_observations(d.observation_tables);
    compile_rewards(d.rewards);
  }

  sparse_pomdp read(std::string_view text) {
    compile(document(text));
    return build();
  }

  /// The enumerated model of the compiled document.
  sparse_pomdp build() { return flatten(); }

 private:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

  // ---------------------------------------------------------------- errors
  [[noreturn]] void fail(const std::string& element, std::string message, std::string expected = {},
                         std::string found = {}, std::string hint = {}) const {
    throw error({.message = "in " + element + ": " + message, .where = {.file = file_}, .expected = std::move(expected),
                 .found = std::move(found), .hint = std::move(hint)});
  }
  void warn(std::string text) {
    std::string full = file_ + ": warning: " + text;
    if (options_.on_warning) options_.on_warning(full);
  }
  static std::string first_element(const ptree& t) {
    for (const auto& [k, v] : t)
      if (k != "<xmlcomment>" && k != "<xmlattr>") return "<" + k + ">";
    return "an empty document";
  }
  const ptree& child(const ptree& t, const char* name, const std::string& where) const {
    const auto c = t.get_child_optional(name);
    if (!c) fail(where, std::string("missing <") + name + ">", std::string("a <") + name + "> element");
    return *c;
  }
  static std::string trimmed(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
  }
  static std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n')) ++i;
      const std::size_t b = i;
      while (i < s.size() && !(s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n')) ++i;
      if (i > b) out.push_back(s.substr(b, i - b));
    }
    return out;
  }
  real number(const std::string& w, const std::string& where) const {
    real v = 0.0;
    std::string_view t = w;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v))
      fail(where, "invalid number", "a finite number", "'" + w.substr(0, 40) + "'");
    return v;
  }
  std::string attribute(const ptree& t, const char* name) const {
    return t.get<std::string>(std::string("<xmlattr>.") + name, "");
  }

  // ---------------------------------------------------------------- the document (syntax)
  real read_discount(const ptree& root) {
    const auto d = root.get_optional<std::string>("Discount");
    if (!d) {
      warn("no <Discount>; using discount 1 (undiscounted)");
      return 1.0;
    }
    const real v = number(trimmed(*d), "<Discount>");
    if (!(v > 0.0 && v <= 1.0)) fail("<Discount>", "invalid discount", "a value in (0, 1]", format_real(v));
    return v;
  }

  void document_values(const ptree& t, pomdpx_variable& v, char prefix, const std::string& where) {
    const auto e = t.get_optional<std::string>("ValueEnum");
    const auto n = t.get_optional<std::string>("NumValues");
    if (e && n) fail(where, "both <ValueEnum> and <NumValues>", "one of them");
    if (e) {
      v.values = words(*e);
    } else if (n) {
      v.numbered = true;
      const real count = number(trimmed(*n), where + " <NumValues>");
      if (!(count >= 1 && count <= static_cast<real>(options_.max_entries)) || count != std::floor(count))
        fail(where + " <NumValues>", "invalid number of values",
             "a whole number from 1 to " + std::to_string(options_.max_entries), trimmed(*n));
      for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) v.values.push_back(prefix + std::to_string(i));
    } else {
      fail(where, "no values", "<ValueEnum> or <NumValues>");
    }
  }

  void document_variables(const ptree& vars, factored_pomdpx& d) {
    for (const auto& [key, t] : vars) {
      if (key == "StateVar") {
        pomdpx_variable v;
        v.prev_name = attribute(t, "vnamePrev");
        v.curr_name = attribute(t, "vnameCurr");
        const std::string where = "<StateVar vnamePrev=\"" + v.prev_name + "\">";
        const std::string fo = attribute(t, "fullyObs");
        if (fo != "" && fo != "true" && fo != "false") fail(where, "invalid fullyObs", "'true' or 'false'", "'" + fo + "'");
        v.observed = fo == "true";
        document_values(t, v, 's', where);
        v.name = v.prev_name.size() > 2 && v.prev_name.ends_with("_0") ? v.prev_name.substr(0, v.prev_name.size() - 2)
                                                                       : v.prev_name;
        d.states.push_back(std::move(v));
      } else if (key == "ObsVar" || key == "ActionVar") {
        pomdpx_variable v;
        v.name = attribute(t, "vname");
        const bool obs = key == "ObsVar";
        document_values(t, v, obs ? 'o' : 'a', "<" + key + " vname=\"" + v.name + "\">");
        (obs ? d.observations : d.actions).push_back(std::move(v));
      } else if (key == "RewardVar") {
        d.reward_variables.push_back(attribute(t, "vname"));
      } else if (key != "<xmlcomment>" && key != "<xmlattr>") {
        fail("<Variable>", "unexpected element <" + key + ">", "<StateVar>, <ObsVar>, <ActionVar> or <RewardVar>");
      }
    }
  }

  void document_section(const ptree& section, const std::string& name, bool conditional, std::vector<pomdpx_table>& out) {
    const char* element = conditional ? "CondProb" : "Func";
    for (const auto& [key, c] : section) {
      if (key == "<xmlcomment>" || key == "<xmlattr>") continue;
      if (key != element) fail(name, "unexpected <" + key + ">", std::string("<") + element + ">");
      out.push_back(document_table(c, name + " <" + element + ">", conditional));
    }
  }

  pomdpx_table document_table(const ptree& t, const std::string& where, bool conditional) {
    pomdpx_table out;
    const std::string var_text = trimmed(t.get<std::string>("Var", ""));
    const auto vars = words(var_text);
    if (vars.size() != 1)
      fail(where, vars.empty() ? "no <Var>" : "more than one variable in <Var>", "exactly one variable name",
           "'" + var_text + "'", vars.size() > 1 ? "dtplan reads one variable per <CondProb>; split the table" : "");
    out.variable = vars[0];
    const std::string at = where + " of '" + vars[0] + "'";
    const auto parents = words(trimmed(t.get<std::string>("Parent", "null")));
    if (!(parents.size() == 1 && parents[0] == "null")) out.parents = parents;
    const auto param = t.get_child_optional("Parameter");
    if (!param) fail(at, "no <Parameter>", "a <Parameter type=\"TBL\">");
    const std::string type = attribute(*param, "type");
    if (!type.empty() && type != "TBL")
      fail(at, "unsupported <Parameter> type", "type=\"TBL\"", "'" + type + "'", "dtplan reads tables (TBL) only");
    const char* table_name = conditional ? "ProbTable" : "ValueTable";
    std::size_t k = 0;
    for (const auto& [key, entry] : *param) {
      if (key == "<xmlattr>" || key == "<xmlcomment>") continue;
      ++k;
      if (key != "Entry") fail(at, "unexpected <" + key + "> in <Parameter>", "<Entry>");
      const std::string here = at + " <Entry> " + std::to_string(k);
      pomdpx_entry e;
      e.instance = words(entry.get<std::string>("Instance", ""));
      const auto text = entry.get_optional<std::string>(table_name);
      if (!text) fail(here, std::string("no <") + table_name + ">", std::string("a <") + table_name + "> element");
      const auto values = words(*text);
      if (values.size() == 1 && (values[0] == "uniform" || values[0] == "identity")) {
        if (!conditional) fail(here, "'" + values[0] + "' in a <ValueTable>", "numbers");
        e.keyword = values[0];
      } else {
        e.values.reserve(values.size());
        for (const auto& w : values) e.values.push_back(number(w, here + " <" + table_name + ">"));
      }
      out.entries.push_back(std::move(e));
    }
    if (k == 0) fail(at, "no <Entry> in <Parameter>", "one or more entries");
    return out;
  }

  // ---------------------------------------------------------------- variables (meaning)
  enum class role : std::uint8_t { action, prev, curr, observation, reward };
  struct variable {
    std::string name;
    std::vector<std::string> values;
    std::unordered_map<std::string, std::uint32_t> index;
    bool fully_observed = false;
    bool anonymous = false;  ///< values from <NumValues>: the flat model keeps no names
  };
  struct var_ref {
    role kind;
    std::uint32_t id;  // into states_ (prev/curr), actions_, observations_
  };

  variable declare_values(const pomdpx_variable& d, const std::string& where) {
    variable v;
    v.values = d.values;
    v.anonymous = d.numbered;
    if (v.values.empty()) fail(where, "empty <ValueEnum>", "at least one value");
    for (std::uint32_t i = 0; i < v.values.size(); ++i) {
      const auto& w = v.values[i];
      if (w == "*" || w == "-") fail(where, "value named '" + w + "'", "a name other than '*' and '-'");
      if (!v.index.emplace(w, i).second) fail(where, "duplicate value '" + w + "'", "distinct value names");
    }
    return v;
  }

  void add_name(const std::string& name, var_ref r, const std::string& where) {
    if (name.empty()) fail(where, "a variable without a name", "a vname (or vnamePrev and vnameCurr) attribute");
    if (!names_.emplace(name, r).second) fail(where, "variable name '" + name + "' used twice", "distinct variable names");
  }

  void declare_variables(const factored_pomdpx& d) {
    for (const auto& sv : d.states) {
      const std::string where = "<StateVar vnamePrev=\"" + sv.prev() + "\">";
      variable v = declare_values(sv, where);
      v.fully_observed = sv.observed;
      v.name = sv.prev();
      const auto id = static_cast<std::uint32_t>(states_.size());
      add_name(sv.prev(), {role::prev, id}, where);
      add_name(sv.curr(), {role::curr, id}, where);
      curr_names_.push_back(sv.curr());
      states_.push_back(std::move(v));
    }
    for (const auto& [list, key, kind] : {std::tuple{&d.observations, "ObsVar", role::observation},
                                          std::tuple{&d.actions, "ActionVar", role::action}}) {
      auto& into = kind == role::observation ? observations_ : actions_;
      for (const auto& dv : *list) {
        const std::string where = std::string("<") + key + " vname=\"" + dv.name + "\">";
        variable v = declare_values(dv, where);
        v.name = dv.name;
        add_name(v.name, {kind, static_cast<std::uint32_t>(into.size())}, where);
        into.push_back(std::move(v));
      }
    }
    for (const auto& r : d.reward_variables) add_name(r, {role::reward, 0}, "<RewardVar>");
    if (states_.empty()) fail("<Variable>", "no <StateVar>", "at least one state variable");
    if (actions_.empty()) fail("<Variable>", "no <ActionVar>", "an action variable");
    num_states_ = joint_size(states_, "state");
    num_actions_ = joint_size(actions_, "action");
    std::size_t obs = 1;
    for (const auto& v : observations_) obs *= v.values.size(), check_size(obs, "observation");
    for (const auto& v : states_)
      if (v.fully_observed) obs *= v.values.size(), check_size(obs, "observation");
    num_obs_ = static_cast<std::uint32_t>(obs);
    check_size(std::size_t{num_states_} * num_actions_, "state-action pair");
  }
  void check_size(std::size_t n, const char* what) const {
    if (n > options_.max_entries)
      fail("<Variable>", std::string("too many joint ") + what + "s for the reader's limit",
           "at most " + std::to_string(options_.max_entries) + " (cassandra_options::max_entries)", std::to_string(n));
  }
  std::uint32_t joint_size(const std::vector<variable>& vars, const char* what) const {
    std::size_t n = 1;
    for (const auto& v : vars) n *= v.values.size(), check_size(n, what);
    return static_cast<std::uint32_t>(n);
  }
  const variable& var_of(var_ref r) const {
    switch (r.kind) {
      case role::action: return actions_[r.id];
      case role::observation: return observations_[r.id];
      default: return states_[r.id];
    }
  }

  // ---------------------------------------------------------------- tables (meaning)
  /// A table over (parents..., [variable]), later entries overriding earlier ones. A `Func` is dense
  /// over its parents' joint values (`values`); a `CondProb` holds, per joint parent value (row-major),
  /// the sparse distribution of its variable (`rows`), so a flat 10^4-state table stays small.
  struct table {
    std::vector<var_ref> dims;  // parents, then the variable itself for a CondProb
    std::vector<std::uint32_t> sizes;
    bool conditional = false;
    std::vector<real> values;
    std::vector<std::vector<weighted_index>> rows;
    std::vector<std::string> dim_names;
    std::string where;
  };

  table compile_table(const pomdpx_table& t, const std::string& where, bool conditional) {
    table out;
    const auto it = names_.find(t.variable);
    if (it == names_.end()) fail(where, "unknown variable '" + t.variable + "' in <Var>", "a variable declared in <Variable>");
    var_ = it->second;
    out.where = where + " of '" + t.variable + "'";
    const std::string& at = out.where;
    for (const auto& p : t.parents) {
      const auto pit = names_.find(p);
      if (pit == names_.end()) fail(at, "unknown parent variable '" + p + "'", "a variable declared in <Variable>");
      if (pit->second.kind == role::reward) fail(at, "a reward variable as a parent", "state, action or observation variables");
      out.dims.push_back(pit->second);
      out.dim_names.push_back(p);
    }
    if (conditional) {
      if (var_.kind == role::reward || var_.kind == role::action)
        fail(at, "neither a state nor an observation variable", "a <CondProb> of a state or observation variable");
      out.dims.push_back(var_);
      out.dim_names.push_back(t.variable);
    } else if (var_.kind != role::reward) {
      fail(at, "not a reward variable", "a <Func> of a <RewardVar>");
    }
    out.conditional = conditional;
    std::size_t slices = 1;
    for (std::size_t i = 0; i < out.dims.size(); ++i) {
      out.sizes.push_back(static_cast<std::uint32_t>(var_of(out.dims[i]).values.size()));
      if (conditional && i + 1 == out.dims.size()) break;
      slices *= out.sizes.back();
      if (slices > options_.max_entries / 8)
        fail(at, "table too large for the reader's limit",
             "at most " + std::to_string(options_.max_entries / 8) + " joint parent values (cassandra_options::max_entries / 8)");
    }
    charge(slices, at);
    if (conditional) out.rows.resize(slices);
    else out.values.assign(slices, 0.0);
    if (t.entries.empty()) fail(at, "no <Entry> in <Parameter>", "one or more entries");
    for (std::size_t k = 0; k < t.entries.size(); ++k)
      compile_entry(out, t.entries[k], at + " <Entry> " + std::to_string(k + 1), conditional);
    for (auto& row : out.rows) {
      // Stable, so that among assignments to one value the latest stays last and holds.
      std::stable_sort(row.begin(), row.end(), [](const weighted_index& x, const weighted_index& y) { return x.index < y.index; });
      std::size_t w = 0;
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (i + 1 < row.size() && row[i + 1].index == row[i].index) continue;
        if (row[i].probability != 0.0) row[w++] = row[i];
      }
      row.resize(w);
    }
    return out;
  }

  void compile_entry(table& tbl, const pomdpx_entry& entry, const std::string& where, bool conditional) {
    const auto& tokens = entry.instance;
    if (tokens.size() != tbl.dims.size()) {
      std::string instance;
      for (const auto& w : tokens) instance += (instance.empty() ? "" : " ") + w;
      fail(where, "wrong number of values in <Instance>",
           std::to_string(tbl.dims.size()) + " (one per " + (conditional ? "parent and the variable" : "parent") + ")",
           std::to_string(tokens.size()) + " in '" + instance.substr(0, 60) + "'");
    }
    const std::size_t n = tokens.size();
    std::vector<std::uint32_t> fixed(n, none);
    std::vector<std::size_t> dashes;
    std::size_t expanded = 1, dash_cells = 1;
    for (std::size_t i = 0; i < n; ++i) {
      if (tokens[i] == "*" || tokens[i] == "-") {
        expanded *= tbl.sizes[i];
        if (tokens[i] == "-") dashes.push_back(i), dash_cells *= tbl.sizes[i];
        continue;
      }
      const auto& v = var_of(tbl.dims[i]);
      const auto it = v.index.find(tokens[i]);
      if (it == v.index.end())
        fail(where, "unknown value '" + tokens[i] + "' of variable '" + tbl.dim_names[i] + "'",
             "one of its values, '*' or '-'");
      fixed[i] = it->second;
    }
    charge(expanded, where);
    const char* table_name = conditional ? "ProbTable" : "ValueTable";
    enum class kind { list, uniform, identity } k = kind::list;
    const std::vector<real>& numbers = entry.values;
    if (!conditional && !entry.keyword.empty()) fail(where, "'" + entry.keyword + "' in a <ValueTable>", "numbers");
    if (entry.keyword == "uniform") {
      k = kind::uniform;
    } else if (entry.keyword == "identity") {
      if (dashes.size() != 2 || tbl.sizes[dashes[0]] != tbl.sizes[dashes[1]] || dashes[1] != n - 1) {
        std::string instance;
        for (const auto& w : tokens) instance += (instance.empty() ? "" : " ") + w;
        fail(where, "'identity' needs two '-' of the same size, the last for the variable",
             "an <Instance> like 'a - -'", "'" + instance + "'");
      }
      k = kind::identity;
    } else {
      if (!entry.keyword.empty()) fail(where, "unknown keyword '" + entry.keyword + "'", "'uniform', 'identity' or numbers");
      if (numbers.size() != dash_cells && numbers.size() != 1)
        fail(where, std::string("wrong number of values in <") + table_name + ">",
             std::to_string(dash_cells) + " (the product of the sizes of the '-' positions) or 1",
             std::to_string(numbers.size()));
      if (conditional)
        for (real p : numbers)
          if (!(p >= 0.0 && p <= 1.0)) fail(where, "invalid probability", "a value in [0, 1]", format_real(p));
    }
    // Enumerate every cell the instance covers, in row-major order (the last free position fastest).
    std::vector<std::uint32_t> at(n, 0);
    std::vector<std::size_t> free_dims;
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed[i] != none) at[i] = fixed[i];
      else free_dims.push_back(i);
    }
    for (bool more = true; more;) {
      std::size_t cell = 0, dash = 0;
      for (std::size_t i = 0; i < n; ++i) cell = cell * tbl.sizes[i] + at[i];
      for (std::size_t d : dashes) dash = dash * tbl.sizes[d] + at[d];
      real value = 0.0;
      switch (k) {
        case kind::uniform: value = 1.0 / tbl.sizes[n - 1]; break;
        case kind::identity: value = at[dashes[0]] == at[dashes[1]] ? 1.0 : 0.0; break;
        case kind::list: value = numbers.size() == 1 ? numbers[0] : numbers[dash]; break;
      }
      if (tbl.conditional) tbl.rows[cell / tbl.sizes[n - 1]].push_back({static_cast<std::uint32_t>(cell % tbl.sizes[n - 1]), value});
      else tbl.values[cell] = value;
      more = false;
      for (std::size_t j = free_dims.size(); j-- > 0;) {
        const std::size_t d = free_dims[j];
        if (++at[d] < tbl.sizes[d]) {
          more = true;
          break;
        }
        at[d] = 0;
      }
    }
  }

  void charge(std::size_t n, const std::string& where) {
    cells_ += n;
    if (cells_ > 4 * options_.max_entries)
      fail(where, "the file expands to more table cells than the reader's limit",
           "at most " + std::to_string(4 * options_.max_entries) + " (4 · cassandra_options::max_entries)");
  }

  /// Checks that every slice over the last dimension sums to one (renormalising within tolerance).
  void check_conditional(table& t) {
    const std::size_t slices = t.rows.size();
    std::size_t renormalised = 0;
    for (std::size_t r = 0; r < slices; ++r) {
      real sum = 0.0;
      for (const auto& e : t.rows[r]) sum += e.probability;
      if (!(std::abs(sum - 1.0) <= options_.tolerance)) {
        // Name the parent values of the slice.
        std::string given;
        std::size_t rest = r;
        std::vector<std::string> parts(t.dims.size() - 1);
        for (std::size_t i = t.dims.size() - 1; i-- > 0;) {
          parts[i] = t.dim_names[i] + "=" + var_of(t.dims[i]).values[rest % t.sizes[i]];
          rest /= t.sizes[i];
        }
        for (const auto& p : parts) given += (given.empty() ? "" : ", ") + p;
        fail(t.where, "probabilities of '" + t.dim_names.back() + "'" + (given.empty() ? "" : " given " + given) +
                          " do not sum to one",
             "a sum of 1 within " + format_real(options_.tolerance), "sum " + format_real(sum),
             sum == 0.0 ? "no entry covers these parent values" : "");
      }
      if (std::abs(sum - 1.0) > 1e-12 && options_.renormalise) {
        for (auto& e : t.rows[r]) e.probability /= sum;
        ++renormalised;
      }
    }
    if (renormalised != 0)
      warn(t.where + ": renormalised " + std::to_string(renormalised) + " distributions within the tolerance");
  }

  void compile_initial(const std::vector<pomdpx_table>& tables) {
    initial_.assign(states_.size(), {});
    for (const auto& t : tables) {
      table tbl = compile_table(t, "<InitialStateBelief> <CondProb>", true);
      if (tbl.dims.size() != 1)
        fail(tbl.where, "the initial belief of '" + tbl.dim_names.back() + "' has parents", "<Parent>null</Parent>");
      if (var_.kind != role::prev && var_.kind != role::curr)
        fail(tbl.where, "not a state variable", "an initial belief of a state variable");
      check_conditional(tbl);
      if (!initial_[var_.id].empty()) fail(tbl.where, "two initial beliefs for '" + tbl.dim_names.back() + "'", "one");
      initial_[var_.id] = std::move(tbl.rows[0]);
    }
    for (std::size_t i = 0; i < states_.size(); ++i)
      if (initial_[i].empty())
        fail("<InitialStateBelief>", "no initial belief for state variable '" + states_[i].name + "'",
             "a <CondProb> with <Var>" + states_[i].name + "</Var>");
  }

  void compile_transitions(const std::vector<pomdpx_table>& tables) {
    transitions_.resize(states_.size());
    std::vector<bool> seen(states_.size(), false);
    for (const auto& t : tables) {
      table tbl = compile_table(t, "<StateTransitionFunction> <CondProb>", true);
      if (var_.kind != role::curr)
        fail(tbl.where, "not a current-state variable", "a transition <CondProb> of a vnameCurr variable");
      for (std::size_t i = 0; i + 1 < tbl.dims.size(); ++i)
        if (tbl.dims[i].kind != role::action && tbl.dims[i].kind != role::prev)
          fail(tbl.where, "parent '" + tbl.dim_names[i] + "'", "actions and previous-state variables (vnamePrev)",
               "", "dtplan does not read transitions that depend on other current-state variables");
      if (seen[var_.id]) fail(tbl.where, "two transition tables for '" + tbl.dim_names.back() + "'", "one");
      seen[var_.id] = true;
      check_conditional(tbl);
      transitions_[var_.id] = std::move(tbl);
    }
    for (std::size_t i = 0; i < states_.size(); ++i)
      if (!seen[i])
        fail("<StateTransitionFunction>", "no transition for state variable '" + curr_names_[i] + "'",
             "a <CondProb> with <Var>" + curr_names_[i] + "</Var>");
  }

  void compile_observations(const std::vector<pomdpx_table>& tables) {
    obs_tables_.resize(observations_.size());
    std::vector<bool> seen(observations_.size(), false);
    for (const auto& t : tables) {
      table tbl = compile_table(t, "<ObsFunction> <CondProb>", true);
      if (var_.kind != role::observation)
        fail(tbl.where, "not an observation variable", "an <ObsFunction> <CondProb> of an <ObsVar>");
      for (std::size_t i = 0; i + 1 < tbl.dims.size(); ++i)
        if (tbl.dims[i].kind != role::action && tbl.dims[i].kind != role::curr)
          fail(tbl.where, "parent '" + tbl.dim_names[i] + "'", "actions and current-state variables (vnameCurr)");
      if (seen[var_.id]) fail(tbl.where, "two tables for '" + tbl.dim_names.back() + "'", "one");
      seen[var_.id] = true;
      check_conditional(tbl);
      obs_tables_[var_.id] = std::move(tbl);
    }
    for (std::size_t i = 0; i < observations_.size(); ++i)
      if (!seen[i])
        fail("<ObsFunction>", "no table for observation variable '" + observations_[i].name + "'",
             "a <CondProb> with <Var>" + observations_[i].name + "</Var>");
  }

  void compile_rewards(const std::vector<pomdpx_table>& tables) {
    for (const auto& t : tables) {
      table tbl = compile_table(t, "<RewardFunction> <Func>", false);
      for (std::size_t i = 0; i < tbl.dims.size(); ++i)
        if (tbl.dims[i].kind == role::observation)
          fail(tbl.where, "parent '" + tbl.dim_names[i] + "'", "actions and state variables",
               "", "dtplan does not read rewards that depend on observations from POMDPX");
      rewards_.push_back(std::move(tbl));
    }
  }

  // ---------------------------------------------------------------- flattening
  /// The index of a table cell for a joint (s, a, s′) assignment; the variable's own value is added by the caller.
  std::size_t offset(const table& t, std::size_t parents, const std::vector<std::uint32_t>& s,
                     const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& s2) const {
    std::size_t cell = 0;
    for (std::size_t i = 0; i < parents; ++i) {
      const auto& d = t.dims[i];
      const std::uint32_t v = d.kind == role::action ? a[d.id] : d.kind == role::prev ? s[d.id] : s2[d.id];
      cell = cell * t.sizes[i] + v;
    }
    return cell;
  }
  static void decode(std::uint32_t x, const std::vector<variable>& vars, std::vector<std::uint32_t>& out) {
    out.resize(vars.size());
    for (std::size_t i = vars.size(); i-- > 0;) {
      const auto n = static_cast<std::uint32_t>(vars[i].values.size());
      out[i] = x % n;
      x /= n;
    }
  }

  /// Π of per-variable sparse distributions, as a sorted joint distribution.
  static void product(const std::vector<const std::vector<weighted_index>*>& factors,
                      const std::vector<std::uint32_t>& radix, std::vector<weighted_index>& out) {
    out.assign(1, {0, 1.0});
    std::vector<weighted_index> next;
    for (std::size_t i = 0; i < factors.size(); ++i) {
      next.clear();
      for (const auto& x : out)
        for (const auto& y : *factors[i]) next.push_back({x.index * radix[i] + y.index, x.probability * y.probability});
      out.swap(next);
    }
  }

  sparse_pomdp flatten() {
    const std::uint32_t n = num_states_, na = num_actions_;
    std::vector<std::uint32_t> s_radix, o_radix;
    for (const auto& v : states_) s_radix.push_back(static_cast<std::uint32_t>(v.values.size()));
    for (const auto& v : observations_) o_radix.push_back(static_cast<std::uint32_t>(v.values.size()));
    for (const auto& v : states_)
      if (v.fully_observed) o_radix.push_back(static_cast<std::uint32_t>(v.values.size()));

    // Transitions, row s·|A| + a. Counted first (a row's non-zeros are the product of its factors'),
    // so that the limit is checked before anything is allocated and the arrays are allocated once:
    // growing them by doubling held up to twice RockSample_11_11's 4 M + 6.7 M non-zeros at the end.
    std::vector<std::uint32_t> s, a, s2;
    std::size_t t_total = 0, o_total = 0;
    for (std::uint32_t x = 0; x < n; ++x) {
      decode(x, states_, s);
      for (std::uint32_t y = 0; y < na; ++y) {
        decode(y, actions_, a);
        std::size_t row = 1, obs = 1;
        for (const table& t : transitions_) row *= t.rows[offset(t, t.dims.size() - 1, s, a, s)].size();
        for (const table& t : obs_tables_) obs *= t.rows[offset(t, t.dims.size() - 1, s, a, s)].size();
        t_total += row, o_total += obs;
      }
      if (t_total + o_total > 4 * options_.max_entries) break;
    }
    charge(t_total, "<StateTransitionFunction>");
    charge(o_total, "<ObsFunction>");
    std::vector<nnz_index> offsets(std::size_t{n} * na + 1, 0);
    std::vector<state_index> columns;
    std::vector<real> probabilities;
    columns.reserve(t_total);
    probabilities.reserve(t_total);
    std::vector<real> rewards(std::size_t{n} * na, 0.0);
    std::vector<const std::vector<weighted_index>*> factors(states_.size());
    std::vector<weighted_index> joint;
    for (std::uint32_t x = 0; x < n; ++x) {
      decode(x, states_, s);
      for (std::uint32_t y = 0; y < na; ++y) {
        decode(y, actions_, a);
        for (std::size_t i = 0; i < states_.size(); ++i) {
          const table& t = transitions_[i];
          factors[i] = &t.rows[offset(t, t.dims.size() - 1, s, a, s)];
        }
        product(factors, s_radix, joint);
        const std::size_t row = std::size_t{x} * na + y;
        real reward = 0.0;
        for (const table& r : rewards_) {
          bool uses_next = false;
          for (const auto& d : r.dims) uses_next |= d.kind == role::curr;
          if (!uses_next) {
            reward += r.values[offset(r, r.dims.size(), s, a, s)];
            continue;
          }
          for (const auto& [z, p] : joint) {
            decode(z, states_, s2);
            reward += p * r.values[offset(r, r.dims.size(), s, a, s2)];
          }
        }
        rewards[row] = reward;
        for (const auto& [z, p] : joint) {
          columns.push_back(z);
          probabilities.push_back(p);
        }
        offsets[row + 1] = columns.size();
      }
    }
    // Observations, row a·|S| + s′: the observation variables, then the fully observed state variables.
    std::vector<nnz_index> obs_offsets(std::size_t{na} * n + 1, 0);
    std::vector<observation_index> obs_columns;
    std::vector<real> obs_probabilities;
    obs_columns.reserve(o_total);
    obs_probabilities.reserve(o_total);
    std::vector<const std::vector<weighted_index>*> ofactors(o_radix.size());
    std::vector<std::vector<weighted_index>> observed(states_.size());
    for (std::uint32_t y = 0; y < na; ++y) {
      decode(y, actions_, a);
      for (std::uint32_t z = 0; z < n; ++z) {
        decode(z, states_, s2);
        for (std::size_t i = 0; i < observations_.size(); ++i) {
          const table& t = obs_tables_[i];
          ofactors[i] = &t.rows[offset(t, t.dims.size() - 1, s2, a, s2)];
        }
        std::size_t k = observations_.size();
        for (std::size_t i = 0; i < states_.size(); ++i)
          if (states_[i].fully_observed) {
            observed[i].assign(1, {s2[i], 1.0});
            ofactors[k++] = &observed[i];
          }
        product(ofactors, o_radix, joint);
        for (const auto& [o, p] : joint) {
          obs_columns.push_back(o);
          obs_probabilities.push_back(p);
        }
        obs_offsets[std::size_t{y} * n + z + 1] = obs_columns.size();
      }
    }
    // Initial belief: the product of the per-variable beliefs.
    std::vector<const std::vector<weighted_index>*> ifactors(states_.size());
    for (std::size_t i = 0; i < states_.size(); ++i) ifactors[i] = &initial_[i];
    product(ifactors, s_radix, joint);
    sparse_distribution start;
    for (const auto& [z, p] : joint) start.add(z, p);

    model_metadata meta;
    meta.state_names = joint_names(states_, {});
    meta.action_names = joint_names(actions_, {});
    std::vector<const variable*> obs_vars;
    for (const auto& v : observations_) obs_vars.push_back(&v);
    for (const auto& v : states_)
      if (v.fully_observed) obs_vars.push_back(&v);
    meta.observation_names = joint_names_of(obs_vars);
    meta.source = file_;
    sparse_mdp mdp(n, na, std::move(offsets), std::move(columns), std::move(probabilities), std::move(rewards),
                   discount_, std::move(start), std::move(meta));
    return sparse_pomdp(std::move(mdp), num_obs_, std::move(obs_offsets), std::move(obs_columns),
                        std::move(obs_probabilities));
  }

  std::vector<std::string> joint_names(const std::vector<variable>& vars, int) const {
    std::vector<const variable*> p;
    for (const auto& v : vars) p.push_back(&v);
    return joint_names_of(p);
  }
  /// Names of joint values: the values joined by '-' (the single value for one variable).
  static std::vector<std::string> joint_names_of(const std::vector<const variable*>& vars) {
    if (std::all_of(vars.begin(), vars.end(), [](const variable* v) { return v->anonymous; })) return {};
    std::vector<std::string> names{""};
    for (const variable* v : vars) {
      std::vector<std::string> next;
      next.reserve(names.size() * v->values.size());
      for (const auto& prefix : names)
        for (const auto& w : v->values) next.push_back(prefix.empty() ? w : prefix + "-" + w);
      names.swap(next);
    }
    return names;
  }

  std::string file_;
  const cassandra_options& options_;
  real discount_ = 1.0;
  std::vector<variable> states_, actions_, observations_;
  std::vector<std::string> curr_names_;
  std::unordered_map<std::string, var_ref> names_;
  var_ref var_{role::reward, 0};
  std::uint32_t num_states_ = 0, num_actions_ = 0, num_obs_ = 1;
  std::vector<std::vector<weighted_index>> initial_;
  std::vector<table> transitions_, obs_tables_, rewards_;
  std::size_t cells_ = 0;
};

/// A value name POMDPX can hold verbatim (and SARSOP's tokeniser reads back): no spaces, no XML specials.
inline bool valid_pomdpx_name(std::string_view w) {
  if (w.empty() || !((w[0] >= 'a' && w[0] <= 'z') || (w[0] >= 'A' && w[0] <= 'Z') || w[0] == '_')) return false;
  for (char c : w)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.'))
      return false;
  return true;
}
inline std::vector<std::string> pomdpx_names(const std::vector<std::string>& names, std::size_t count, char prefix) {
  bool ok = names.size() == count;
  std::unordered_map<std::string_view, int> seen;
  for (std::size_t i = 0; ok && i < names.size(); ++i) ok = valid_pomdpx_name(names[i]) && seen.emplace(names[i], 0).second;
  if (ok) return names;
  std::vector<std::string> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = prefix + std::to_string(i);
  return out;
}

inline void write_pomdpx_impl(const sparse_mdp& m, const sparse_pomdp* pomdp, std::ostream& out) {
  const auto num = [](real x) { return format_real(x); };
  const auto& meta = m.metadata();
  const std::uint32_t n = m.num_states(), na = m.num_actions();
  const std::uint32_t no = pomdp ? pomdp->num_observations() : 1;
  const auto states = pomdpx_names(meta.state_names, n, 's');
  const auto actions = pomdpx_names(meta.action_names, na, 'a');
  const auto observations = pomdp ? pomdpx_names(meta.observation_names, no, 'o') : std::vector<std::string>{"none"};
  const bool named_states = states == meta.state_names, named_actions = actions == meta.action_names;
  const bool named_observations = !pomdp || observations == meta.observation_names;
  auto value_enum = [&](const std::vector<std::string>& names, bool named) {
    if (!named) {
      out << "    <NumValues>" << names.size() << "</NumValues>\n";
      return;
    }
    out << "    <ValueEnum>";
    for (std::size_t i = 0; i < names.size(); ++i) out << (i ? " " : "") << names[i];
    out << "</ValueEnum>\n";
  };
  out << "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n"
      << "<pomdpx version=\"1.0\" id=\"dtplan\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"pomdpx.xsd\">\n"
      << "<Description>written by dtplan" << (pomdp ? "" : " (fully observable form of an MDP)") << "</Description>\n"
      << "<Discount>" << num(m.discount()) << "</Discount>\n"
      << "<Variable>\n"
      << "  <StateVar vnamePrev=\"state_0\" vnameCurr=\"state_1\" fullyObs=\"" << (pomdp ? "false" : "true") << "\">\n";
  value_enum(states, named_states);
  out << "  </StateVar>\n  <ObsVar vname=\"obs\">\n";
  value_enum(observations, named_observations);
  out << "  </ObsVar>\n  <ActionVar vname=\"action\">\n";
  value_enum(actions, named_actions);
  out << "  </ActionVar>\n  <RewardVar vname=\"reward\"/>\n</Variable>\n";

  out << "<InitialStateBelief>\n<CondProb>\n<Var>state_0</Var>\n<Parent>null</Parent>\n<Parameter type=\"TBL\">\n";
  for (auto [s, p] : m.initial_distribution())
    out << "<Entry><Instance>" << states[s] << "</Instance><ProbTable>" << num(p) << "</ProbTable></Entry>\n";
  out << "</Parameter>\n</CondProb>\n</InitialStateBelief>\n";

  out << "<StateTransitionFunction>\n<CondProb>\n<Var>state_1</Var>\n<Parent>action state_0</Parent>\n"
         "<Parameter type=\"TBL\">\n";
  for (std::uint32_t a = 0; a < na; ++a)
    for (std::uint32_t s = 0; s < n; ++s)
      for (auto [s2, p] : m.transition(s, a))
        out << "<Entry><Instance>" << actions[a] << ' ' << states[s] << ' ' << states[s2] << "</Instance><ProbTable>"
            << num(p) << "</ProbTable></Entry>\n";
  out << "</Parameter>\n</CondProb>\n</StateTransitionFunction>\n";

  out << "<ObsFunction>\n<CondProb>\n<Var>obs</Var>\n<Parent>action state_1</Parent>\n<Parameter type=\"TBL\">\n";
  if (pomdp) {
    for (std::uint32_t a = 0; a < na; ++a)
      for (std::uint32_t s2 = 0; s2 < n; ++s2)
        for (auto [o, p] : pomdp->observation(a, s2))
          out << "<Entry><Instance>" << actions[a] << ' ' << states[s2] << ' ' << observations[o]
              << "</Instance><ProbTable>" << num(p) << "</ProbTable></Entry>\n";
  } else {
    out << "<Entry><Instance>* * none</Instance><ProbTable>1</ProbTable></Entry>\n";
  }
  out << "</Parameter>\n</CondProb>\n</ObsFunction>\n";

  out << "<RewardFunction>\n<Func>\n<Var>reward</Var>\n<Parent>action state_0</Parent>\n<Parameter type=\"TBL\">\n"
      << "<Entry><Instance>* *</Instance><ValueTable>0</ValueTable></Entry>\n";
  for (std::uint32_t a = 0; a < na; ++a)
    for (std::uint32_t s = 0; s < n; ++s)
      if (const real r = m.reward(s, a); r != 0.0)
        out << "<Entry><Instance>" << actions[a] << ' ' << states[s] << "</Instance><ValueTable>" << num(r)
            << "</ValueTable></Entry>\n";
  out << "</Parameter>\n</Func>\n</RewardFunction>\n</pomdpx>\n";
  if (!out) throw error("error while writing a POMDPX file");
}

}  // namespace io_detail

/// Parses POMDPX text; `file_name` is used in error messages. See the file comment for the flattening.
[[nodiscard]] inline sparse_pomdp parse_pomdpx(std::string_view text, const std::string& file_name = {},
                                               const cassandra_options& options = {}) {
  return io_detail::pomdpx_reader(file_name, options).read(text);
}

/// Reads a POMDPX file into an enumerated POMDP.
[[nodiscard]] inline sparse_pomdp read_pomdpx(const std::filesystem::path& path, const cassandra_options& options = {}) {
  const std::string text = io_detail::read_whole_file(path);
  return parse_pomdpx(text, path.string(), options);
}

/// Parses POMDPX text into its factored document, checked as `parse_pomdpx` checks it (names,
/// values, table shapes, probabilities) but not enumerated: the size of the text, not of the joint
/// state space. `write_pomdpx` writes it back entry for entry.
[[nodiscard]] inline factored_pomdpx parse_factored_pomdpx(std::string_view text, const std::string& file_name = {},
                                                           const cassandra_options& options = {}) {
  io_detail::pomdpx_reader reader(file_name, options);
  auto doc = reader.document(text);
  reader.compile(doc);
  return doc;
}

/// Reads a POMDPX file into its factored document (see `parse_factored_pomdpx`).
[[nodiscard]] inline factored_pomdpx read_factored_pomdpx(const std::filesystem::path& path,
                                                          const cassandra_options& options = {}) {
  const std::string text = io_detail::read_whole_file(path);
  return parse_factored_pomdpx(text, path.string(), options);
}

/// The enumerated POMDP of a factored document (the flattening of the file comment); `name` is
/// used in error messages and as the model's source.
[[nodiscard]] inline sparse_pomdp flatten_pomdpx(const factored_pomdpx& doc, const std::string& name = {},
                                                 const cassandra_options& options = {}) {
  io_detail::pomdpx_reader reader(name, options);
  reader.compile(doc);
  return reader.build();
}

/// The sizes of a factored document: joint values of its state variables, split into observed
/// (fullyObs) and hidden ones, of its observation and action variables.
struct pomdpx_sizes {
  std::size_t states = 1, observed_states = 1, hidden_states = 1, observations = 1, actions = 1;
};
[[nodiscard]] inline pomdpx_sizes sizes_of(const factored_pomdpx& doc) {
  pomdpx_sizes z;
  for (const auto& v : doc.states) (v.observed ? z.observed_states : z.hidden_states) *= v.values.size();
  z.states = z.observed_states * z.hidden_states;
  for (const auto& v : doc.observations) z.observations *= v.values.size();
  for (const auto& v : doc.actions) z.actions *= v.values.size();
  return z;
}

/// The slices of the flat model that the document's observed (fullyObs) variables make: slice = the
/// joint value of the observed variables (APPL's obsValue), position within it = the joint value of
/// the hidden ones (APPL's MOMDP vector index), both with the first declared variable slowest.
[[nodiscard]] inline state_slices pomdpx_slices(const factored_pomdpx& doc) {
  const auto z = sizes_of(doc);
  std::vector<std::uint32_t> labels(z.states);
  for (std::size_t s = 0; s < z.states; ++s) {
    std::size_t rest = s, x = 0, x_scale = 1;
    for (std::size_t i = doc.states.size(); i-- > 0;) {
      const std::size_t n = doc.states[i].values.size(), v = rest % n;
      rest /= n;
      if (doc.states[i].observed) x += v * x_scale, x_scale *= n;
    }
    labels[s] = static_cast<std::uint32_t>(x);
  }
  return slices_from_labels(std::move(labels));
}

/// Writes a POMDP as POMDPX (one state, one observation and one action variable).
inline void write_pomdpx(const sparse_pomdp& m, std::ostream& out) { io_detail::write_pomdpx_impl(m.as_mdp(), &m, out); }
/// Writes the fully observable form of an MDP: its state variable has fullyObs="true" and the one
/// observation variable a single value, so APPL solves it as a MOMDP with nothing hidden.
inline void write_pomdpx(const sparse_mdp& m, std::ostream& out) { io_detail::write_pomdpx_impl(m, nullptr, out); }
inline void write_pomdpx(const sparse_pomdp& m, const std::filesystem::path& path) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_pomdpx(m, out); });
}
inline void write_pomdpx(const sparse_mdp& m, const std::filesystem::path& path) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_pomdpx(m, out); });
}

}  // namespace dtplan
