#pragma once
/// \file
/// PRISM's explicit model files (`.tra`, `.lab`, `.sta`, `.srew`, `.trew`) for DTMCs, read
/// and written, and the PRISM language (`.pm`) written: one module whose commands are the
/// explicit transitions, with the labels and reward structures.
///
/// Reading follows what PRISM 4.x writes and reads (facts/prism.md): `#` header lines
/// are skipped (the reward structure's name is taken from `# Reward structure "name"`
/// or `# Reward structure: "name"`); `.tra` lines are `i j p` or `i j p action`, rows in any
/// order, duplicate (i, j) pairs (two actions to one state) summed; states are 0-based.
/// The initial distribution is uniform over the states labelled "init", or state 0.
/// Files ending in `.gz` are read through `gzip -dc` (and `x.tra` is taken as `x.tra.gz`
/// when only the latter exists), so no compression library is needed.
///
/// Every error names the file, line and column: a row whose probabilities do not sum
/// to one within the tolerance, a state out of range, a transition count that does not
/// match the header, a transition reward on a pair that is not a transition.
///
/// This header holds the readers; the types are in io/prism_model.hpp, the writers in
/// io/prism_writer.hpp (included here), the `.tra` parser and the line reader under io/detail/.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/prism_text.hpp>
#include <dtplan/io/detail/prism_tra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/prism_model.hpp>
#include <dtplan/io/prism_writer.hpp>
#include <dtplan/model/sparse_dtmc.hpp>

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace dtplan {

/// The transitions of a `.tra` text (start: state 0); labels and rewards come separately. `source` names it in errors.
/// \param actions receives one action label per non-zero when the file has any (else it is left empty); may be null.
[[nodiscard]] inline sparse_dtmc parse_prism_tra(std::string_view text, const std::string& source,
                                                 const prism_read_options& options = {},
                                                 std::vector<std::string>* actions = nullptr) {
  detail::prism_text::tra_arrays a = detail::prism_text::parse_tra(text, source, options, actions);
  return sparse_dtmc(a.num_states, std::move(a.offsets), std::move(a.columns), std::move(a.values),
                     sparse_distribution::point(0));
}

/// Labels of a `.lab` text for a chain of `num_states` states, in declaration order.
[[nodiscard]] inline std::vector<std::pair<std::string, state_set>> parse_prism_lab(std::string_view text,
                                                                                   const std::string& source,
                                                                                   std::size_t num_states) {
  detail::prism_text::line_reader in(text, source);
  std::vector<std::pair<std::string, state_set>> labels;
  if (!in.next_line()) return labels;
  std::vector<std::size_t> slot;  // label index → position in `labels`
  while (!in.at_end_of_line()) {
    const std::size_t col = in.column();
    const auto index = in.integer<std::size_t>("a label index", "=");
    in.expect('=', "'=' between the label index and its name");
    if (!in.consume('"')) in.fail("expected the label name in double quotes", "'\"'");
    const std::string name(in.field("\""));
    if (!in.consume('"')) in.fail("the label name's quote is not closed", "'\"'");
    if (index != slot.size())
      in.fail_at(col, "label indices must count up from 0", std::to_string(slot.size()), std::to_string(index));
    slot.push_back(labels.size());
    labels.emplace_back(name, state_set(num_states));
  }
  while (in.next_line()) {
    const std::size_t col = in.column();
    const auto s = in.integer<std::size_t>("a state", ":");
    if (s >= num_states) in.fail_at(col, "state out of range", "a state below " + std::to_string(num_states), std::to_string(s));
    in.expect(':', "':' after the state");
    while (!in.at_end_of_line()) {
      const std::size_t lc = in.column();
      const auto l = in.integer<std::size_t>("a label index");
      if (l >= slot.size())
        in.fail_at(lc, "undeclared label index", "an index below " + std::to_string(slot.size()), std::to_string(l));
      labels[slot[l]].second.insert(s);
    }
  }
  return labels;
}

/// State rewards of a `.srew` text: one value per state.
[[nodiscard]] inline std::vector<real> parse_prism_srew(std::string_view text, const std::string& source,
                                                        std::size_t num_states) {
  detail::prism_text::line_reader in(text, source);
  std::vector<real> r(num_states, 0.0);
  detail::prism_text::read_reward_entries(in, "state", num_states, r, [&](detail::prism_text::line_reader& line) {
    const std::size_t col = line.column();
    const auto s = line.integer<std::size_t>("a state");
    if (s >= num_states) line.fail_at(col, "state out of range", "a state below " + std::to_string(num_states), std::to_string(s));
    return s;
  });
  return r;
}

/// Transition rewards of a `.trew` text, aligned with the CSR non-zeros of `dtmc`.
[[nodiscard]] inline std::vector<real> parse_prism_trew(std::string_view text, const std::string& source,
                                                        const sparse_dtmc& dtmc) {
  detail::prism_text::line_reader in(text, source);
  std::vector<real> r(dtmc.num_transitions(), 0.0);
  const std::size_t n = dtmc.num_states();
  detail::prism_text::read_reward_entries(in, "transition", n, r, [&](detail::prism_text::line_reader& line) {
    const std::size_t col = line.column();
    const auto s = line.integer<std::size_t>("a source state");
    const auto t = line.integer<std::size_t>("a target state");
    if (s >= n || t >= n) line.fail_at(col, "state out of range", "states below " + std::to_string(n));
    const std::size_t e = detail::prism_text::find_transition(dtmc, static_cast<state_index>(s), static_cast<state_index>(t));
    if (e == std::string_view::npos)
      line.fail_at(col, "a reward on a pair that is not a transition", "a transition of the .tra file",
                   std::to_string(s) + " -> " + std::to_string(t));
    return e;
  });
  return r;
}

/// `.sta`: variable names and one valuation per state (booleans as 0/1).
inline void parse_prism_sta(std::string_view text, const std::string& source, std::size_t num_states,
                            std::vector<std::string>& variables, std::vector<std::int64_t>& valuations) {
  detail::prism_text::line_reader in(text, source);
  variables.clear();
  if (!in.next_line()) throw error({.message = "empty state file", .where = source_location{source}, .expected = "a line \"(v1,...,vn)\""});
  in.expect('(', "'(' before the variable names");
  while (!in.consume(')')) {
    const std::string_view v = in.field(",)");
    if (v.empty()) in.fail("expected a variable name");
    variables.emplace_back(v);
    in.consume(',');
  }
  const std::size_t k = variables.size();
  valuations.assign(num_states * k, 0);
  std::vector<bool> seen(num_states, false);
  while (in.next_line()) {
    const std::size_t col = in.column();
    const auto s = in.integer<std::size_t>("a state", ":");
    if (s >= num_states) in.fail_at(col, "state out of range", "a state below " + std::to_string(num_states), std::to_string(s));
    in.expect(':', "':' after the state");
    in.expect('(', "'(' before the values");
    for (std::size_t v = 0; v < k; ++v) {
      const std::size_t vc = in.column();
      const std::string_view f = in.field(",)");
      std::int64_t value = 0;
      if (f == "true") value = 1;
      else if (f == "false") value = 0;
      else {
        const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
        if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
          in.fail_at(vc, "expected the value of " + variables[v], "an integer or a Boolean", "\"" + std::string(f) + "\"");
      }
      valuations[s * k + v] = value;
      if (v + 1 < k) in.expect(',', "',' between values");
    }
    in.expect(')', "')' after " + std::to_string(k) + " values");
    seen[s] = true;
  }
}

/// Reads a DTMC from PRISM's explicit files. Labels set the initial distribution
/// (uniform over "init", or state 0 without one); each reward structure pairs the i-th
/// `.srew` with the i-th `.trew` (names from their headers; numbered when unnamed).
[[nodiscard]] inline prism_model read_prism(const prism_files& files, const prism_read_options& options = {}) {
  prism_model out;
  detail::prism_text::tra_arrays a;
  {
    const std::string tra_text = io_detail::read_whole_file(files.tra);
    a = detail::prism_text::parse_tra(tra_text, files.tra.string(), options, &out.actions);
  }
  const state_index n = a.num_states;
  std::vector<std::pair<std::string, state_set>> labels;
  if (!files.lab.empty()) labels = parse_prism_lab(io_detail::read_whole_file(files.lab), files.lab.string(), n);
  sparse_distribution initial = sparse_distribution::point(0);
  for (const auto& [name, set] : labels)
    if (name == "init" && !set.none()) {
      initial = sparse_distribution();
      const real p = 1.0 / static_cast<real>(set.count());
      set.for_each([&](std::size_t s) { initial.add(static_cast<state_index>(s), p); });
    }
  model_metadata meta;
  meta.source = files.tra.string();
  out.dtmc = sparse_dtmc(n, std::move(a.offsets), std::move(a.columns), std::move(a.values), std::move(initial),
                         std::move(labels), {}, {}, std::move(meta));
  const std::size_t structures = std::max(files.srew.size(), files.trew.size());
  for (std::size_t i = 0; i < structures; ++i) {
    prism_reward_structure r;
    if (i < files.srew.size()) {
      const std::string text = io_detail::read_whole_file(files.srew[i]);
      r.name = detail::prism_text::reward_name_from_header(text);
      r.state_rewards = parse_prism_srew(text, files.srew[i].string(), n);
    }
    if (i < files.trew.size()) {
      const std::string text = io_detail::read_whole_file(files.trew[i]);
      if (r.name.empty()) r.name = detail::prism_text::reward_name_from_header(text);
      r.transition_rewards = parse_prism_trew(text, files.trew[i].string(), out.dtmc);
    }
    out.rewards.push_back(std::move(r));
  }
  if (!files.sta.empty())
    parse_prism_sta(io_detail::read_whole_file(files.sta), files.sta.string(), n, out.variables, out.valuations);
  return out;
}

}  // namespace dtplan
