#pragma once
/// \file
/// Internal: the second step of reading POMDPX, a `factored_pomdpx` document checked for what it means
/// (names, values, table shapes, probabilities) into a `pomdpx_compiled`, still factored.
///
/// A table over (parents..., [variable]) is expanded from its entries in order, later entries
/// overriding earlier ones: `*` covers every value with one number, `-` every value with the numbers
/// in row-major order. Transition and observation tables differ only in which variables they
/// condition and on what, so one reader (`compile_cpts`) takes both, told apart by a `cpt_section`.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/pomdpx_diagnostics.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/factored_pomdpx.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dtplan::io_detail {

/// A POMDPX document checked for what it means: its variables with their values indexed, and its
/// tables over them, still factored (`flatten_compiled` enumerates them).
struct pomdpx_compiled {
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
    std::uint32_t id;  // into states (prev/curr), actions, observations
  };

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
    /// The index of a table cell for a joint (s, a, s′) assignment; the variable's own value is added by the caller.
    std::size_t offset(std::size_t parents, const std::vector<std::uint32_t>& s, const std::vector<std::uint32_t>& a,
                       const std::vector<std::uint32_t>& s2) const {
      std::size_t cell = 0;
      for (std::size_t i = 0; i < parents; ++i) {
        const auto& d = dims[i];
        const std::uint32_t v = d.kind == role::action ? a[d.id] : d.kind == role::prev ? s[d.id] : s2[d.id];
        cell = cell * sizes[i] + v;
      }
      return cell;
    }
    /// A conditional table's distribution of its variable given the parents' values in (s, a, s′).
    [[nodiscard]] const std::vector<weighted_index>& row_given(const std::vector<std::uint32_t>& s,
                                                               const std::vector<std::uint32_t>& a,
                                                               const std::vector<std::uint32_t>& s2) const {
      return rows[offset(dims.size() - 1, s, a, s2)];
    }
  };

  real discount = 1.0;
  std::vector<variable> states, actions, observations;
  std::vector<std::string> curr_names;
  std::uint32_t num_states = 0, num_actions = 0, num_observations = 1;
  std::vector<std::vector<weighted_index>> initial;  ///< per state variable
  std::vector<table> transitions;                    ///< per state variable
  std::vector<table> observation_tables;             ///< per observation variable
  std::vector<table> rewards;

  [[nodiscard]] const variable& var_of(var_ref r) const {
    switch (r.kind) {
      case role::action: return actions[r.id];
      case role::observation: return observations[r.id];
      default: return states[r.id];
    }
  }
};

class pomdpx_compiler {
 public:
  using role = pomdpx_compiled::role;
  using variable = pomdpx_compiled::variable;
  using var_ref = pomdpx_compiled::var_ref;
  using table = pomdpx_compiled::table;

  pomdpx_compiler(pomdpx_diagnostics& d, pomdpx_compiled& m) : d_(d), m_(m) {}

  /// Checks what the document means and keeps its tables, without enumerating the joint state space.
  void compile(const factored_pomdpx& d) {
    m_.discount = d.discount;
    if (!(m_.discount > 0.0 && m_.discount <= 1.0))
      fail("<Discount>", "invalid discount", "a value in (0, 1]", format_real(m_.discount));
    declare_variables(d);
    compile_initial(d.initial);
    compile_cpts(d.transitions, {.section = "<StateTransitionFunction>",
                                 .variable = role::curr,
                                 .not_variable = "not a current-state variable",
                                 .expected_variable = "a transition <CondProb> of a vnameCurr variable",
                                 .parent = role::prev,
                                 .expected_parents = "actions and previous-state variables (vnamePrev)",
                                 .parents_hint = "dtplan does not read transitions that depend on other current-state variables",
                                 .twice = "two transition tables for '",
                                 .missing = "no transition for state variable '",
                                 .names = m_.curr_names,
                                 .into = m_.transitions});
    std::vector<std::string> observation_names;
    for (const auto& v : m_.observations) observation_names.push_back(v.name);
    compile_cpts(d.observation_tables, {.section = "<ObsFunction>",
                                        .variable = role::observation,
                                        .not_variable = "not an observation variable",
                                        .expected_variable = "an <ObsFunction> <CondProb> of an <ObsVar>",
                                        .parent = role::curr,
                                        .expected_parents = "actions and current-state variables (vnameCurr)",
                                        .parents_hint = "",
                                        .twice = "two tables for '",
                                        .missing = "no table for observation variable '",
                                        .names = observation_names,
                                        .into = m_.observation_tables});
    compile_rewards(d.rewards);
  }

 private:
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
      const auto id = static_cast<std::uint32_t>(m_.states.size());
      add_name(sv.prev(), {role::prev, id}, where);
      add_name(sv.curr(), {role::curr, id}, where);
      m_.curr_names.push_back(sv.curr());
      m_.states.push_back(std::move(v));
    }
    for (const auto& [list, key, kind] : {std::tuple{&d.observations, "ObsVar", role::observation},
                                          std::tuple{&d.actions, "ActionVar", role::action}}) {
      auto& into = kind == role::observation ? m_.observations : m_.actions;
      for (const auto& dv : *list) {
        const std::string where = std::string("<") + key + " vname=\"" + dv.name + "\">";
        variable v = declare_values(dv, where);
        v.name = dv.name;
        add_name(v.name, {kind, static_cast<std::uint32_t>(into.size())}, where);
        into.push_back(std::move(v));
      }
    }
    for (const auto& r : d.reward_variables) add_name(r, {role::reward, 0}, "<RewardVar>");
    if (m_.states.empty()) fail("<Variable>", "no <StateVar>", "at least one state variable");
    if (m_.actions.empty()) fail("<Variable>", "no <ActionVar>", "an action variable");
    m_.num_states = joint_size(m_.states, "state");
    m_.num_actions = joint_size(m_.actions, "action");
    std::size_t obs = 1;
    for (const auto& v : m_.observations) obs *= v.values.size(), check_size(obs, "observation");
    for (const auto& v : m_.states)
      if (v.fully_observed) obs *= v.values.size(), check_size(obs, "observation");
    m_.num_observations = static_cast<std::uint32_t>(obs);
    check_size(std::size_t{m_.num_states} * m_.num_actions, "state-action pair");
  }
  void check_size(std::size_t n, const char* what) const {
    if (n > d_.options.max_entries)
      fail("<Variable>", std::string("too many joint ") + what + "s for the reader's limit",
           "at most " + std::to_string(d_.options.max_entries) + " (cassandra_options::max_entries)", std::to_string(n));
  }
  std::uint32_t joint_size(const std::vector<variable>& vars, const char* what) const {
    std::size_t n = 1;
    for (const auto& v : vars) n *= v.values.size(), check_size(n, what);
    return static_cast<std::uint32_t>(n);
  }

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
      out.sizes.push_back(static_cast<std::uint32_t>(m_.var_of(out.dims[i]).values.size()));
      if (conditional && i + 1 == out.dims.size()) break;
      slices *= out.sizes.back();
      if (slices > d_.options.max_entries / 8)
        fail(at, "table too large for the reader's limit",
             "at most " + std::to_string(d_.options.max_entries / 8) + " joint parent values (cassandra_options::max_entries / 8)");
    }
    d_.charge(slices, at);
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
      const auto& v = m_.var_of(tbl.dims[i]);
      const auto it = v.index.find(tokens[i]);
      if (it == v.index.end())
        fail(where, "unknown value '" + tokens[i] + "' of variable '" + tbl.dim_names[i] + "'",
             "one of its values, '*' or '-'");
      fixed[i] = it->second;
    }
    d_.charge(expanded, where);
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

  /// Checks that every slice over the last dimension sums to one (renormalising within tolerance).
  void check_conditional(table& t) {
    const std::size_t slices = t.rows.size();
    std::size_t renormalised = 0;
    for (std::size_t r = 0; r < slices; ++r) {
      real sum = 0.0;
      for (const auto& e : t.rows[r]) sum += e.probability;
      if (!(std::abs(sum - 1.0) <= d_.options.tolerance)) {
        // Name the parent values of the slice.
        std::string given;
        std::size_t rest = r;
        std::vector<std::string> parts(t.dims.size() - 1);
        for (std::size_t i = t.dims.size() - 1; i-- > 0;) {
          parts[i] = t.dim_names[i] + "=" + m_.var_of(t.dims[i]).values[rest % t.sizes[i]];
          rest /= t.sizes[i];
        }
        for (const auto& p : parts) given += (given.empty() ? "" : ", ") + p;
        fail(t.where, "probabilities of '" + t.dim_names.back() + "'" + (given.empty() ? "" : " given " + given) +
                          " do not sum to one",
             "a sum of 1 within " + format_real(d_.options.tolerance), "sum " + format_real(sum),
             sum == 0.0 ? "no entry covers these parent values" : "");
      }
      if (std::abs(sum - 1.0) > 1e-12 && d_.options.renormalise) {
        for (auto& e : t.rows[r]) e.probability /= sum;
        ++renormalised;
      }
    }
    if (renormalised != 0)
      warn(t.where + ": renormalised " + std::to_string(renormalised) + " distributions within the tolerance");
  }

  void compile_initial(const std::vector<pomdpx_table>& tables) {
    m_.initial.assign(m_.states.size(), {});
    for (const auto& t : tables) {
      table tbl = compile_table(t, "<InitialStateBelief> <CondProb>", true);
      if (tbl.dims.size() != 1)
        fail(tbl.where, "the initial belief of '" + tbl.dim_names.back() + "' has parents", "<Parent>null</Parent>");
      if (var_.kind != role::prev && var_.kind != role::curr)
        fail(tbl.where, "not a state variable", "an initial belief of a state variable");
      check_conditional(tbl);
      if (!m_.initial[var_.id].empty()) fail(tbl.where, "two initial beliefs for '" + tbl.dim_names.back() + "'", "one");
      m_.initial[var_.id] = std::move(tbl.rows[0]);
    }
    for (std::size_t i = 0; i < m_.states.size(); ++i)
      if (m_.initial[i].empty())
        fail("<InitialStateBelief>", "no initial belief for state variable '" + m_.states[i].name + "'",
             "a <CondProb> with <Var>" + m_.states[i].name + "</Var>");
  }

  /// What separates the transition tables from the observation tables: what they condition, on what,
  /// and how their errors say so.
  struct cpt_section {
    const char* section;                 ///< the element that holds the tables
    role variable;                       ///< of the conditioned variable
    const char* not_variable;
    const char* expected_variable;
    role parent;                         ///< the state variables parents may be, besides actions
    const char* expected_parents;
    const char* parents_hint;
    const char* twice;                   ///< "... for '" then the variable
    const char* missing;                 ///< "... '" then the variable
    const std::vector<std::string>& names;  ///< of the conditioned variables, by id
    std::vector<table>& into;            ///< by id
  };

  /// One conditional table per variable of `c.names`, each conditioned on actions and `c.parent` variables.
  void compile_cpts(const std::vector<pomdpx_table>& tables, const cpt_section& c) {
    c.into.resize(c.names.size());
    std::vector<bool> seen(c.names.size(), false);
    for (const auto& t : tables) {
      table tbl = compile_table(t, std::string(c.section) + " <CondProb>", true);
      if (var_.kind != c.variable) fail(tbl.where, c.not_variable, c.expected_variable);
      for (std::size_t i = 0; i + 1 < tbl.dims.size(); ++i)
        if (tbl.dims[i].kind != role::action && tbl.dims[i].kind != c.parent)
          fail(tbl.where, "parent '" + tbl.dim_names[i] + "'", c.expected_parents, "", c.parents_hint);
      if (seen[var_.id]) fail(tbl.where, c.twice + tbl.dim_names.back() + "'", "one");
      seen[var_.id] = true;
      check_conditional(tbl);
      c.into[var_.id] = std::move(tbl);
    }
    for (std::size_t i = 0; i < c.names.size(); ++i)
      if (!seen[i])
        fail(c.section, c.missing + c.names[i] + "'", "a <CondProb> with <Var>" + c.names[i] + "</Var>");
  }

  void compile_rewards(const std::vector<pomdpx_table>& tables) {
    for (const auto& t : tables) {
      table tbl = compile_table(t, "<RewardFunction> <Func>", false);
      for (std::size_t i = 0; i < tbl.dims.size(); ++i)
        if (tbl.dims[i].kind == role::observation)
          fail(tbl.where, "parent '" + tbl.dim_names[i] + "'", "actions and state variables",
               "", "dtplan does not read rewards that depend on observations from POMDPX");
      m_.rewards.push_back(std::move(tbl));
    }
  }

  [[noreturn]] void fail(const std::string& element, std::string message, std::string expected = {},
                         std::string found = {}, std::string hint = {}) const {
    d_.fail(element, std::move(message), std::move(expected), std::move(found), std::move(hint));
  }
  void warn(std::string text) const { d_.warn(std::move(text)); }

  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  pomdpx_diagnostics& d_;
  pomdpx_compiled& m_;
  std::unordered_map<std::string, var_ref> names_;
  var_ref var_{role::reward, 0};  ///< the variable of the table `compile_table` read last
};

}  // namespace dtplan::io_detail
