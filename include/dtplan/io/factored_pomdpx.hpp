#pragma once
/// \file
/// `factored_pomdpx`: a POMDPX document kept factored (state variables, conditional tables per
/// variable, reward functions over the variables they depend on), and `write_pomdpx` for it.
///
/// The document is what a composer (e.g. `problems/catch_factored.hpp`) fills; this header only
/// writes it, in the grammar `pomdpx.hpp` reads and APPL/SARSOP load:
/// - a state variable `name` becomes `<StateVar vnamePrev="name_0" vnameCurr="name_1"
///   fullyObs="true|false">` with its values in a `<ValueEnum>`;
/// - a table's entries are written in order, and a later entry overrides the cells an earlier one set
///   (both readers do so), so a composer writes a default first and its exceptions after;
/// - an entry's `instance` holds one token per parent and, for a conditional table, one for the
///   variable itself: a value name, `*` (every value, the same number) or `-` (every value, the
///   numbers in row-major order over the `-` positions); `values` holds one number per covered
///   `-` cell, or one number for all;
/// - every reward function gets its own `<RewardVar>` (APPL wants one function per reward variable);
///   the reward of a step is their sum, a function of current-state variables taken in
///   expectation over the transition.
/// Numbers are written shortest-exact (they read back to the same double).
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail_text.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>
#include <unordered_set>
#include <vector>

namespace dtplan {

/// A state, observation or action variable of a factored POMDPX.
struct pomdpx_variable {
  std::string name;                 ///< state variables: the prefix of name_0 / name_1
  std::vector<std::string> values;  ///< value names (letters, digits, '_', '-', '.'; a letter or '_' first)
  bool observed = false;            ///< state variables only: fullyObs="true"
  bool numbered = false;            ///< declared by <NumValues> (values s0 s1 …, o0 …, a0 …), written back so
  std::string prev_name{}, curr_name{};  ///< state variables: vnamePrev / vnameCurr when not name_0 / name_1
                                        ///< (default-initialised: brace lists may leave them out)

  [[nodiscard]] std::string prev() const { return prev_name.empty() ? name + "_0" : prev_name; }
  [[nodiscard]] std::string curr() const { return curr_name.empty() ? name + "_1" : curr_name; }
};

/// One `<Entry>`: an instance and its numbers.
struct pomdpx_entry {
  std::vector<std::string> instance;
  std::vector<real> values;
  std::string keyword{};  ///< "uniform" or "identity" in place of the numbers (conditional tables)
};

/// A `<CondProb>` (of a state or observation variable) or a `<Func>` (a reward).
struct pomdpx_table {
  std::string variable;              ///< for a CondProb the variable's name as written (e.g. "hand_1")
  std::vector<std::string> parents;  ///< names as written (e.g. "action", "hand_0"); empty for null
  std::vector<pomdpx_entry> entries;
};

/// A factored POMDPX document: the factored model as a file states it. `read_factored_pomdpx`
/// (io/pomdpx.hpp) reads one without enumerating the joint space, `flatten_pomdpx` enumerates it
/// for a flat solver, and `write_pomdpx` writes it back entry for entry.
struct factored_pomdpx {
  std::string description;
  real discount = 0.95;
  std::vector<pomdpx_variable> states, observations;
  std::vector<pomdpx_variable> actions;  ///< one or more; the joint action is their mixed-radix value
  /// The declared <RewardVar>s; empty: one per reward table, named by its variable.
  std::vector<std::string> reward_variables;
  std::vector<pomdpx_table> initial, transitions, observation_tables, rewards;
};

namespace io_detail {

inline bool pomdpx_word(const std::string& w) {
  if (w.empty() || !((w[0] >= 'a' && w[0] <= 'z') || (w[0] >= 'A' && w[0] <= 'Z') || w[0] == '_')) return false;
  for (char c : w)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.'))
      return false;
  return true;
}

inline void check_factored_pomdpx(const factored_pomdpx& d) {
  std::unordered_set<std::string> names;
  const auto declare = [&](const std::string& n, const std::string& what) {
    if (!pomdpx_word(n))
      throw error({.message = "invalid POMDPX " + what + " name", .expected = "letters, digits, '_', '-', '.'",
                   .found = "'" + n + "'"});
    if (!names.insert(n).second)
      throw error({.message = "POMDPX variable name used twice", .expected = "distinct names", .found = "'" + n + "'"});
  };
  const auto values = [](const pomdpx_variable& v) {
    if (v.values.empty())
      throw error({.message = "POMDPX variable without values", .expected = "at least one value", .found = v.name});
    for (const auto& w : v.values)
      if (!pomdpx_word(w))
        throw error({.message = "invalid POMDPX value name of '" + v.name + "'",
                     .expected = "letters, digits, '_', '-', '.'", .found = "'" + w + "'"});
  };
  for (const auto& v : d.states) declare(v.prev(), "state variable"), declare(v.curr(), "state variable"), values(v);
  for (const auto& v : d.observations) declare(v.name, "observation variable"), values(v);
  for (const auto& v : d.actions) declare(v.name, "action variable"), values(v);
  if (d.states.empty()) throw error({.message = "a POMDPX document without state variables", .expected = "at least one"});
  if (d.actions.empty()) throw error({.message = "a POMDPX document without an action variable", .expected = "at least one"});
  if (d.observations.empty())
    throw error({.message = "a POMDPX document without observation variables",
                 .expected = "at least one (a single-valued one when every state variable is observed)",
                 .hint = "APPL reads no file without an <ObsVar>"});
  if (!(d.discount > 0.0 && d.discount < 1.0 + 1e-15))
    throw error({.message = "invalid discount", .expected = "a value in (0, 1]", .found = format_real(d.discount)});
}

/// Text as XML character data.
inline std::string xml_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

inline void write_values(std::ostream& out, const pomdpx_variable& v) {
  if (v.numbered) {
    out << "<NumValues>" << v.values.size() << "</NumValues>";
    return;
  }
  out << "<ValueEnum>";
  for (std::size_t i = 0; i < v.values.size(); ++i) out << (i ? " " : "") << v.values[i];
  out << "</ValueEnum>";
}

inline void write_table(std::ostream& out, const pomdpx_table& t, bool conditional) {
  out << (conditional ? "<CondProb>" : "<Func>") << "<Var>" << t.variable << "</Var><Parent>";
  if (t.parents.empty()) out << "null";
  for (std::size_t i = 0; i < t.parents.size(); ++i) out << (i ? " " : "") << t.parents[i];
  out << "</Parent>\n<Parameter type=\"TBL\">\n";
  const char* tag = conditional ? "ProbTable" : "ValueTable";
  for (const auto& e : t.entries) {
    out << "<Entry><Instance>";
    for (std::size_t i = 0; i < e.instance.size(); ++i) out << (i ? " " : "") << e.instance[i];
    out << "</Instance><" << tag << '>' << e.keyword;
    for (std::size_t i = 0; i < e.values.size(); ++i) out << (i ? " " : "") << format_real(e.values[i]);
    out << "</" << tag << "></Entry>\n";
  }
  out << "</Parameter>" << (conditional ? "</CondProb>\n" : "</Func>\n");
}

}  // namespace io_detail

/// Writes a factored POMDPX document. Throws `error` for invalid names or a document without
/// state or observation variables; the tables are written as given (their consistency is the
/// composer's, and a reader checks it).
inline void write_pomdpx(const factored_pomdpx& d, std::ostream& out) {
  io_detail::check_factored_pomdpx(d);
  out << "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n"
      << "<pomdpx version=\"1.0\" id=\"dtplan\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"pomdpx.xsd\">\n"
      << "<Description>" << io_detail::xml_text(d.description.empty() ? "written by dtplan" : d.description)
      << "</Description>\n"
      << "<Discount>" << io_detail::format_real(d.discount) << "</Discount>\n<Variable>\n";
  for (const auto& v : d.states) {
    out << "<StateVar vnamePrev=\"" << v.prev() << "\" vnameCurr=\"" << v.curr() << "\" fullyObs=\""
        << (v.observed ? "true" : "false") << "\">";
    io_detail::write_values(out, v);
    out << "</StateVar>\n";
  }
  for (const auto& v : d.observations) {
    out << "<ObsVar vname=\"" << v.name << "\">";
    io_detail::write_values(out, v);
    out << "</ObsVar>\n";
  }
  for (const auto& v : d.actions) {
    out << "<ActionVar vname=\"" << v.name << "\">";
    io_detail::write_values(out, v);
    out << "</ActionVar>\n";
  }
  std::vector<std::string> reward_variables = d.reward_variables;
  if (reward_variables.empty())
    for (const auto& t : d.rewards)
      if (std::find(reward_variables.begin(), reward_variables.end(), t.variable) == reward_variables.end())
        reward_variables.push_back(t.variable);
  for (const auto& r : reward_variables) out << "<RewardVar vname=\"" << r << "\"/>\n";
  out << "</Variable>\n<InitialStateBelief>\n";
  for (const auto& t : d.initial) io_detail::write_table(out, t, true);
  out << "</InitialStateBelief>\n<StateTransitionFunction>\n";
  for (const auto& t : d.transitions) io_detail::write_table(out, t, true);
  out << "</StateTransitionFunction>\n<ObsFunction>\n";
  for (const auto& t : d.observation_tables) io_detail::write_table(out, t, true);
  out << "</ObsFunction>\n<RewardFunction>\n";
  for (const auto& t : d.rewards) io_detail::write_table(out, t, false);
  out << "</RewardFunction>\n</pomdpx>\n";
  if (!out) throw error("error while writing a POMDPX file");
}

/// Writes a factored POMDPX document to a file (atomically: a temporary file renamed into place).
inline void write_pomdpx(const factored_pomdpx& d, const std::filesystem::path& path) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_pomdpx(d, out); });
}

}  // namespace dtplan
