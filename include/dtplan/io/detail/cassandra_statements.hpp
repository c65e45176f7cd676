#pragma once
/// \file
/// Internal: the T:, O: and R: statements of a Cassandra file (the `statement` rule of the grammar in
/// io/detail_cassandra.hpp).
///
///     statement := T: a : s : s' p | T: a : s (uniform|reset|p^|S|) | T: a (uniform|identity|p^(|S|·|S|))
///                | O: a : s' : o p | O: a : s' (uniform|p^|O|)    | O: a (uniform|p^(|S|·|O|))
///                | R: a : s : s' : o v | R: a : s : s' v^|O|      | R: a : s v^(|S|·|O|)
///
/// T: and O: have one syntax over different tables, so one parser serves both: a `table_shape` says
/// what the table indexes, how its rows are numbered and which keywords it takes. Each form is read in
/// three steps: the references become ranges (a `*` is every value), the body (an entry, a row or a
/// matrix) is read, and one loop over the covered rows charges, clears and logs. R: keeps its own sink
/// (the file's four-argument statements, kept as written) but reads its references and values alike.
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/cassandra_model.hpp>
#include <dtplan/io/detail/cassandra_lexer.hpp>
#include <dtplan/io/detail/cassandra_preamble.hpp>
#include <dtplan/io/detail/cassandra_tables.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dtplan::io_detail {

/// All that separates T: from O:.
struct table_shape {
  const char* key;             ///< "T" or "O"
  const char* article;         ///< "a" or "an", as in "an O: statement"
  const char* entry;           ///< what a single value is called in errors
  const char* row_state;       ///< how a row's state is called in errors ("state", "next state")
  space columns;               ///< what the columns index
  std::uint32_t num_columns;
  std::uint32_t action_stride, state_stride;  ///< row = a · action_stride + s · state_stride
  table_log* log;
  bool reset, identity;        ///< the keywords only T: takes
  const char* matrix_hint;     ///< for a body that is no matrix
};

class cassandra_statements {
 public:
  using token = cassandra_token;

  /// After the preamble: the tables are sized by what it declared.
  cassandra_statements(cassandra_lexer& in, cassandra_preamble& pre) : in_(in), pre_(pre) {
    const std::size_t rows = std::size_t{pre.num_states} * pre.num_actions;
    transitions.resize(rows);
    if (pre.has_observations) observations.resize(rows);
  }

  void parse_statement() {
    const token key = in_.next();
    if (key.kind != tk::name || !(key.text == "T" || key.text == "O" || key.text == "R")) {
      std::string hint;
      if (key.kind == tk::name && (key.text == "discount" || key.text == "values" || key.text == "states" ||
                                   key.text == "actions" || key.text == "observations" || key.text == "start"))
        hint = "the preamble and 'start' must come before the first T:, O: or R: statement";
      else if (key.kind == tk::integer || key.kind == tk::real_number)
        hint = "a statement has more values than it needs, or a row is in the wrong form";
      in_.fail(key, "expected a statement", "'T:', 'O:' or 'R:'", hint);
    }
    in_.expect_colon(key.text == "T" ? "T" : key.text == "O" ? "O" : "R");
    const std::uint32_t n = pre_.num_states, na = pre_.num_actions;
    if (key.text == "T") {
      parse_table({.key = "T", .article = "a", .entry = "transition probability", .row_state = "state",
                   .columns = space::states, .num_columns = n, .action_stride = 1, .state_stride = na,
                   .log = &transitions, .reset = true, .identity = true,
                   .matrix_hint = "for a single entry write 'T: a : s : s' p', for a row 'T: a : s' then the row"},
                  key);
    } else if (key.text == "O") {
      if (!pre_.has_observations)
        in_.fail(key, "O: statement in a file without observations", "T: or R: statements",
                 "declare 'observations:' in the preamble for a POMDP; an MDP has no O:");
      parse_table({.key = "O", .article = "an", .entry = "observation probability", .row_state = "next state",
                   .columns = space::observations, .num_columns = pre_.num_observations, .action_stride = n,
                   .state_stride = 1, .log = &observations, .reset = false, .identity = false,
                   .matrix_hint = "for a single entry write 'O: a : s' : o p'"},
                  key);
    } else {
      parse_reward(key);
    }
  }

  table_log transitions, observations;
  std::vector<cassandra_reward> rewards;  ///< in file order, costs negated

 private:
  struct range {
    std::uint32_t first, last;  // [first, last)
    [[nodiscard]] std::size_t size() const { return last - first; }
  };
  static range span_of(std::uint32_t ref, std::uint32_t count) {
    return ref == cassandra_wild ? range{0, count} : range{ref, ref + 1};
  }

  void charge(std::size_t n, const token& at) {
    const std::size_t max_entries = in_.options().max_entries;
    cells_ += n;
    if (cells_ > max_entries || n > max_entries)
      in_.fail(at, "the file expands to more table cells than the reader's limit",
               "at most " + std::to_string(max_entries) + " cells (cassandra_options::max_entries)",
               "raise cassandra_options::max_entries if the model is genuine");
  }

  /// Exactly `count` numbers (probabilities when `probabilities`), as the row or matrix of `statement`.
  std::vector<real> parse_values(std::size_t count, bool probabilities, const std::string& statement, const token& at) {
    std::vector<real> values;
    values.reserve(std::min<std::size_t>(count, 1u << 16));
    while (values.size() < count && in_.peek_is_number())
      values.push_back(probabilities ? in_.parse_probability("probability") : in_.parse_number("value"));
    const char* unit = probabilities ? " probabilities" : " values";
    if (values.size() < count) {
      const token t = in_.peek();
      in_.throw_at(t, statement + " (line " + std::to_string(at.line) + ") has too few values",
                   std::to_string(count) + unit, std::to_string(values.size()) + " then " + cassandra_lexer::describe(t),
                   count_hint());
    }
    if (in_.peek_is_number()) {
      const token t = in_.peek();
      in_.throw_at(t, statement + " (line " + std::to_string(at.line) + ") has too many values",
                   std::to_string(count) + unit + ", then a new statement", "another " + cassandra_lexer::describe(t),
                   count_hint());
    }
    return values;
  }
  [[nodiscard]] std::string count_hint() const {
    const bool obs = pre_.has_observations;
    return "a row has one value per " + std::string(obs ? "state or observation" : "state") + " (|S| = " +
           std::to_string(pre_.num_states) + (obs ? ", |O| = " + std::to_string(pre_.num_observations) : std::string()) +
           "), a matrix one row per state";
  }

  /// Calls `fill(row, s)` for every row the references cover.
  template <class Fill>
  static void for_each_row(const table_shape& t, range actions, range states, Fill&& fill) {
    for (std::uint32_t x = actions.first; x < actions.last; ++x)
      for (std::uint32_t y = states.first; y < states.last; ++y) fill(x * t.action_stride + y * t.state_stride, y);
  }

  void parse_table(const table_shape& t, const token& key) {
    const std::string statement = std::string(t.article) + " " + t.key + ": statement";
    const std::uint32_t a = parse_ref(in_, pre_, space::actions, statement.c_str());
    const range actions = span_of(a, pre_.num_actions);
    if (in_.peek().kind != tk::colon) return parse_matrix(t, key, a, actions);
    in_.next();
    const std::uint32_t s = parse_ref(in_, pre_, space::states, statement.c_str());
    const range states = span_of(s, pre_.num_states);
    if (in_.peek().kind != tk::colon) return parse_row(t, key, a, s, actions, states);
    in_.next();
    parse_entry(t, key, statement, actions, states);
  }

  /// `X: a : s : c p`; a `*` column with p = 0 clears the rows instead of logging zeros.
  void parse_entry(const table_shape& t, const token& key, const std::string& statement, range actions, range states) {
    const std::uint32_t c = parse_ref(in_, pre_, t.columns, statement.c_str());
    const real p = in_.parse_probability(t.entry);
    const bool clears = c == cassandra_wild && p == 0.0;
    charge(actions.size() * states.size() * (c == cassandra_wild && !clears ? t.num_columns : 1), key);
    for_each_row(t, actions, states, [&](std::uint32_t row, std::uint32_t) {
      if (clears) t.log->clear(row);
      else if (c == cassandra_wild) for (std::uint32_t z = 0; z < t.num_columns; ++z) t.log->assign(row, z, p, key.line);
      else t.log->assign(row, c, p, key.line);
    });
  }

  /// `X: a : s` then `uniform`, `reset` (T: only) or one probability per column.
  void parse_row(const table_shape& t, const token& key, std::uint32_t a, std::uint32_t s, range actions, range states) {
    const token v = in_.peek();
    const std::size_t rows = actions.size() * states.size();
    std::vector<weighted_index> row;
    if (v.kind == tk::name && v.text == "uniform") {
      in_.next();
      charge(rows * (t.num_columns + 1), key);
      for (std::uint32_t z = 0; z < t.num_columns; ++z) row.push_back({z, 1.0 / t.num_columns});
    } else if (t.reset && v.kind == tk::name && v.text == "reset") {
      in_.next();
      const sparse_distribution& b = pre_.start_or_uniform();
      charge(rows * (b.size() + 1), key);
      for (auto e : b) row.push_back(e);
    } else if (in_.peek_is_number()) {
      const auto values = parse_values(t.num_columns, true,
                                       std::string("the ") + t.key + ": row for action " + pre_.label(space::actions, a) +
                                           ", " + t.row_state + " " + pre_.label(space::states, s),
                                       key);
      for (std::uint32_t z = 0; z < t.num_columns; ++z)
        if (values[z] != 0.0) row.push_back({z, values[z]});
      charge(rows * (row.size() + 1), key);
    } else {
      in_.fail(v, std::string("expected ") + t.article + " " + t.key + ": row",
               std::string("'uniform'") + (t.reset ? ", 'reset'" : "") + " or " + std::to_string(t.num_columns) +
                   " probabilities",
               !t.reset && v.kind == tk::name && v.text == "reset" ? "'reset' applies to T: rows only" : "");
    }
    for_each_row(t, actions, states, [&](std::uint32_t r, std::uint32_t) {
      t.log->clear(r);
      for (auto [z, p] : row) t.log->assign(r, z, p, key.line);
    });
  }

  /// `X: a` then `uniform`, `identity` (T: only) or one row per state.
  void parse_matrix(const table_shape& t, const token& key, std::uint32_t a, range actions) {
    const token v = in_.peek();
    const std::uint32_t n = pre_.num_states, m = t.num_columns;
    const range states{0, n};
    const bool uniform = v.kind == tk::name && v.text == "uniform";
    const bool identity = t.identity && v.kind == tk::name && v.text == "identity";
    std::vector<real> values;
    if (uniform || identity) {
      in_.next();
      charge(actions.size() * std::size_t{n} * (uniform ? m + 1 : 2), key);
    } else if (in_.peek_is_number()) {
      charge(std::size_t{n} * m, key);
      values = parse_values(std::size_t{n} * m, true,
                            std::string("the ") + t.key + ": matrix for action " + pre_.label(space::actions, a), key);
      if (actions.size() > 1) charge((actions.size() - 1) * std::size_t{n} * m, key);
    } else {
      in_.fail(v, std::string("expected ") + t.article + " " + t.key + ": matrix",
               std::string("'uniform'") + (t.identity ? ", 'identity'" : "") + " or " + std::to_string(n) + "x" +
                   std::to_string(m) + " probabilities",
               !t.identity && v.kind == tk::name && v.text == "identity" ? "'identity' applies to T: matrices only"
                                                                         : t.matrix_hint);
    }
    for_each_row(t, actions, states, [&](std::uint32_t row, std::uint32_t y) {
      t.log->clear(row);
      if (identity) return t.log->assign(row, y, 1.0, key.line);
      for (std::uint32_t z = 0; z < m; ++z) {
        const real p = uniform ? 1.0 / m : values[std::size_t{y} * m + z];
        if (p != 0.0) t.log->assign(row, z, p, key.line);
      }
    });
  }

  void parse_reward(const token& key) {
    const std::uint32_t a = parse_ref(in_, pre_, space::actions, "a R: statement");
    if (in_.peek().kind != tk::colon)
      in_.fail(in_.peek(), "missing ':' after the action of an R: statement", "':' and a state",
               "R: needs at least 'R: a : s' before its values");
    in_.next();
    const std::uint32_t s = parse_ref(in_, pre_, space::states, "a R: statement");
    const bool obs = pre_.has_observations;
    const std::uint32_t n = pre_.num_states, m = obs ? pre_.num_observations : 1;
    auto add = [&](std::uint32_t s2, std::uint32_t o, real v) {
      rewards.push_back({a, s, s2, o, pre_.costs ? -v : v, key.line});
    };
    if (in_.peek().kind == tk::colon) {
      in_.next();
      const std::uint32_t s2 = parse_ref(in_, pre_, space::states, "a R: statement");
      if (in_.peek().kind == tk::colon) {
        in_.next();
        const token ot = in_.peek();
        std::uint32_t o = cassandra_wild;
        if (obs) {
          o = parse_ref(in_, pre_, space::observations, "a R: statement");
        } else if (ot.kind == tk::star) {
          in_.next();
        } else {
          in_.fail(ot, "observation given in R: of a file without observations", "'*'", "an MDP's R: is 'R: a : s : s' v'");
        }
        charge(1, key);
        add(s2, o, in_.parse_number("a reward value"));
        return;
      }
      if (!in_.peek_is_number())
        in_.fail(in_.peek(), "expected an R: value",
                 obs ? "':' and an observation, or " + std::to_string(m) + " values" : std::string("a value"));
      charge(m, key);
      const auto values = parse_values(m, false,
                                       "the R: row for action " + pre_.label(space::actions, a) + ", state " +
                                           pre_.label(space::states, s) + ", next state " + pre_.label(space::states, s2),
                                       key);
      for (std::uint32_t z = 0; z < m; ++z) add(s2, obs ? z : cassandra_wild, values[z]);
      return;
    }
    if (!in_.peek_is_number())
      in_.fail(in_.peek(), "expected an R: matrix",
               "':' and a next state, or " + std::to_string(n) + "x" + std::to_string(m) + " values");
    charge(std::size_t{n} * m, key);
    const auto values = parse_values(std::size_t{n} * m, false,
                                     "the R: matrix for action " + pre_.label(space::actions, a) + ", state " +
                                         pre_.label(space::states, s),
                                     key);
    for (std::uint32_t y = 0; y < n; ++y)
      for (std::uint32_t z = 0; z < m; ++z) add(y, obs ? z : cassandra_wild, values[std::size_t{y} * m + z]);
  }

  cassandra_lexer& in_;
  cassandra_preamble& pre_;
  std::size_t cells_ = 0;
};

}  // namespace dtplan::io_detail
