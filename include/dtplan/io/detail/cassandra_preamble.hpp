#pragma once
/// \file
/// Internal: the preamble and the start belief of a Cassandra file (the first two rules of the grammar
/// in io/detail_cassandra.hpp), and the references to what they declare.
///
///     preamble  := ( discount: number | values: reward|cost
///                  | states: INT|name+ | actions: INT|name+ | observations: INT|name+ )*   (any order)
///     start     := start: (uniform | probability^|S| | state) | start include: state+ | start exclude: state+
///
/// The preamble's keys may come in any order (RockSample declares its states last), so the sizes are
/// known only when the first statement begins; `parse_preamble` checks them there against the limit.
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/cassandra_model.hpp>
#include <dtplan/io/detail/cassandra_lexer.hpp>
#include <dtplan/io/detail_text.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace dtplan::io_detail {

inline constexpr std::uint32_t cassandra_wild = cassandra_reward::any;  ///< a `*` reference

enum class space : std::uint8_t { states, actions, observations };

inline const char* singular(space s) {
  return s == space::states ? "state" : s == space::actions ? "action" : "observation";
}

/// `states:`, `actions:` or `observations:`: a count, or names indexed in the order written.
struct name_table {
  std::uint32_t count = 0;
  bool given = false;
  std::size_t line = 0;
  std::vector<std::string> names;
  std::unordered_map<std::string_view, std::uint32_t> index;
};

/// What the preamble and `start` declare; read-only once the statements begin, but for `reset`,
/// which fixes an absent start belief to uniform (`start_or_uniform`).
struct cassandra_preamble {
  std::size_t discount_line = 0, values_line = 0, start_line = 0;
  real discount = 1.0;
  bool costs = false;
  name_table states, actions, observations;
  bool has_observations = false;
  std::uint32_t num_states = 0, num_actions = 0, num_observations = 1;
  sparse_distribution start;

  name_table& table_of(space s) { return s == space::states ? states : s == space::actions ? actions : observations; }
  [[nodiscard]] const name_table& table_of(space s) const {
    return s == space::states ? states : s == space::actions ? actions : observations;
  }

  /// How a row or statement names `i` in a message: its name, its index, or `*`.
  [[nodiscard]] std::string label(space sp, std::uint32_t i) const {
    const name_table& t = table_of(sp);
    if (i == cassandra_wild) return "*";
    return t.names.empty() ? std::to_string(i) : "'" + t.names[i] + "'";
  }

  const sparse_distribution& start_or_uniform() {
    if (start.empty()) start = sparse_distribution::uniform(num_states);
    return start;
  }
};

/// A reference to a state, action or observation: a name, an index or '*' (`cassandra_wild`).
inline std::uint32_t parse_ref(cassandra_lexer& in, const cassandra_preamble& pre, space sp, const char* statement) {
  const cassandra_token t = in.next();
  const name_table& table = pre.table_of(sp);
  if (t.kind == tk::star) return cassandra_wild;
  if (t.kind == tk::integer) {
    const std::uint64_t i = in.parse_count(t);
    if (i >= table.count)
      in.fail(t, std::string(singular(sp)) + " index out of range in " + statement,
              "an index below " + std::to_string(table.count) + (table.names.empty() ? "" : " or a name"),
              std::string("indices count from 0"));
    return static_cast<std::uint32_t>(i);
  }
  if (t.kind == tk::name && !is_reserved(t.text)) {
    const auto it = table.index.find(t.text);
    if (it == table.index.end())
      in.fail(t, std::string("unknown ") + singular(sp) + " in " + statement,
              table.names.empty() ? std::string("an index below ") + std::to_string(table.count) + " ('" +
                                        singular(sp) + "s: " + std::to_string(table.count) + "' names none)"
                                  : std::string("one of the ") + singular(sp) + " names declared on line " +
                                        std::to_string(table.line));
    return it->second;
  }
  in.fail(t, std::string("expected a ") + singular(sp) + " in " + statement,
          std::string("a ") + singular(sp) + " name, index or '*'");
}

/// A preamble key and its ':', refused when given before (`line`, 0 until then, is set to the key's).
inline cassandra_token parse_key_once(cassandra_lexer& in, std::size_t& line) {
  const cassandra_token key = in.next();
  const std::string word(key.text);
  in.expect_colon(word.c_str());
  if (line != 0)
    in.fail(key, word + " given twice", "one '" + word + ":'", "the first is on line " + std::to_string(line));
  line = key.line;
  return key;
}

/// `states:`, `actions:` or `observations:` and what follows it.
inline void parse_space(cassandra_lexer& in, cassandra_preamble& pre, space sp) {
  const std::size_t max_entries = in.options().max_entries;
  name_table& table = pre.table_of(sp);
  const cassandra_token key = parse_key_once(in, table.line);
  table.given = true;
  const cassandra_token first = in.peek();
  if (first.kind == tk::integer) {
    in.next();
    const std::uint64_t n = in.parse_count(first);
    if (n == 0) in.fail(first, std::string("no ") + singular(sp) + "s", std::string("at least one ") + singular(sp));
    if (n > max_entries || n >= cassandra_wild)
      in.fail(first, std::string("too many ") + singular(sp) + "s for the reader's limit",
              "at most " + std::to_string(std::min<std::size_t>(max_entries, cassandra_wild - 1)) +
                  " (cassandra_options::max_entries)");
    table.count = static_cast<std::uint32_t>(n);
    return;
  }
  while (in.peek().kind == tk::name && !is_statement_keyword(in.peek().text)) {
    const cassandra_token t = in.next();
    if (is_reserved(t.text))
      in.fail(t, std::string("reserved word used as a ") + singular(sp) + " name", "a name that is not a keyword",
              "rename it (e.g. '" + std::string(t.text) + "-1')");
    if (table.names.size() >= max_entries)
      in.fail(t, std::string("too many ") + singular(sp) + " names", "at most " + std::to_string(max_entries));
    table.names.emplace_back(t.text);
  }
  if (table.names.empty())
    in.fail(in.peek(), std::string("expected the ") + singular(sp) + "s",
            std::string("a number of ") + singular(sp) + "s or a list of names after '" + std::string(key.text) + ":'");
  table.count = static_cast<std::uint32_t>(table.names.size());
  table.index.reserve(table.names.size());
  for (std::uint32_t i = 0; i < table.count; ++i) {
    const auto [it, inserted] = table.index.emplace(std::string_view(table.names[i]), i);
    if (!inserted)
      in.diagnostics().fail_line(key.line, std::string("duplicate ") + singular(sp) + " name", "distinct names",
                                 "'" + table.names[i] + "' twice", "each name may appear once in the list");
  }
}

/// The preamble up to the first `start` or statement; checks that states and actions were declared
/// and that the model's rows fit the reader's limit.
inline void parse_preamble(cassandra_lexer& in, cassandra_preamble& pre) {
  for (;;) {
    const cassandra_token t = in.peek();
    if (t.kind != tk::name) break;
    if (t.text == "discount") {
      parse_key_once(in, pre.discount_line);
      const cassandra_token v = in.peek();
      pre.discount = in.parse_number("the discount");
      if (!(pre.discount > 0.0 && pre.discount <= 1.0))
        in.throw_at(v, "invalid discount", "a value in (0, 1]", format_real(pre.discount));
    } else if (t.text == "values") {
      parse_key_once(in, pre.values_line);
      const cassandra_token v = in.next();
      if (v.kind == tk::name && v.text == "reward") {
        pre.costs = false;
      } else if (v.kind == tk::name && v.text == "cost") {
        pre.costs = true;
      } else {
        std::string hint;
        if (v.kind == tk::name && (v.text == "rewards" || v.text == "costs"))
          hint = std::string("the keyword is singular: write 'values: ") + (v.text == "rewards" ? "reward" : "cost") +
                 "' (SARSOP rejects '" + std::string(v.text) + "' too)";
        in.fail(v, "invalid values type", "'reward' or 'cost'", hint);
      }
    } else if (t.text == "states" || t.text == "actions" || t.text == "observations") {
      parse_space(in, pre, t.text == "states" ? space::states : t.text == "actions" ? space::actions : space::observations);
    } else {
      break;
    }
  }
  const cassandra_token t = in.peek();
  if (t.kind != tk::end && !(t.kind == tk::name && (t.text == "T" || t.text == "O" || t.text == "R" || t.text == "start")))
    in.fail(t, "unexpected token in the preamble",
            "'discount:', 'values:', 'states:', 'actions:', 'observations:', 'start:' or a T:/O:/R: statement");
  if (!pre.states.given) in.fail(t, "no 'states:' in the preamble", "'states: N' or a list of state names");
  if (!pre.actions.given) in.fail(t, "no 'actions:' in the preamble", "'actions: N' or a list of action names");
  pre.has_observations = pre.observations.given;
  pre.num_states = pre.states.count;
  pre.num_actions = pre.actions.count;
  pre.num_observations = pre.has_observations ? pre.observations.count : 1;
  const std::size_t max_entries = in.options().max_entries;
  const std::size_t rows = std::size_t{pre.num_states} * pre.num_actions;
  if (rows > max_entries || std::size_t{pre.num_observations} > max_entries)
    in.throw_at(t, "model too large for the reader's limit",
                "|S|·|A| at most " + std::to_string(max_entries) + " (cassandra_options::max_entries)",
                "|S|·|A| = " + std::to_string(rows), "raise cassandra_options::max_entries if the model is genuine");
  if (pre.discount_line == 0) {
    pre.discount = 1.0;
    in.diagnostics().warn("no 'discount:' line; using discount 1 (undiscounted)");
  }
}

/// The probabilities of `start: p...` after the first: |S| in all, summing to one.
inline void finish_start_vector(cassandra_lexer& in, cassandra_preamble& pre, std::vector<real>& values,
                                const cassandra_token& key) {
  const std::uint32_t n = pre.num_states;
  while (values.size() < n && in.peek_is_number()) values.push_back(in.parse_probability("start probability"));
  if (values.size() < n)
    in.throw_at(in.peek(), "the start belief has too few probabilities", std::to_string(n) + " probabilities (|S|)",
                std::to_string(values.size()) + " then " + cassandra_lexer::describe(in.peek()));
  if (in.peek_is_number())
    in.throw_at(in.peek(), "the start belief has too many probabilities", std::to_string(n) + " probabilities (|S|)",
                "another " + cassandra_lexer::describe(in.peek()));
  const cassandra_options& options = in.options();
  real sum = 0.0;
  for (real p : values) sum += p;
  if (!(std::abs(sum - 1.0) <= options.tolerance))
    in.diagnostics().fail_line(key.line, "the start belief does not sum to one",
                               "a sum of 1 within " + format_real(options.tolerance), "sum " + format_real(sum),
                               "raise cassandra_options::tolerance only if the rounding is intended");
  pre.start = sparse_distribution::from_dense(values);
  if (std::abs(sum - 1.0) > 1e-12 && options.renormalise) {
    pre.start.normalise();
    in.diagnostics().warn("line " + std::to_string(key.line) + ": the start belief sums to " + format_real(sum) +
                          "; renormalised to one (SARSOP stops with 'min_ratio > 1' on such beliefs)");
  }
}

/// `start` in each of its forms; without one the belief stays empty (uniform when the model is built).
inline void parse_start(cassandra_lexer& in, cassandra_preamble& pre) {
  const cassandra_token key = in.next();
  pre.start_line = key.line;
  const cassandra_token t = in.next();
  const std::uint32_t n = pre.num_states;
  if (t.kind == tk::name && (t.text == "include" || t.text == "exclude")) {
    const bool include = t.text == "include";
    in.expect_colon(include ? "start include" : "start exclude");
    std::vector<char> listed(n, 0);
    std::size_t count = 0;
    while (in.peek().kind == tk::integer || (in.peek().kind == tk::name && !is_statement_keyword(in.peek().text))) {
      const std::uint32_t s = parse_ref(in, pre, space::states, "the start state list");
      if (!listed[s]) listed[s] = 1, ++count;
    }
    if (count == 0)
      in.fail(in.peek(), std::string("empty start ") + (include ? "include" : "exclude") + " list",
              "one or more state names or indices");
    if (!include && count == n)
      in.diagnostics().fail_line(key.line, "'start exclude:' excludes every state", "at least one state left",
                                 std::to_string(n) + " of " + std::to_string(n) + " excluded");
    const std::size_t support = include ? count : n - count;
    for (std::uint32_t s = 0; s < n; ++s)
      if ((listed[s] != 0) == include) pre.start.add(s, 1.0 / static_cast<real>(support));
    return;
  }
  if (t.kind != tk::colon) in.fail(t, "missing ':' after 'start'", "':', 'include:' or 'exclude:'");
  const cassandra_token v = in.peek();
  if (v.kind == tk::name && v.text == "uniform") {
    in.next();
    pre.start = sparse_distribution::uniform(n);
    return;
  }
  if (v.kind == tk::name && !is_reserved(v.text)) {
    const std::uint32_t s = parse_ref(in, pre, space::states, "the start state");
    const cassandra_token after = in.peek();
    if (after.kind == tk::name && !is_statement_keyword(after.text))
      in.fail(after, "more than one state after 'start:'", "a single state name, 'uniform' or |S| probabilities",
              "for a uniform start over several states write 'start include: " + std::string(v.text) + " " +
                  std::string(after.text) + " ...'");
    pre.start = sparse_distribution::point(s);
    return;
  }
  std::vector<real> values;
  if (v.kind == tk::integer && n > 1) {
    // One integer then no further number: Cassandra's `start: 5`, the index of the start state.
    in.next();
    if (!in.peek_is_number()) {
      const std::uint64_t s = in.parse_count(v);
      if (s >= n) in.fail(v, "start state index out of range", "an index below " + std::to_string(n));
      pre.start = sparse_distribution::point(static_cast<std::uint32_t>(s));
      return;
    }
    values.push_back(static_cast<real>(in.parse_count(v)));
    if (values.back() > 1.0) in.throw_at(v, "invalid start probability", "a probability in [0, 1]", std::string(v.text));
  } else if (!in.peek_is_number()) {
    in.fail(v, "expected the start belief", "'uniform', a state, or " + std::to_string(n) + " probabilities");
  } else {
    values.reserve(std::min<std::size_t>(n, 1u << 16));
  }
  finish_start_vector(in, pre, values, key);
}

}  // namespace dtplan::io_detail
