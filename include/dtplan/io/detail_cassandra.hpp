#pragma once
/// \file
/// Internal: the lexer and parser of Cassandra's `.pomdp` / `.mdp` format (io/cassandra.hpp is the API).
///
/// The grammar is the one of Cassandra's yacc grammar (pomdp-solve, shipped by ZMDP and APPL):
///
///     file      := preamble start? statement*
///     preamble  := ( discount: number | values: reward|cost
///                  | states: INT|name+ | actions: INT|name+ | observations: INT|name+ )*   (any order)
///     start     := start: (uniform | probability^|S| | state) | start include: state+ | start exclude: state+
///     statement := T: a : s : s' p | T: a : s (uniform|reset|p^|S|) | T: a (uniform|identity|p^(|S|·|S|))
///                | O: a : s' : o p | O: a : s' (uniform|p^|O|)    | O: a (uniform|p^(|S|·|O|))
///                | R: a : s : s' : o v | R: a : s : s' v^|O|      | R: a : s v^(|S|·|O|)
///
/// where a, s, s', o are names, indices or `*`. Whitespace (including line breaks) separates tokens
/// and `#` starts a comment to the end of the line. Later statements override earlier ones cell by
/// cell; that is resolved here, before the CSR arrays are built, with a log of assignments per table
/// and a per-row "cleared at" mark, so a wildcard that zeroes a whole table costs one mark per row.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

namespace dtplan {

/// How `read_pomdp`, `read_mdp` and `read_cassandra` treat what they read.
struct cassandra_options {
  /// A row of T or O, or the start belief, whose sum is further than this from one is an error.
  real tolerance = 1e-5;
  /// Rows and start beliefs within the tolerance but not exactly one are rescaled to sum one
  /// (and a warning says so). Off: the probabilities are kept exactly as written.
  bool renormalise = true;
  /// Called once per warning (missing discount, renormalised rows, ...); warnings are also
  /// kept in `cassandra_model::warnings`.
  std::function<void(const std::string&)> on_warning{};
  /// Bound on the table cells (rows and entries) the file may make the reader store or visit.
  /// It keeps a short hostile file (`states: 100000000`, `T: * uniform`) from exhausting memory.
  std::size_t max_entries = std::size_t{1} << 28;
};

/// One reward statement R(a, s, s′, o) as the file wrote it; `any` marks a `*`.
/// Row and matrix forms are stored as one entry per value. Values are rewards (costs already negated).
struct cassandra_reward {
  static constexpr std::uint32_t any = std::numeric_limits<std::uint32_t>::max();
  action_index action = any;
  state_index state = any;
  state_index next = any;
  observation_index observation = any;
  real value = 0.0;
  std::size_t line = 0;
};

/// What `read_cassandra` returns: the model, the file's R(a, s, s′, o) statements and the warnings.
///
/// The model's `reward(s, a)` is the expected immediate reward
/// R(s, a) = Σ_s′ T(s′|s,a) Σ_o O(o|a,s′) R(a,s,s′,o) (for an MDP, Σ_s′ T(s′|s,a) R(a,s,s′));
/// `file_reward(a, s, s′, o)` gives the file's own four-argument value.
struct cassandra_model {
  std::variant<sparse_mdp, sparse_pomdp> model;
  std::vector<cassandra_reward> rewards;  ///< in file order; the last statement that matches a cell holds
  std::vector<std::string> warnings;

  [[nodiscard]] bool is_pomdp() const noexcept { return model.index() == 1; }

  /// R(a, s, s′, o) as written (0 where no statement covers the cell). O(#reward statements).
  [[nodiscard]] real file_reward(action_index a, state_index s, state_index next,
                                 observation_index o = cassandra_reward::any) const {
    for (auto it = rewards.rbegin(); it != rewards.rend(); ++it) {
      const auto match = [](std::uint32_t field, std::uint32_t x) {
        return field == cassandra_reward::any || x == cassandra_reward::any || field == x;
      };
      if (match(it->action, a) && match(it->state, s) && match(it->next, next) && match(it->observation, o))
        return it->value;
    }
    return 0.0;
  }
};

namespace io_detail {

class cassandra_parser {
 public:
  /// `release(p)`, when given, is called every 256 KiB with the position reached: the text before it
  /// (less a margin) is no longer needed (`mapped_text::release_before`).
  cassandra_parser(std::string_view text, std::string file, const cassandra_options& options,
                   std::function<void(const char*)> release = {})
      : text_(text), p_(text.data()), end_(text.data() + text.size()), line_start_(text.data()),
        file_(std::move(file)), options_(options), release_(std::move(release)) {}

  cassandra_model parse() {
    parse_preamble();
    if (peek_is_name("start")) parse_start();
    const char* released_at = p_;
    constexpr std::ptrdiff_t release_every = std::ptrdiff_t{256} << 10;
    while (peek().kind != tk::end) {
      parse_statement();
      if (release_ && p_ - released_at >= release_every) release_(released_at = p_);
    }
    return build();
  }

 private:
  static constexpr std::uint32_t wild = cassandra_reward::any;

  // ---------------------------------------------------------------- lexer
  enum class tk : std::uint8_t { end, colon, star, plus, minus, integer, real_number, name };
  struct token {
    tk kind = tk::end;
    std::string_view text;
    std::uint32_t line = 0;
    std::uint32_t column = 0;
  };

  static bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }

  token lex() {
    for (;;) {
      while (p_ != end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\f' || *p_ == '\v' || *p_ == '\n')) {
        if (*p_ == '\n') {
          ++line_;
          line_start_ = p_ + 1;
        }
        ++p_;
      }
      if (p_ != end_ && *p_ == '#') {
        while (p_ != end_ && *p_ != '\n') ++p_;
        continue;
      }
      break;
    }
    token t;
    t.line = line_;
    t.column = static_cast<std::uint32_t>(p_ - line_start_ + 1);
    if (p_ == end_) return t;
    const char* begin = p_;
    const char c = *p_;
    auto finish = [&](tk kind) {
      t.kind = kind;
      t.text = std::string_view(begin, static_cast<std::size_t>(p_ - begin));
      return t;
    };
    if (c == ':') return ++p_, finish(tk::colon);
    if (c == '*') return ++p_, finish(tk::star);
    if ((c == '-' || c == '+') && !(p_ + 1 != end_ && is_digit(p_[1]))) return ++p_, finish(c == '-' ? tk::minus : tk::plus);
    if (is_digit(c) || c == '-' || c == '+') {
      if (c == '-' || c == '+') ++p_;
      bool is_real = false;
      while (p_ != end_ && is_digit(*p_)) ++p_;
      if (p_ != end_ && *p_ == '.') {
        is_real = true;
        ++p_;
        while (p_ != end_ && is_digit(*p_)) ++p_;
      }
      if (p_ != end_ && (*p_ == 'e' || *p_ == 'E')) {
        const char* q = p_ + 1;
        if (q != end_ && (*q == '+' || *q == '-')) ++q;
        if (q != end_ && is_digit(*q)) {
          is_real = true;
          p_ = q;
          while (p_ != end_ && is_digit(*p_)) ++p_;
        }
      }
      if (p_ != end_ && (is_letter(*p_) || *p_ == '_' || *p_ == '.')) {
        t.text = std::string_view(begin, static_cast<std::size_t>(p_ - begin + 1));
        throw_at(t, "malformed number", "a number followed by white space", "'" + std::string(t.text) + "'",
                 "separate numbers and names by white space");
      }
      return finish(is_real ? tk::real_number : tk::integer);
    }
    if (is_letter(c)) {
      while (p_ != end_ && (is_letter(*p_) || is_digit(*p_) || *p_ == '-' || *p_ == '_')) ++p_;
      return finish(tk::name);
    }
    if (c == '.' && p_ + 1 != end_ && is_digit(p_[1]))
      throw_at(t, "malformed number", "a digit before the decimal point", "'.'",
               "write 0.5, not .5: Cassandra's format (and SARSOP) need a digit before the point");
    throw_at(t, "unexpected character", "a name, a number, ':', '*' or '#'", describe_char(c));
  }

  static std::string describe_char(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x21 && u < 0x7f) return std::string("character '") + c + "'";
    static const char* digits = "0123456789abcdef";
    return std::string("byte 0x") + digits[u >> 4] + digits[u & 15];
  }

  const token& peek() {
    if (!has_look_) {
      look_ = lex();
      has_look_ = true;
    }
    return look_;
  }
  token next() {
    peek();
    has_look_ = false;
    return look_;
  }
  bool peek_is_name(std::string_view word) {
    const token& t = peek();
    return t.kind == tk::name && t.text == word;
  }
  bool peek_is_number() {
    const tk k = peek().kind;
    return k == tk::integer || k == tk::real_number || k == tk::plus || k == tk::minus;
  }

  // ---------------------------------------------------------------- errors
  static std::string describe(const token& t) {
    switch (t.kind) {
      case tk::end: return "end of file";
      case tk::colon: return "':'";
      case tk::star: return "'*'";
      case tk::plus: return "'+'";
      case tk::minus: return "'-'";
      case tk::integer:
      case tk::real_number: return "number " + shorten(t.text);
      case tk::name: return "'" + shorten(t.text) + "'";
    }
    return "?";
  }
  static std::string shorten(std::string_view s) {
    return s.size() <= 40 ? std::string(s) : std::string(s.substr(0, 37)) + "...";
  }

  [[noreturn]] void throw_at(const token& t, std::string message, std::string expected, std::string found,
                             std::string hint = {}) const {
    throw error({.message = std::move(message), .where = {.file = file_, .line = t.line, .column = t.column},
                 .expected = std::move(expected), .found = std::move(found), .hint = std::move(hint)});
  }
  [[noreturn]] void fail(const token& t, std::string message, std::string expected, std::string hint = {}) const {
    throw_at(t, std::move(message), std::move(expected), describe(t), std::move(hint));
  }
  [[noreturn]] void fail_line(std::size_t line, std::string message, std::string expected, std::string found,
                              std::string hint = {}) const {
    throw error({.message = std::move(message), .where = {.file = file_, .line = line},
                 .expected = std::move(expected), .found = std::move(found), .hint = std::move(hint)});
  }

  void warn(std::string text) {
    std::string full = file_.empty() ? text : file_ + ": warning: " + text;
    if (options_.on_warning) options_.on_warning(full);
    warnings_.push_back(std::move(full));
  }

  token expect_colon(const char* after) {
    token t = next();
    if (t.kind != tk::colon)
      fail(t, std::string("missing ':' after '") + after + "'", "':'", std::string("write '") + after + ": ...'");
    return t;
  }

  // ---------------------------------------------------------------- numbers
  /// A (signed) number; `what` names it in errors.
  real parse_number(const char* what) {
    token t = next();
    std::string_view text = t.text;
    bool negative = false;
    if (t.kind == tk::plus || t.kind == tk::minus) {
      negative = t.kind == tk::minus;
      const token sign = t;
      t = next();
      if (t.kind != tk::integer && t.kind != tk::real_number) fail(t, std::string("expected ") + what + " after the sign", "a number");
      if (t.text.front() == '-' || t.text.front() == '+') fail(t, "two signs in a number", "one sign at most");
      (void)sign;
      text = t.text;
    } else if (t.kind != tk::integer && t.kind != tk::real_number) {
      fail(t, std::string("expected ") + what, "a number");
    }
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    real value = 0.0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(value))
      fail(t, "number out of range", "a finite double-precision number");
    return negative ? -value : value;
  }

  real parse_probability(const char* what) {
    const token at = peek();
    const real p = parse_number(what);
    if (!(p >= 0.0 && p <= 1.0))
      throw_at(at, std::string("invalid ") + what, "a probability in [0, 1]", io_detail::format_real(p));
    return p;
  }

  /// A non-negative integer count (states: N etc.).
  std::uint64_t parse_count(const token& t) {
    std::uint64_t n = 0;
    const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), n);
    if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
      fail(t, t.text.front() == '-' || t.text.front() == '+' ? "signed number where a count or index is expected"
                                                           : "number too large",
           "a non-negative integer below 2^32");
    return n;
  }

  /// Exactly `count` numbers (probabilities when `probabilities`), as the row or matrix of `statement`.
  std::vector<real> parse_values(std::size_t count, bool probabilities, const std::string& statement,
                                 const token& at) {
    std::vector<real> values;
    values.reserve(std::min<std::size_t>(count, 1u << 16));
    while (values.size() < count && peek_is_number())
      values.push_back(probabilities ? parse_probability("probability") : parse_number("value"));
    if (values.size() < count) {
      const token t = peek();
      throw_at(t, statement + " (line " + std::to_string(at.line) + ") has too few values",
               std::to_string(count) + (probabilities ? " probabilities" : " values"),
               std::to_string(values.size()) + " then " + describe(t),
               count_hint());
    }
    if (peek_is_number()) {
      const token t = peek();
      throw_at(t, statement + " (line " + std::to_string(at.line) + ") has too many values",
               std::to_string(count) + (probabilities ? " probabilities" : " values") + ", then a new statement",
               "another " + describe(t), count_hint());
    }
    return values;
  }
  std::string count_hint() const {
    return "a row has one value per " + std::string(has_obs_ ? "state or observation" : "state") + " (|S| = " +
           std::to_string(num_states_) + (has_obs_ ? ", |O| = " + std::to_string(num_obs_) : std::string()) +
           "), a matrix one row per state";
  }

  // ---------------------------------------------------------------- names
  enum class space : std::uint8_t { states, actions, observations };
  struct name_table {
    std::uint32_t count = 0;
    bool given = false;
    std::size_t line = 0;
    std::vector<std::string> names;
    std::unordered_map<std::string_view, std::uint32_t> index;
  };
  name_table& table_of(space s) { return s == space::states ? states_ : s == space::actions ? actions_ : obs_; }
  static const char* singular(space s) {
    return s == space::states ? "state" : s == space::actions ? "action" : "observation";
  }

  static bool is_statement_keyword(std::string_view w) {
    return w == "T" || w == "O" || w == "R" || w == "discount" || w == "values" || w == "states" ||
           w == "actions" || w == "observations" || w == "start";
  }
  static bool is_reserved(std::string_view w) {
    return is_statement_keyword(w) || w == "reward" || w == "cost" || w == "uniform" || w == "identity" ||
           w == "reset" || w == "include" || w == "exclude";
  }

  /// A reference to a state, action or observation: a name, an index or '*'.
  std::uint32_t parse_ref(space sp, const char* statement) {
    const token t = next();
    name_table& table = table_of(sp);
    if (t.kind == tk::star) return wild;
    if (t.kind == tk::integer) {
      const std::uint64_t i = parse_count(t);
      if (i >= table.count)
        fail(t, std::string(singular(sp)) + " index out of range in " + statement,
             "an index below " + std::to_string(table.count) + (table.names.empty() ? "" : " or a name"),
             std::string("indices count from 0"));
      return static_cast<std::uint32_t>(i);
    }
    if (t.kind == tk::name && !is_reserved(t.text)) {
      const auto it = table.index.find(t.text);
      if (it == table.index.end())
        fail(t, std::string("unknown ") + singular(sp) + " in " + statement,
             table.names.empty() ? std::string("an index below ") + std::to_string(table.count) + " ('" +
                                       singular(sp) + "s: " + std::to_string(table.count) + "' names none)"
                                 : std::string("one of the ") + singular(sp) + " names declared on line " +
                                       std::to_string(table.line));
      return it->second;
    }
    fail(t, std::string("expected a ") + singular(sp) + " in " + statement,
         std::string("a ") + singular(sp) + " name, index or '*'");
  }

  // ---------------------------------------------------------------- preamble
  void parse_preamble() {
    for (;;) {
      const token t = peek();
      if (t.kind != tk::name) break;
      if (t.text == "discount") {
        next();
        expect_colon("discount");
        if (discount_line_ != 0)
          fail(t, "discount given twice", "one 'discount:'", "the first is on line " + std::to_string(discount_line_));
        discount_line_ = t.line;
        const token v = peek();
        discount_ = parse_number("the discount");
        if (!(discount_ > 0.0 && discount_ <= 1.0))
          throw_at(v, "invalid discount", "a value in (0, 1]", io_detail::format_real(discount_));
      } else if (t.text == "values") {
        next();
        expect_colon("values");
        if (values_line_ != 0)
          fail(t, "values given twice", "one 'values:'", "the first is on line " + std::to_string(values_line_));
        values_line_ = t.line;
        const token v = next();
        if (v.kind == tk::name && v.text == "reward") {
          costs_ = false;
        } else if (v.kind == tk::name && v.text == "cost") {
          costs_ = true;
        } else {
          std::string hint;
          if (v.kind == tk::name && (v.text == "rewards" || v.text == "costs"))
            hint = std::string("the keyword is singular: write 'values: ") + (v.text == "rewards" ? "reward" : "cost") +
                   "' (SARSOP rejects '" + std::string(v.text) + "' too)";
          fail(v, "invalid values type", "'reward' or 'cost'", hint);
        }
      } else if (t.text == "states" || t.text == "actions" || t.text == "observations") {
        parse_space(t.text == "states" ? space::states : t.text == "actions" ? space::actions : space::observations);
      } else {
        break;
      }
    }
    const token t = peek();
    if (t.kind != tk::end && !(t.kind == tk::name && (t.text == "T" || t.text == "O" || t.text == "R" || t.text == "start")))
      fail(t, "unexpected token in the preamble",
           "'discount:', 'values:', 'states:', 'actions:', 'observations:', 'start:' or a T:/O:/R: statement");
    if (!states_.given) fail(t, "no 'states:' in the preamble", "'states: N' or a list of state names");
    if (!actions_.given) fail(t, "no 'actions:' in the preamble", "'actions: N' or a list of action names");
    has_obs_ = obs_.given;
    num_states_ = states_.count;
    num_actions_ = actions_.count;
    num_obs_ = has_obs_ ? obs_.count : 1;
    const std::size_t rows = std::size_t{num_states_} * num_actions_;
    const std::size_t obs_cells = std::size_t{num_obs_};
    if (rows > options_.max_entries || obs_cells > options_.max_entries)
      throw_at(t, "model too large for the reader's limit",
               "|S|·|A| at most " + std::to_string(options_.max_entries) + " (cassandra_options::max_entries)",
               "|S|·|A| = " + std::to_string(rows), "raise cassandra_options::max_entries if the model is genuine");
    if (discount_line_ == 0) {
      discount_ = 1.0;
      warn("no 'discount:' line; using discount 1 (undiscounted)");
    }
    transitions_.clear_at.assign(rows, 0);
    transitions_.row_line.assign(rows, 0);
    if (has_obs_) {
      observations_.clear_at.assign(std::size_t{num_actions_} * num_states_, 0);
      observations_.row_line.assign(std::size_t{num_actions_} * num_states_, 0);
    }
  }

  void parse_space(space sp) {
    const token key = next();
    expect_colon(std::string(key.text).c_str());
    name_table& table = table_of(sp);
    if (table.given)
      fail(key, std::string(key.text) + " given twice", std::string("one '") + std::string(key.text) + ":'",
           "the first is on line " + std::to_string(table.line));
    table.given = true;
    table.line = key.line;
    const token first = peek();
    if (first.kind == tk::integer) {
      next();
      const std::uint64_t n = parse_count(first);
      if (n == 0) fail(first, std::string("no ") + singular(sp) + "s", std::string("at least one ") + singular(sp));
      if (n > options_.max_entries || n >= wild)
        fail(first, std::string("too many ") + singular(sp) + "s for the reader's limit",
             "at most " + std::to_string(std::min<std::size_t>(options_.max_entries, wild - 1)) +
                 " (cassandra_options::max_entries)");
      table.count = static_cast<std::uint32_t>(n);
      return;
    }
    while (peek().kind == tk::name && !is_statement_keyword(peek().text)) {
      const token t = next();
      if (is_reserved(t.text))
        fail(t, std::string("reserved word used as a ") + singular(sp) + " name", "a name that is not a keyword",
             "rename it (e.g. '" + std::string(t.text) + "-1')");
      if (table.names.size() >= options_.max_entries)
        fail(t, std::string("too many ") + singular(sp) + " names", "at most " + std::to_string(options_.max_entries));
      table.names.emplace_back(t.text);
    }
    if (table.names.empty())
      fail(peek(), std::string("expected the ") + singular(sp) + "s", std::string("a number of ") + singular(sp) +
                                                                         "s or a list of names after '" +
                                                                         std::string(key.text) + ":'");
    table.count = static_cast<std::uint32_t>(table.names.size());
    table.index.reserve(table.names.size());
    for (std::uint32_t i = 0; i < table.count; ++i) {
      const auto [it, inserted] = table.index.emplace(std::string_view(table.names[i]), i);
      if (!inserted)
        fail_line(key.line, std::string("duplicate ") + singular(sp) + " name", "distinct names",
                  "'" + table.names[i] + "' twice", "each name may appear once in the list");
    }
  }

  // ---------------------------------------------------------------- start
  void parse_start() {
    const token key = next();
    start_line_ = key.line;
    const token t = next();
    const std::uint32_t n = num_states_;
    if (t.kind == tk::name && (t.text == "include" || t.text == "exclude")) {
      const bool include = t.text == "include";
      expect_colon(include ? "start include" : "start exclude");
      std::vector<char> listed(n, 0);
      std::size_t count = 0;
      while (peek().kind == tk::integer || (peek().kind == tk::name && !is_statement_keyword(peek().text))) {
        const std::uint32_t s = parse_ref(space::states, "the start state list");
        if (!listed[s]) listed[s] = 1, ++count;
      }
      if (count == 0)
        fail(peek(), std::string("empty start ") + (include ? "include" : "exclude") + " list",
             "one or more state names or indices");
      if (!include && count == n) fail_line(key.line, "'start exclude:' excludes every state", "at least one state left", std::to_string(n) + " of " + std::to_string(n) + " excluded");
      const std::size_t support = include ? count : n - count;
      for (std::uint32_t s = 0; s < n; ++s)
        if ((listed[s] != 0) == include) start_.add(s, 1.0 / static_cast<real>(support));
      return;
    }
    if (t.kind != tk::colon) fail(t, "missing ':' after 'start'", "':', 'include:' or 'exclude:'");
    const token v = peek();
    if (v.kind == tk::name && v.text == "uniform") {
      next();
      start_ = sparse_distribution::uniform(n);
      return;
    }
    if (v.kind == tk::name && !is_reserved(v.text)) {
      const std::uint32_t s = parse_ref(space::states, "the start state");
      const token after = peek();
      if (after.kind == tk::name && !is_statement_keyword(after.text))
        fail(after, "more than one state after 'start:'", "a single state name, 'uniform' or |S| probabilities",
             "for a uniform start over several states write 'start include: " + std::string(v.text) + " " +
                 std::string(after.text) + " ...'");
      start_ = sparse_distribution::point(s);
      return;
    }
    if (v.kind == tk::integer && n > 1) {
      // One integer then no further number: Cassandra's `start: 5`, the index of the start state.
      next();
      if (!peek_is_number()) {
        const std::uint64_t s = parse_count(v);
        if (s >= n)
          fail(v, "start state index out of range", "an index below " + std::to_string(n));
        start_ = sparse_distribution::point(static_cast<std::uint32_t>(s));
        return;
      }
      std::vector<real> values;
      values.push_back(static_cast<real>(parse_count(v)));
      if (values.back() > 1.0) throw_at(v, "invalid start probability", "a probability in [0, 1]", std::string(v.text));
      while (values.size() < n && peek_is_number()) values.push_back(parse_probability("start probability"));
      finish_start_vector(values, key, n);
      return;
    }
    if (!peek_is_number())
      fail(v, "expected the start belief", "'uniform', a state, or " + std::to_string(n) + " probabilities");
    std::vector<real> values;
    values.reserve(std::min<std::size_t>(n, 1u << 16));
    while (values.size() < n && peek_is_number()) values.push_back(parse_probability("start probability"));
    finish_start_vector(values, key, n);
  }

  void finish_start_vector(std::vector<real>& values, const token& key, std::uint32_t n) {
    if (values.size() < n)
      throw_at(peek(), "the start belief has too few probabilities", std::to_string(n) + " probabilities (|S|)",
               std::to_string(values.size()) + " then " + describe(peek()));
    if (peek_is_number())
      throw_at(peek(), "the start belief has too many probabilities", std::to_string(n) + " probabilities (|S|)",
               "another " + describe(peek()));
    real sum = 0.0;
    for (real p : values) sum += p;
    if (!(std::abs(sum - 1.0) <= options_.tolerance))
      fail_line(key.line, "the start belief does not sum to one", "a sum of 1 within " + io_detail::format_real(options_.tolerance),
                "sum " + io_detail::format_real(sum), "raise cassandra_options::tolerance only if the rounding is intended");
    start_ = sparse_distribution::from_dense(values);
    if (std::abs(sum - 1.0) > 1e-12 && options_.renormalise) {
      start_.normalise();
      warn("line " + std::to_string(key.line) + ": the start belief sums to " + io_detail::format_real(sum) +
           "; renormalised to one (SARSOP stops with 'min_ratio > 1' on such beliefs)");
    }
  }

  // ---------------------------------------------------------------- statements
  struct entry {  // 16 bytes: the log is the reader's main memory cost beyond the model
    std::uint32_t row;
    std::uint32_t column;
    real value;
  };
  struct table_log {
    std::vector<entry> log;
    std::vector<std::size_t> clear_at;    ///< per row: entries before this log position no longer count
    std::vector<std::uint32_t> row_line;  ///< per row: the last line of a statement that set it (for errors)
  };

  void charge(std::size_t n, const token& at) {
    cells_ += n;
    if (cells_ > options_.max_entries || n > options_.max_entries)
      fail(at, "the file expands to more table cells than the reader's limit",
           "at most " + std::to_string(options_.max_entries) + " cells (cassandra_options::max_entries)",
           "raise cassandra_options::max_entries if the model is genuine");
  }

  struct range {
    std::uint32_t first, last;  // [first, last)
    [[nodiscard]] std::size_t size() const { return last - first; }
  };
  static range span_of(std::uint32_t ref, std::uint32_t count) {
    return ref == wild ? range{0, count} : range{ref, ref + 1};
  }

  std::string label(space sp, std::uint32_t i) {
    const name_table& t = table_of(sp);
    if (i == wild) return "*";
    return t.names.empty() ? std::to_string(i) : "'" + t.names[i] + "'";
  }

  void parse_statement() {
    const token key = next();
    if (key.kind != tk::name || !(key.text == "T" || key.text == "O" || key.text == "R")) {
      std::string hint;
      if (key.kind == tk::name && (key.text == "discount" || key.text == "values" || key.text == "states" ||
                                   key.text == "actions" || key.text == "observations" || key.text == "start"))
        hint = "the preamble and 'start' must come before the first T:, O: or R: statement";
      else if (key.kind == tk::integer || key.kind == tk::real_number)
        hint = "a statement has more values than it needs, or a row is in the wrong form";
      fail(key, "expected a statement", "'T:', 'O:' or 'R:'", hint);
    }
    expect_colon(key.text == "T" ? "T" : key.text == "O" ? "O" : "R");
    if (key.text == "T") parse_transition(key);
    else if (key.text == "O") parse_observation(key);
    else parse_reward(key);
  }

  void set_entry(table_log& t, std::uint32_t row, std::uint32_t column, real value, std::uint32_t line) {
    t.log.push_back({row, column, value});
    t.row_line[row] = line;
  }
  void clear_row(table_log& t, std::uint32_t row) { t.clear_at[row] = t.log.size(); }

  void parse_transition(const token& key) {
    const std::uint32_t a = parse_ref(space::actions, "a T: statement");
    const range as = span_of(a, num_actions_);
    const std::uint32_t n = num_states_;
    auto row_of = [&](std::uint32_t act, std::uint32_t s) { return s * num_actions_ + act; };
    if (peek().kind == tk::colon) {
      next();
      const std::uint32_t s = parse_ref(space::states, "a T: statement");
      const range ss = span_of(s, n);
      if (peek().kind == tk::colon) {
        next();
        const std::uint32_t s2 = parse_ref(space::states, "a T: statement");
        const real p = parse_probability("transition probability");
        const bool clears = s2 == wild && p == 0.0;
        charge(as.size() * ss.size() * (s2 == wild && !clears ? n : 1), key);
        for (std::uint32_t x = as.first; x < as.last; ++x)
          for (std::uint32_t y = ss.first; y < ss.last; ++y) {
            const std::uint32_t row = row_of(x, y);
            if (clears) clear_row(transitions_, row);
            else if (s2 == wild) for (std::uint32_t z = 0; z < n; ++z) set_entry(transitions_, row, z, p, key.line);
            else set_entry(transitions_, row, s2, p, key.line);
          }
        return;
      }
      // A row: uniform, reset or |S| probabilities.
      const token v = peek();
      std::vector<real> values;
      std::vector<weighted_index> sparse;
      if (v.kind == tk::name && v.text == "uniform") {
        next();
        charge(as.size() * ss.size() * (n + 1), key);
        for (std::uint32_t z = 0; z < n; ++z) sparse.push_back({z, 1.0 / n});
      } else if (v.kind == tk::name && v.text == "reset") {
        next();
        const sparse_distribution& b = start_or_uniform();
        charge(as.size() * ss.size() * (b.size() + 1), key);
        for (auto e : b) sparse.push_back(e);
      } else if (peek_is_number()) {
        values = parse_values(n, true, "the T: row for action " + label(space::actions, a) + ", state " +
                                          label(space::states, s), key);
        for (std::uint32_t z = 0; z < n; ++z)
          if (values[z] != 0.0) sparse.push_back({z, values[z]});
        charge(as.size() * ss.size() * (sparse.size() + 1), key);
      } else {
        fail(v, "expected a T: row", "'uniform', 'reset' or " + std::to_string(n) + " probabilities");
      }
      for (std::uint32_t x = as.first; x < as.last; ++x)
        for (std::uint32_t y = ss.first; y < ss.last; ++y) {
          const std::uint32_t row = row_of(x, y);
          clear_row(transitions_, row);
          for (auto [z, p] : sparse) set_entry(transitions_, row, z, p, key.line);
        }
      return;
    }
    // A matrix: uniform, identity or |S|·|S| probabilities.
    const token v = peek();
    if (v.kind == tk::name && (v.text == "uniform" || v.text == "identity")) {
      next();
      const bool uniform = v.text == "uniform";
      charge(as.size() * std::size_t{n} * (uniform ? n + 1 : 2), key);
      for (std::uint32_t x = as.first; x < as.last; ++x)
        for (std::uint32_t y = 0; y < n; ++y) {
          const std::uint32_t row = row_of(x, y);
          clear_row(transitions_, row);
          if (uniform) for (std::uint32_t z = 0; z < n; ++z) set_entry(transitions_, row, z, 1.0 / n, key.line);
          else set_entry(transitions_, row, y, 1.0, key.line);
        }
      return;
    }
    if (!peek_is_number())
      fail(v, "expected a T: matrix", "'uniform', 'identity' or " + std::to_string(n) + "x" + std::to_string(n) + " probabilities",
           "for a single entry write 'T: a : s : s' p', for a row 'T: a : s' then the row");
    charge(std::size_t{n} * n, key);
    const std::vector<real> values =
        parse_values(std::size_t{n} * n, true, "the T: matrix for action " + label(space::actions, a), key);
    for (std::uint32_t x = as.first; x < as.last; ++x)
      for (std::uint32_t y = 0; y < n; ++y) {
        const std::uint32_t row = row_of(x, y);
        clear_row(transitions_, row);
        for (std::uint32_t z = 0; z < n; ++z)
          if (values[std::size_t{y} * n + z] != 0.0) set_entry(transitions_, row, z, values[std::size_t{y} * n + z], key.line);
      }
    if (as.size() > 1) charge((as.size() - 1) * std::size_t{n} * n, key);
  }

  const sparse_distribution& start_or_uniform() {
    if (start_.empty()) start_ = sparse_distribution::uniform(num_states_);
    return start_;
  }

  void parse_observation(const token& key) {
    if (!has_obs_)
      fail(key, "O: statement in a file without observations", "T: or R: statements",
           "declare 'observations:' in the preamble for a POMDP; an MDP has no O:");
    const std::uint32_t a = parse_ref(space::actions, "an O: statement");
    const range as = span_of(a, num_actions_);
    const std::uint32_t n = num_states_, m = num_obs_;
    auto row_of = [&](std::uint32_t act, std::uint32_t s2) { return act * n + s2; };
    if (peek().kind == tk::colon) {
      next();
      const std::uint32_t s2 = parse_ref(space::states, "an O: statement");
      const range ss = span_of(s2, n);
      if (peek().kind == tk::colon) {
        next();
        const std::uint32_t o = parse_ref(space::observations, "an O: statement");
        const real p = parse_probability("observation probability");
        const bool clears = o == wild && p == 0.0;
        charge(as.size() * ss.size() * (o == wild && !clears ? m : 1), key);
        for (std::uint32_t x = as.first; x < as.last; ++x)
          for (std::uint32_t y = ss.first; y < ss.last; ++y) {
            const std::uint32_t row = row_of(x, y);
            if (clears) clear_row(observations_, row);
            else if (o == wild) for (std::uint32_t z = 0; z < m; ++z) set_entry(observations_, row, z, p, key.line);
            else set_entry(observations_, row, o, p, key.line);
          }
        return;
      }
      const token v = peek();
      std::vector<weighted_index> sparse;
      if (v.kind == tk::name && v.text == "uniform") {
        next();
        for (std::uint32_t z = 0; z < m; ++z) sparse.push_back({z, 1.0 / m});
      } else if (peek_is_number()) {
        const auto values = parse_values(m, true, "the O: row for action " + label(space::actions, a) +
                                                      ", next state " + label(space::states, s2), key);
        for (std::uint32_t z = 0; z < m; ++z)
          if (values[z] != 0.0) sparse.push_back({z, values[z]});
      } else {
        fail(v, "expected an O: row", "'uniform' or " + std::to_string(m) + " probabilities",
             v.kind == tk::name && v.text == "reset" ? "'reset' applies to T: rows only" : "");
      }
      charge(as.size() * ss.size() * (sparse.size() + 1), key);
      for (std::uint32_t x = as.first; x < as.last; ++x)
        for (std::uint32_t y = ss.first; y < ss.last; ++y) {
          const std::uint32_t row = row_of(x, y);
          clear_row(observations_, row);
          for (auto [z, p] : sparse) set_entry(observations_, row, z, p, key.line);
        }
      return;
    }
    const token v = peek();
    std::vector<real> values;
    const bool uniform = v.kind == tk::name && v.text == "uniform";
    if (uniform) {
      next();
      charge(as.size() * std::size_t{n} * (m + 1), key);
    } else if (peek_is_number()) {
      charge(std::size_t{n} * m, key);
      values = parse_values(std::size_t{n} * m, true, "the O: matrix for action " + label(space::actions, a), key);
      if (as.size() > 1) charge((as.size() - 1) * std::size_t{n} * m, key);
    } else {
      fail(v, "expected an O: matrix", "'uniform' or " + std::to_string(n) + "x" + std::to_string(m) + " probabilities",
           v.kind == tk::name && v.text == "identity" ? "'identity' applies to T: matrices only"
                                                      : "for a single entry write 'O: a : s' : o p'");
    }
    for (std::uint32_t x = as.first; x < as.last; ++x)
      for (std::uint32_t y = 0; y < n; ++y) {
        const std::uint32_t row = row_of(x, y);
        clear_row(observations_, row);
        for (std::uint32_t z = 0; z < m; ++z) {
          const real p = uniform ? 1.0 / m : values[std::size_t{y} * m + z];
          if (p != 0.0) set_entry(observations_, row, z, p, key.line);
        }
      }
  }

  void parse_reward(const token& key) {
    const std::uint32_t a = parse_ref(space::actions, "a R: statement");
    if (peek().kind != tk::colon)
      fail(peek(), "missing ':' after the action of an R: statement", "':' and a state",
           "R: needs at least 'R: a : s' before its values");
    next();
    const std::uint32_t s = parse_ref(space::states, "a R: statement");
    const std::uint32_t n = num_states_, m = has_obs_ ? num_obs_ : 1;
    auto add = [&](std::uint32_t s2, std::uint32_t o, real v) {
      rewards_.push_back({a, s, s2, o, costs_ ? -v : v, key.line});
    };
    if (peek().kind == tk::colon) {
      next();
      const std::uint32_t s2 = parse_ref(space::states, "a R: statement");
      if (peek().kind == tk::colon) {
        next();
        const token ot = peek();
        std::uint32_t o = wild;
        if (has_obs_) {
          o = parse_ref(space::observations, "a R: statement");
        } else if (ot.kind == tk::star) {
          next();
        } else {
          fail(ot, "observation given in R: of a file without observations", "'*'", "an MDP's R: is 'R: a : s : s' v'");
        }
        charge(1, key);
        add(s2, o, parse_number("a reward value"));
        return;
      }
      if (!peek_is_number())
        fail(peek(), "expected an R: value", has_obs_ ? "':' and an observation, or " + std::to_string(m) + " values" : std::string("a value"));
      charge(m, key);
      const auto values = parse_values(m, false, "the R: row for action " + label(space::actions, a) + ", state " +
                                                     label(space::states, s) + ", next state " + label(space::states, s2), key);
      for (std::uint32_t z = 0; z < m; ++z) add(s2, has_obs_ ? z : wild, values[z]);
      return;
    }
    if (!peek_is_number())
      fail(peek(), "expected an R: matrix", "':' and a next state, or " + std::to_string(n) + "x" + std::to_string(m) + " values");
    charge(std::size_t{n} * m, key);
    const auto values = parse_values(std::size_t{n} * m, false, "the R: matrix for action " + label(space::actions, a) +
                                                                    ", state " + label(space::states, s), key);
    for (std::uint32_t y = 0; y < n; ++y)
      for (std::uint32_t z = 0; z < m; ++z) add(y, has_obs_ ? z : wild, values[std::size_t{y} * m + z]);
  }

  // ---------------------------------------------------------------- build
  struct packed {
    std::vector<nnz_index> offsets;
    std::vector<std::uint32_t> columns;
    std::vector<real> values;
    std::vector<std::uint32_t> row_line;  ///< line of the last statement that set the row, 0 if none
  };

  static packed pack(table_log& t, std::size_t rows) {
    packed out;
    out.offsets.assign(rows + 1, 0);
    for (std::size_t k = 0; k < t.log.size(); ++k) {
      const auto& e = t.log[k];
      if (k >= t.clear_at[e.row]) ++out.offsets[e.row + 1];
    }
    for (std::size_t r = 0; r < rows; ++r) out.offsets[r + 1] += out.offsets[r];
    std::vector<nnz_index> cursor(out.offsets.begin(), out.offsets.end() - 1);
    struct cell {
      std::uint32_t column;
      real value;
    };
    std::vector<cell> cells(out.offsets[rows]);
    for (std::size_t k = 0; k < t.log.size(); ++k) {
      const auto& e = t.log[k];
      if (k >= t.clear_at[e.row]) cells[cursor[e.row]++] = {e.column, e.value};
    }
    t.log.clear();
    t.log.shrink_to_fit();
    t.clear_at.clear();
    t.clear_at.shrink_to_fit();
    out.row_line = std::move(t.row_line);
    out.columns.reserve(cells.size());
    out.values.reserve(cells.size());
    for (std::size_t r = 0; r < rows; ++r) {
      auto first = cells.begin() + static_cast<std::ptrdiff_t>(out.offsets[r]);
      auto last = cells.begin() + static_cast<std::ptrdiff_t>(out.offsets[r + 1]);
      out.offsets[r] = out.columns.size();
      if (first == last) continue;
      bool sorted = true;
      for (auto it = first + 1; it != last; ++it)
        if (it->column <= (it - 1)->column) {
          sorted = false;
          break;
        }
      // Stable: among assignments to one cell the latest stays last, and the latest holds.
      if (!sorted) std::stable_sort(first, last, [](const cell& x, const cell& y) { return x.column < y.column; });
      for (auto it = first; it != last; ++it) {
        if (it + 1 != last && (it + 1)->column == it->column) continue;
        if (it->value != 0.0) {
          out.columns.push_back(it->column);
          out.values.push_back(it->value);
        }
      }
    }
    out.offsets[rows] = out.columns.size();
    return out;
  }

  /// Checks (and renormalises) every row; `describe_row(r)` names row r in errors.
  template <class Describe>
  void check_rows(packed& t, const char* table, Describe&& describe_row) {
    std::size_t renormalised = 0;
    real worst = 0.0;
    const std::size_t rows = t.offsets.size() - 1;
    for (std::size_t r = 0; r < rows; ++r) {
      real sum = 0.0;
      for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) sum += t.values[k];
      const real deviation = std::abs(sum - 1.0);
      if (!(deviation <= options_.tolerance)) {
        if (t.offsets[r] == t.offsets[r + 1])
          fail_line(0, std::string("no ") + table + " probabilities for " + describe_row(r),
                    "a distribution summing to 1", "no non-zero entry",
                    std::string("give the row with ") + (table[0] == 'O' ? "an " : "a ") + table +
                        ": statement, or cover it with a '*' wildcard");
        fail_line(t.row_line[r], std::string(table) + " probabilities of " + describe_row(r) + " do not sum to one",
                  "a sum of 1 within " + io_detail::format_real(options_.tolerance), "sum " + io_detail::format_real(sum),
                  "the line is that of the last statement setting this row; later statements override earlier ones");
      }
      if (deviation > 1e-12 && options_.renormalise) {
        for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) t.values[k] /= sum;
        ++renormalised;
        worst = std::max(worst, deviation);
      }
    }
    if (renormalised != 0)
      warn("renormalised " + std::to_string(renormalised) + " " + table + " row" + (renormalised == 1 ? "" : "s") +
           " whose sums differed from one by up to " + io_detail::format_real(worst) + " (within the tolerance " +
           io_detail::format_real(options_.tolerance) + ")");
  }

  struct reward_key {
    std::uint32_t a, s, s2, o;
    friend bool operator==(const reward_key&, const reward_key&) = default;
  };
  struct reward_key_hash {
    std::size_t operator()(const reward_key& k) const noexcept {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (std::uint32_t x : {k.a, k.s, k.s2, k.o}) h = (h ^ x) * 0x100000001b3ull + (h >> 29);
      return static_cast<std::size_t>(h);
    }
  };

  /// R(s, a) for every row: the expectation of the file's R(a, s, s′, o) under T and O.
  std::vector<real> expected_rewards(const packed& t, const packed* o) {
    const std::size_t rows = std::size_t{num_states_} * num_actions_;
    std::vector<real> out(rows, 0.0);
    if (rewards_.empty()) return out;
    // Index the statements by which fields they fix: the latest statement of each key holds,
    // and a cell's value is that of the latest statement over all masks that match it.
    std::array<std::unordered_map<reward_key, std::pair<real, std::uint32_t>, reward_key_hash>, 16> maps;
    std::array<bool, 16> used{};
    bool needs_next = false, needs_obs = false;
    for (std::uint32_t k = 0; k < rewards_.size(); ++k) {
      const auto& r = rewards_[k];
      const unsigned mask = (r.action != wild ? 8u : 0u) | (r.state != wild ? 4u : 0u) | (r.next != wild ? 2u : 0u) |
                            (r.observation != wild ? 1u : 0u);
      used[mask] = true;
      needs_next |= (mask & 2u) != 0;
      needs_obs |= (mask & 1u) != 0;
      maps[mask][{r.action == wild ? 0 : r.action, r.state == wild ? 0 : r.state, r.next == wild ? 0 : r.next,
                  r.observation == wild ? 0 : r.observation}] = {r.value, k};
    }
    std::vector<unsigned> masks;
    for (unsigned m = 0; m < 16; ++m)
      if (used[m]) masks.push_back(m);
    auto lookup = [&](std::uint32_t a, std::uint32_t s, std::uint32_t s2, std::uint32_t ob) {
      real value = 0.0;
      std::int64_t best = -1;
      for (unsigned m : masks) {
        const reward_key key{(m & 8u) ? a : 0, (m & 4u) ? s : 0, (m & 2u) ? s2 : 0, (m & 1u) ? ob : 0};
        const auto it = maps[m].find(key);
        if (it != maps[m].end() && static_cast<std::int64_t>(it->second.second) > best)
          best = it->second.second, value = it->second.first;
      }
      return value;
    };
    if (needs_obs && o != nullptr) {
      // Work bound: one lookup per (T entry, O entry) pair.
      std::size_t work = 0;
      for (std::uint32_t s = 0; s < num_states_; ++s)
        for (std::uint32_t a = 0; a < num_actions_; ++a) {
          const std::size_t r = std::size_t{s} * num_actions_ + a;
          for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) {
            const std::size_t orow = std::size_t{a} * num_states_ + t.columns[k];
            work += o->offsets[orow + 1] - o->offsets[orow];
          }
        }
      if (work > 4 * options_.max_entries)
        fail_line(0, "observation-dependent rewards need too many evaluations for the reader's limit",
                  "at most " + std::to_string(4 * options_.max_entries) + " (T, O) entry pairs",
                  std::to_string(work), "raise cassandra_options::max_entries if the model is genuine");
    }
    for (std::uint32_t s = 0; s < num_states_; ++s)
      for (std::uint32_t a = 0; a < num_actions_; ++a) {
        const std::size_t r = std::size_t{s} * num_actions_ + a;
        if (!needs_next && !needs_obs) {
          out[r] = lookup(a, s, 0, 0);
          continue;
        }
        real total = 0.0;
        for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) {
          const std::uint32_t s2 = t.columns[k];
          real inner = 0.0;
          if (needs_obs && o != nullptr) {
            const std::size_t orow = std::size_t{a} * num_states_ + s2;
            real mass = 0.0;
            for (nnz_index j = o->offsets[orow]; j < o->offsets[orow + 1]; ++j) {
              inner += o->values[j] * lookup(a, s, s2, o->columns[j]);
              mass += o->values[j];
            }
            if (mass > 0.0) inner /= mass;
          } else {
            inner = lookup(a, s, s2, 0);
          }
          total += t.values[k] * inner;
        }
        out[r] = total;
      }
    return out;
  }

  cassandra_model build() {
    const std::uint32_t n = num_states_, na = num_actions_;
    packed t = pack(transitions_, std::size_t{n} * na);
    check_rows(t, "T", [&](std::size_t r) {
      return "action " + label(space::actions, static_cast<std::uint32_t>(r % na)) + ", state " +
             label(space::states, static_cast<std::uint32_t>(r / na));
    });
    std::optional<packed> o;
    if (has_obs_) {
      o = pack(observations_, std::size_t{na} * n);
      check_rows(*o, "O", [&](std::size_t r) {
        return "action " + label(space::actions, static_cast<std::uint32_t>(r / n)) + ", next state " +
               label(space::states, static_cast<std::uint32_t>(r % n));
      });
    }
    std::vector<real> rewards = expected_rewards(t, o ? &*o : nullptr);
    model_metadata meta;
    meta.state_names = states_.names;
    meta.action_names = actions_.names;
    if (has_obs_) meta.observation_names = obs_.names;
    meta.rewards_were_costs = costs_;
    meta.source = file_;
    sparse_distribution start = start_.empty() ? sparse_distribution::uniform(n) : std::move(start_);
    sparse_mdp mdp(n, na, std::move(t.offsets), std::move(t.columns), std::move(t.values), std::move(rewards),
                   discount_, std::move(start), std::move(meta));
    cassandra_model result;
    if (has_obs_)
      result.model = sparse_pomdp(std::move(mdp), num_obs_, std::move(o->offsets), std::move(o->columns),
                                  std::move(o->values));
    else
      result.model = std::move(mdp);
    result.rewards = std::move(rewards_);
    result.warnings = std::move(warnings_);
    return result;
  }

  // ---------------------------------------------------------------- state
  std::string_view text_;
  const char* p_;
  const char* end_;
  const char* line_start_;
  std::uint32_t line_ = 1;
  token look_;
  bool has_look_ = false;
  std::string file_;
  const cassandra_options& options_;
  std::function<void(const char*)> release_;

  std::size_t discount_line_ = 0, values_line_ = 0, start_line_ = 0;
  real discount_ = 1.0;
  bool costs_ = false;
  name_table states_, actions_, obs_;
  bool has_obs_ = false;
  std::uint32_t num_states_ = 0, num_actions_ = 0, num_obs_ = 1;
  sparse_distribution start_;
  table_log transitions_, observations_;
  std::vector<cassandra_reward> rewards_;
  std::vector<std::string> warnings_;
  std::size_t cells_ = 0;
};

}  // namespace io_detail
}  // namespace dtplan
