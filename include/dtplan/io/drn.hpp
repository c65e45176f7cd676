#pragma once
/// \file
/// Storm's explicit DRN format for DTMCs: `write_drn` and `read_drn`.
///
/// Written (as Storm's DirectEncodingParser reads it, facts/prism.md):
/// ```
/// // Exported by dtplan
/// @type: DTMC
/// @parameters
///
/// @reward_models
/// steps
/// @nr_states
/// 13
/// @nr_choices
/// 13
/// @model
/// state 0 [1] init
/// 	action 0 [0]
/// 		1 : 0.5
/// ```
/// with exactly one space on each side of the colon. State rewards go in the state's
/// brackets; transition rewards, folded to their expectation Σ_t P(s,t)·r(s,t), in the
/// action's brackets (the same expected rewards for every PCTL reward operator).
/// Reading accepts DTMCs (one action per state), `//` comments, labels quoted or not,
/// state and action rewards (summed per structure into state rewards), and names
/// missing reward models `rew0`, `rew1`, ... like Storm.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/detail/validate.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/model/sparse_dtmc.hpp>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dtplan {

/// Writes a chain (with its labels when it lists them) and reward structures in DRN.
/// Transition rewards of a structure need `d` to be a `sparse_dtmc` (aligned with its non-zeros).
template <Dtmc D>
void write_drn(std::ostream& out, const D& d, std::span<const prism_reward_structure> rewards = {}) {
  const std::size_t n = d.num_states();
  std::vector<std::vector<real>> state_part(rewards.size()), action_part(rewards.size());
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    state_part[i] = rewards[i].state_rewards;
    if (!state_part[i].empty() && state_part[i].size() != n)
      throw error({.message = "state rewards of \"" + rewards[i].name + "\" do not fit the chain",
                   .expected = std::to_string(n), .found = std::to_string(state_part[i].size())});
    if (state_part[i].empty()) state_part[i].assign(n, 0.0);
    action_part[i].assign(n, 0.0);
    if (!rewards[i].transition_rewards.empty()) {
      if constexpr (std::is_same_v<D, sparse_dtmc>) {
        if (rewards[i].transition_rewards.size() != d.num_transitions())
          throw error({.message = "transition rewards of \"" + rewards[i].name + "\" do not fit the chain"});
        for (state_index s = 0; s < n; ++s)
          for (std::size_t e = d.row_offsets()[s]; e < d.row_offsets()[s + 1]; ++e)
            action_part[i][s] += d.probabilities()[e] * rewards[i].transition_rewards[e];
      } else {
        throw error("write_drn: transition rewards need a sparse_dtmc");
      }
    }
  }
  auto list = [&](const std::vector<std::vector<real>>& part, state_index s) {
    out << '[';
    for (std::size_t i = 0; i < part.size(); ++i) {
      if (i) out << ", ";
      detail::prism_text::write_number(out, part[i][s]);
    }
    out << ']';
  };
  out << "// Exported by dtplan\n// Original model type: DTMC\n@type: DTMC\n@parameters\n\n@reward_models\n";
  for (std::size_t i = 0; i < rewards.size(); ++i)
    out << (i ? " " : "") << (rewards[i].name.empty() ? "rew" + std::to_string(i) : rewards[i].name);
  out << "\n@nr_states\n" << n << "\n@nr_choices\n" << n << "\n@model\n";
  state_set initial(n);
  for (auto [s, p] : d.initial_distribution())
    if (p > 0.0) initial.insert(s);
  for (state_index s = 0; s < n; ++s) {
    out << "state " << s;
    if (!rewards.empty()) {
      out << ' ';
      list(state_part, s);
    }
    bool init_written = false;
    if constexpr (detail::prism_text::listed_labels<D>) {
      for (const auto& entry : d.labels())
        if (std::get<1>(entry).contains(s)) {
          out << ' ' << std::get<0>(entry);
          if (std::get<0>(entry) == "init") init_written = true;
        }
    }
    if (initial.contains(s) && !init_written) out << " init";
    out << "\n\taction 0";
    if (!rewards.empty()) {
      out << ' ';
      list(action_part, s);
    }
    out << '\n';
    for (auto [t, p] : d.successors(s)) {
      if (!(p > 0.0)) continue;
      out << "\t\t" << t << " : ";
      detail::prism_text::write_number(out, p);
      out << '\n';
    }
  }
}

/// Parses a DRN text holding a DTMC. `source` names it in errors.
[[nodiscard]] inline prism_model parse_drn(std::string_view text, const std::string& source,
                                           const prism_read_options& options = {}) {
  detail::prism_text::line_reader in(text, source);
  std::string type;
  std::vector<std::string> reward_names;
  std::size_t num_states = 0;
  bool have_states = false;
  auto next = [&] {
    while (in.next_line(true))
      if (!in.line().starts_with("//") && !in.rest().starts_with("//")) return true;
    return false;
  };
  // Header, up to @model. Blank lines are skipped by the reader, so an empty parameter or
  // reward-model line shows up as the next header line: it is then handled again (`reuse`).
  bool model = false, reuse = false;
  auto advance = [&] {
    if (reuse) {
      reuse = false;
      return true;
    }
    return next();
  };
  while (advance()) {
    const std::string_view line = in.rest();
    if (line.starts_with("@type:")) {
      type = std::string(line.substr(6));
      type.erase(0, type.find_first_not_of(" \t"));
      if (type != "DTMC")
        in.fail("dtplan reads DTMCs from DRN", "@type: DTMC", "@type: " + type, "MDPs and POMDPs are read through other formats");
    } else if (line.starts_with("@value_type:")) {
      if (line.find("double") == std::string_view::npos || line.find("interval") != std::string_view::npos)
        in.fail("unsupported value type", "@value_type: double", std::string(line));
    } else if (line == "@parameters") {
      if (!next()) break;
      if (in.rest().starts_with("@")) {
        reuse = true;
        continue;
      }
      in.fail("parametric DTMCs are not supported", "an empty parameter line", std::string(in.rest()));
    } else if (line == "@reward_models") {
      if (!next()) break;
      if (in.rest().starts_with("@")) {
        reuse = true;
        continue;
      }
      for (std::string_view f = in.field(); !f.empty(); f = in.field()) reward_names.emplace_back(f);
    } else if (line == "@nr_states") {
      if (!next()) break;
      num_states = in.integer<std::size_t>("the number of states");
      have_states = true;
    } else if (line == "@nr_choices") {
      if (!next()) break;
      (void)in.integer<std::size_t>("the number of choices");
    } else if (line == "@placeholders") {
      in.fail("placeholders are not supported", "a DTMC with numeric values");
    } else if (line == "@model") {
      model = true;
      break;
    } else {
      in.fail("unknown DRN header line", "@type, @parameters, @reward_models, @nr_states, @nr_choices or @model",
              std::string(line.substr(0, 40)));
    }
  }
  if (type.empty()) throw error({.message = "missing @type line", .where = source_location{source}, .expected = "@type: DTMC"});
  if (!have_states || num_states == 0)
    throw error({.message = "missing or zero @nr_states", .where = source_location{source}, .expected = "@nr_states and a positive count"});
  if (!model) throw error({.message = "missing @model line", .where = source_location{source}});
  // Refused before allocating: a count the rest of the file cannot hold ("state i" and "action a"
  // lines, at least 8 and 7 bytes each), then the configured limit.
  // (Small counts go on to the line-by-line checks, whose messages say more.)
  if (const std::size_t held = (text.size() - in.offset()) / 15 + 1; num_states > held && num_states > (std::size_t{1} << 16))
    throw error({.message = "@nr_states announces more states than the file can hold", .where = source_location{source},
                 .expected = "at most " + std::to_string(held) + " (a state and an action line each)",
                 .found = std::to_string(num_states)});
  if (num_states > options.max_states)
    throw error({.message = "too many states", .where = source_location{source},
                 .expected = "at most " + std::to_string(options.max_states) + " (prism_read_options::max_states)",
                 .found = std::to_string(num_states), .hint = "raise prism_read_options::max_states if the model is genuine"});

  sparse_dtmc_builder builder(static_cast<state_index>(num_states), options.tolerance);
  std::vector<std::vector<real>> rewards(reward_names.size(), std::vector<real>(num_states, 0.0));
  auto read_rewards = [&](state_index s) {
    if (!in.consume('[')) return;
    std::size_t i = 0;
    while (!in.consume(']')) {
      const real r = in.number("a reward", ",]");
      if (i >= rewards.size()) {
        reward_names.push_back("rew" + std::to_string(i));
        rewards.emplace_back(num_states, 0.0);
      }
      rewards[i++][s] += r;
      in.consume(',');
      if (in.at_end_of_line()) in.fail("the reward list is not closed", "']'");
    }
  };
  long long current = -1;
  bool have_action = false;
  std::vector<bool> seen(num_states, false);
  std::vector<std::size_t> labels_of_line;
  while (next()) {
    const std::size_t col = in.column();
    const std::string_view keyword = in.field();
    if (keyword == "state") {
      const std::size_t sc = in.column();
      const auto s = in.integer<std::size_t>("a state id");
      if (s != static_cast<std::size_t>(current + 1))
        in.fail_at(sc, "state ids must count up from 0 without gaps", std::to_string(current + 1), std::to_string(s));
      if (s >= num_states)
        in.fail_at(sc, "more states than @nr_states", "a state below " + std::to_string(num_states), std::to_string(s));
      if (current >= 0 && !have_action)
        in.fail_at(col, "state " + std::to_string(current) + " has no action", "an 'action' line before the next state");
      current = static_cast<long long>(s);
      have_action = false;
      read_rewards(static_cast<state_index>(s));
      while (!in.at_end_of_line()) {
        std::string_view label = in.field();
        if (label.size() >= 2 && label.front() == '"' && label.back() == '"') label = label.substr(1, label.size() - 2);
        if (label.empty()) in.fail("expected a label name");
        builder.add_label(label, static_cast<state_index>(s));
      }
      seen[s] = true;
    } else if (keyword == "action") {
      if (current < 0) in.fail_at(col, "an action before any state", "'state 0' first");
      if (have_action)
        in.fail_at(col, "a second action in state " + std::to_string(current), "one action per state in a DTMC",
                   "", "an MDP cannot be read as a DTMC");
      have_action = true;
      (void)in.field("[");  // the action's name; DTMCs ignore it
      read_rewards(static_cast<state_index>(current));
      in.expect_end("the action");
    } else {
      if (!have_action) in.fail_at(col, "a transition outside an action", "'state' or 'action'", "\"" + std::string(keyword) + "\"");
      std::size_t t = 0;
      const auto [ptr, ec] = std::from_chars(keyword.data(), keyword.data() + keyword.size(), t);
      if (keyword.empty() || ec != std::errc() || ptr != keyword.data() + keyword.size())
        in.fail_at(col, "expected a target state", "a non-negative integer", "\"" + std::string(keyword) + "\"");
      if (t >= num_states) in.fail_at(col, "target state out of range", "a state below " + std::to_string(num_states), std::to_string(t));
      in.expect(':', "':' between the target and its probability");
      const std::size_t pc = in.column();
      const real p = in.number("a probability");
      if (!(p >= 0.0 && p <= 1.0)) in.fail_at(pc, "invalid probability", "a value in [0, 1]", detail::number(p));
      in.expect_end("the probability");
      builder.add_transition(static_cast<state_index>(current), static_cast<state_index>(t), p);
    }
  }
  if (current + 1 != static_cast<long long>(num_states))
    throw error({.message = "fewer states than @nr_states", .where = source_location{source, in.line_number()},
                 .expected = std::to_string(num_states), .found = std::to_string(current + 1)});
  if (!have_action) throw error({.message = "the last state has no action", .where = source_location{source, in.line_number()}});
  prism_model out;
  try {
    out.dtmc = std::move(builder).build();
  } catch (const error& e) {
    throw error({.message = e.message(), .where = source_location{source}, .expected = e.expected(), .found = e.found(), .hint = e.hint()});
  }
  for (std::size_t i = 0; i < rewards.size(); ++i)
    out.rewards.push_back({i < reward_names.size() ? reward_names[i] : "rew" + std::to_string(i), std::move(rewards[i]), {}});
  return out;
}

/// Reads a DRN file (`.gz` through gzip).
[[nodiscard]] inline prism_model read_drn(const std::filesystem::path& path, const prism_read_options& options = {}) {
  return parse_drn(io_detail::read_whole_file(path), path.string(), options);
}

}  // namespace dtplan
