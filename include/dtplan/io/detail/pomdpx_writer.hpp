#pragma once
/// \file
/// Internal: an explicit model written as POMDPX, one state, one observation and one action variable
/// with single-entry tables of the non-zeros (values shortest-exact); names are kept where POMDPX
/// and SARSOP's tokeniser can hold them verbatim, else the values are numbered.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace dtplan::io_detail {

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

}  // namespace dtplan::io_detail
