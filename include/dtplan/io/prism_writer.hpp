#pragma once
/// \file
/// PRISM's explicit files (`.tra`, `.lab`, `.srew`, `.trew`, `.sta`) and its language (`.pm`) written
/// for any `Dtmc`: numbers shortest-exact, names as PRISM identifiers that are not keywords (PRISM's
/// parser rejects a keyword even between quotes). io/prism.hpp reads them back.
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/sparse_dtmc.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace dtplan {

namespace detail::prism_text {
template <class D>
concept listed_labels = requires(const D& d) {
  { std::get<0>(*std::begin(d.labels())) } -> std::convertible_to<std::string_view>;
  { std::get<1>(*std::begin(d.labels())) } -> std::convertible_to<const state_set&>;
};
/// PRISM's reserved words (its manual's list); PRISM's lexer reads them as keywords even between
/// the quotes of a label or reward-structure name, so a written name must be none of them.
inline constexpr std::string_view keywords[] = {
    "A", "bool", "clock", "const", "ctmc", "C", "double", "dtmc", "E", "endinit", "endinvariant", "endmodule",
    "endobservables", "endrewards", "endsystem", "false", "formula", "filter", "func", "F", "global", "G", "init",
    "invariant", "I", "int", "label", "max", "mdp", "min", "module", "X", "nondeterministic", "observable",
    "observables", "of", "Pmax", "Pmin", "P", "pomdp", "popta", "probabilistic", "prob", "pta", "rate", "rewards",
    "Rmax", "Rmin", "R", "S", "stochastic", "system", "true", "U", "W"};
[[nodiscard]] inline bool is_keyword(std::string_view name) {
  for (std::string_view k : keywords)
    if (k == name) return true;
  return false;
}
/// `name` as a PRISM identifier ([A-Za-z_][A-Za-z0-9_]*, not a keyword): other characters become
/// '_', a leading digit gets a '_' before it, a keyword a '_' after it; a valid name is unchanged.
[[nodiscard]] inline std::string identifier(std::string_view name) {
  std::string out;
  for (char c : name) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out.front()))) out.insert(out.begin(), '_');
  if (is_keyword(out)) out += '_';
  return out;
}
inline void write_number(std::ostream& out, real x) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round-trip form
  out.write(buffer, ptr - buffer);
}
template <Dtmc D>
std::size_t count_transitions(const D& d) {
  std::size_t m = 0;
  for (state_index s = 0; s < d.num_states(); ++s)
    for (auto [t, p] : d.successors(s))
      if (p > 0.0) ++m;
  return m;
}
/// The header `.srew` and `.trew` share: the structure's name (as a PRISM identifier), the kind
/// ("State", "Transition"), then "n k" with k the non-zero rewards.
inline void write_reward_header(std::ostream& out, std::string_view name, const char* kind, std::size_t num_states,
                                std::span<const real> rewards) {
  out << "# Reward structure" << (name.empty() ? "" : " \"" + identifier(name) + "\"") << "\n# " << kind << " rewards\n";
  const auto k = std::count_if(rewards.begin(), rewards.end(), [](real r) { return r != 0.0; });
  out << num_states << ' ' << k << '\n';
}
}  // namespace detail::prism_text

/// `.tra` with PRISM's header: "# Transitions (DTMC)", "n m", then "i j p" (shortest round-trip decimals).
template <Dtmc D>
void write_prism_tra(std::ostream& out, const D& d) {
  out << "# Transitions (DTMC)\n" << d.num_states() << ' ' << detail::prism_text::count_transitions(d) << '\n';
  for (state_index s = 0; s < d.num_states(); ++s)
    for (auto [t, p] : d.successors(s)) {
      if (!(p > 0.0)) continue;
      out << s << ' ' << t << ' ';
      detail::prism_text::write_number(out, p);
      out << '\n';
    }
}

/// `.lab`: the labels of a chain that lists them (`labels()`), "init" first as PRISM does (the
/// support of the initial distribution when the chain has no "init" label); the other
/// names written as PRISM identifiers that are not keywords (`identifier`), as in the `.pm`, since a
/// property names them between quotes and PRISM's parser rejects a keyword there.
template <Dtmc D>
  requires detail::prism_text::listed_labels<D>
void write_prism_lab(std::ostream& out, const D& d) {
  std::vector<std::pair<std::string, const state_set*>> ordered;
  for (const auto& entry : d.labels())
    if (std::get<0>(entry) == "init") ordered.insert(ordered.begin(), {std::string(std::get<0>(entry)), &std::get<1>(entry)});
    else ordered.emplace_back(std::string(std::get<0>(entry)), &std::get<1>(entry));
  // PRISM takes the initial states from "init" (an imported .lab without it: "no initial states").
  state_set initial;
  if (ordered.empty() || ordered.front().first != "init") {
    initial = state_set(d.num_states());
    for (auto [s, p] : d.initial_distribution())
      if (p > 0.0) initial.insert(s);
    ordered.insert(ordered.begin(), {"init", &initial});
  }
  out << "# Labels\n";
  for (std::size_t i = 0; i < ordered.size(); ++i) {
    const std::string& name = ordered[i].first;
    out << (i ? " " : "") << i << "=\""
        << (name == "init" || name == "deadlock" ? name : detail::prism_text::identifier(name)) << '"';
  }
  out << '\n';
  for (state_index s = 0; s < d.num_states(); ++s) {
    bool any = false;
    for (std::size_t i = 0; i < ordered.size(); ++i)
      if (ordered[i].second->contains(s)) {
        out << (any ? " " : "") << (any ? "" : std::to_string(s) + ": ") << i;
        any = true;
      }
    if (any) out << '\n';
  }
}

/// `.srew`: header with the structure's name (as a PRISM identifier), "n k", then the non-zero "i r".
inline void write_prism_srew(std::ostream& out, std::span<const real> rewards, std::string_view name = "") {
  detail::prism_text::write_reward_header(out, name, "State", rewards.size(), rewards);
  for (std::size_t s = 0; s < rewards.size(); ++s)
    if (rewards[s] != 0.0) {
      out << s << ' ';
      detail::prism_text::write_number(out, rewards[s]);
      out << '\n';
    }
}

/// `.trew` for a chain in CSR: rewards aligned with its non-zeros.
inline void write_prism_trew(std::ostream& out, const sparse_dtmc& d, std::span<const real> rewards,
                             std::string_view name = "") {
  if (rewards.size() != d.num_transitions())
    throw error({.message = "transition rewards do not fit the chain", .expected = std::to_string(d.num_transitions()),
                 .found = std::to_string(rewards.size())});
  detail::prism_text::write_reward_header(out, name, "Transition", d.num_states(), rewards);
  for (state_index s = 0; s < d.num_states(); ++s)
    for (std::size_t e = d.row_offsets()[s]; e < d.row_offsets()[s + 1]; ++e)
      if (rewards[e] != 0.0) {
        out << s << ' ' << d.columns()[e] << ' ';
        detail::prism_text::write_number(out, rewards[e]);
        out << '\n';
      }
}

/// `.sta` from variable names and valuations (|S| × |variables|).
inline void write_prism_sta(std::ostream& out, std::span<const std::string> variables, std::span<const std::int64_t> valuations) {
  const std::size_t k = variables.size();
  if (k == 0 || valuations.size() % k != 0) throw error("write_prism_sta: the valuations do not fit the variables");
  out << "# States\n(";
  for (std::size_t v = 0; v < k; ++v) out << (v ? "," : "") << variables[v];
  out << ")\n";
  for (std::size_t s = 0; s < valuations.size() / k; ++s) {
    out << s << ":(";
    for (std::size_t v = 0; v < k; ++v) out << (v ? "," : "") << valuations[s * k + v];
    out << ")\n";
  }
}

/// The PRISM language: `dtmc`, one module with a variable `s` over the states and one
/// command per state (`[] s=i -> p1:(s'=j1) + ...;`), the labels as `s=i|...` formulas,
/// the initial state (or `init ... endinit` for a distribution over several), and the
/// state rewards of the chain as `rewards "name" ... endrewards`. The module, label and reward
/// names are written as PRISM identifiers that are not keywords (`identifier`: "rewards" becomes
/// "rewards_"), since PRISM's parser rejects a keyword even between quotes.
/// \param state_rewards optional; \param rewards_name the structure's name
template <Dtmc D>
void write_prism_pm(std::ostream& out, const D& d, std::string_view module_name = "dtplan_chain",
                    std::span<const real> state_rewards = {}, std::string_view rewards_name = "reward") {
  const std::size_t n = d.num_states();
  out << "// Written by dtplan: a DTMC as explicit transitions.\ndtmc\n\nmodule "
      << detail::prism_text::identifier(module_name) << "\n";
  std::vector<state_index> initial;
  for (auto [s, p] : d.initial_distribution())
    if (p > 0.0) initial.push_back(s);
  const bool one_initial = initial.size() == 1;
  out << "  s : [0.." << (n - 1) << "]" << (one_initial ? " init " + std::to_string(initial.front()) : "") << ";\n";
  for (state_index s = 0; s < n; ++s) {
    out << "  [] s=" << s << " -> ";
    bool first = true;
    for (auto [t, p] : d.successors(s)) {
      if (!(p > 0.0)) continue;
      if (!first) out << " + ";
      detail::prism_text::write_number(out, p);
      out << ":(s'=" << t << ")";
      first = false;
    }
    out << ";\n";
  }
  out << "endmodule\n";
  if (!one_initial) {
    out << "\ninit\n  ";
    for (std::size_t i = 0; i < initial.size(); ++i) out << (i ? "|" : "") << "s=" << initial[i];
    out << "\nendinit\n";
  }
  if constexpr (detail::prism_text::listed_labels<D>) {
    out << '\n';
    for (const auto& entry : d.labels()) {
      const std::string_view name = std::get<0>(entry);
      if (name == "init" || name == "deadlock") continue;  // PRISM defines these itself
      const state_set& set = std::get<1>(entry);
      out << "label \"" << detail::prism_text::identifier(name) << "\" = ";
      if (set.none()) out << "false";
      bool first = true;
      set.for_each([&](std::size_t s) {
        out << (first ? "" : "|") << "s=" << s;
        first = false;
      });
      out << ";\n";
    }
  }
  if (!state_rewards.empty()) {
    out << "\nrewards \"" << detail::prism_text::identifier(rewards_name) << "\"\n";
    for (std::size_t s = 0; s < state_rewards.size(); ++s)
      if (state_rewards[s] != 0.0) {
        out << "  s=" << s << " : ";
        detail::prism_text::write_number(out, state_rewards[s]);
        out << ";\n";
      }
    out << "endrewards\n";
  }
}


}  // namespace dtplan
