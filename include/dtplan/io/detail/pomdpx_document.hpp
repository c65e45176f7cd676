#pragma once
/// \file
/// Internal: the first step of reading POMDPX, XML to a `factored_pomdpx` document. Only the syntax is
/// checked here (elements, attributes, numbers); what the names and numbers mean is `pomdpx_compiler`'s,
/// so a document built in code goes through the same checks as one read from a file.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/pomdpx_diagnostics.hpp>
#include <dtplan/io/detail/xml.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/factored_pomdpx.hpp>

#include <boost/property_tree/ptree.hpp>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan::io_detail {

class pomdpx_document_reader {
 public:
  using ptree = boost::property_tree::ptree;

  explicit pomdpx_document_reader(pomdpx_diagnostics& d) : d_(d) {}

  /// The XML text as a document: elements, names, instances and numbers as written.
  factored_pomdpx read(std::string_view text) {
    const ptree doc = read_xml_tree(text, d_.file, "POMDPX is XML; check that every element is closed");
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

 private:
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
      if (!(count >= 1 && count <= static_cast<real>(d_.options.max_entries)) || count != std::floor(count))
        fail(where + " <NumValues>", "invalid number of values",
             "a whole number from 1 to " + std::to_string(d_.options.max_entries), trimmed(*n));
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

  [[noreturn]] void fail(const std::string& element, std::string message, std::string expected = {},
                         std::string found = {}, std::string hint = {}) const {
    d_.fail(element, std::move(message), std::move(expected), std::move(found), std::move(hint));
  }

  void warn(std::string text) const { d_.warn(std::move(text)); }

  pomdpx_diagnostics& d_;
};

}  // namespace dtplan::io_detail
