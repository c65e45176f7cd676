#pragma once
/// \file
/// `pctl::parse`: PRISM property syntax → `pctl::property`.
///
/// Grammar (whitespace free between tokens; `//` starts a comment to the end of the line):
/// ```
/// property := [ "name" ':' ] state EOF
/// state    := or [ ('=>' | '<=>') state ]                 (right associative, weakest)
/// or       := and { '|' and }
/// and      := unary { '&' unary }
/// unary    := '!' unary | 'true' | 'false' | '"' label '"' | '(' state ')' | prob | rew
/// prob     := 'P' ('=?' | cmp number) '[' path ']'
/// rew      := 'R' [ '{' ('"' name '"' | integer) '}' ] ('=?' | cmp number) '[' reward ']'
/// path     := 'X' state | ('F' | 'G') [bound] state | state 'U' [bound] state
/// bound    := ('<=' | '<') integer
/// reward   := 'F' state | 'C' '<=' integer | 'I' '=' integer
/// cmp      := '<' | '<=' | '>' | '>='
/// ```
/// Errors are `dtplan::error`s located at "property:1:<column>" (or the line of a
/// multi-line text), saying what was expected and what was found.
/// Complexity: O(length of the text). Nesting deeper than 256 levels is refused (no stack overflow on hostile input).
#include <dtplan/core/error.hpp>
#include <dtplan/verify/pctl.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan::pctl {

namespace detail {

struct token {
  enum class kind { end, string, identifier, number, symbol };
  kind type = kind::end;
  std::string text;  ///< the label without quotes; the symbol; the identifier; the number's spelling
  std::size_t line = 1, column = 1;
};

class parser {
 public:
  parser(std::string_view text, std::string source) : text_(text), source_(std::move(source)) { lex(); }

  property parse_property() {
    // An optional property name, as in PRISM's .props files: "name": formula.
    if (peek().type == token::kind::string && peek(1).type == token::kind::symbol && peek(1).text == ":") pos_ += 2;
    if (peek().type == token::kind::end)
      fail(peek(), "a property such as P=? [ F \"goal\" ]", "the property is empty");
    formula_ptr f = state(0);
    if (peek().type != token::kind::end) {
      const token& t = peek();
      if (t.type == token::kind::identifier && t.text == "U")
        fail(t, "the end of the property", "U is a path operator: write it inside P[ ... ], e.g. P=? [ \"a\" U \"b\" ]");
      fail(t, "the end of the property (or an operator &, |, =>)");
    }
    check_queries(*f, true);
    return {std::move(f), std::string(text_)};
  }

 private:
  // ---- lexer ----
  void lex() {
    std::size_t line = 1, line_start = 0;
    std::size_t i = 0;
    const std::size_t n = text_.size();
    while (true) {
      while (i < n && (std::isspace(static_cast<unsigned char>(text_[i])) || (text_[i] == '/' && i + 1 < n && text_[i + 1] == '/'))) {
        if (text_[i] == '/') {
          while (i < n && text_[i] != '\n') ++i;
          continue;
        }
        if (text_[i] == '\n') ++line, line_start = i + 1;
        ++i;
      }
      token t;
      t.line = line;
      t.column = i - line_start + 1;
      if (i >= n) {
        tokens_.push_back(t);
        return;
      }
      const char c = text_[i];
      if (c == '"') {
        const std::size_t start = ++i;
        while (i < n && text_[i] != '"' && text_[i] != '\n') ++i;
        if (i >= n || text_[i] != '"') {
          t.type = token::kind::symbol;
          t.text = "\"";
          fail(t, "a closing \" for the label", "the label's quote is not closed");
        }
        t.type = token::kind::string;
        t.text = std::string(text_.substr(start, i - start));
        ++i;
      } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        const std::size_t start = i;
        while (i < n && (std::isalnum(static_cast<unsigned char>(text_[i])) || text_[i] == '_')) ++i;
        t.type = token::kind::identifier;
        t.text = std::string(text_.substr(start, i - start));
      } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < n && std::isdigit(static_cast<unsigned char>(text_[i + 1])))) {
        const std::size_t start = i;
        while (i < n && (std::isdigit(static_cast<unsigned char>(text_[i])) || text_[i] == '.')) ++i;
        if (i < n && (text_[i] == 'e' || text_[i] == 'E')) {
          std::size_t j = i + 1;
          if (j < n && (text_[j] == '+' || text_[j] == '-')) ++j;
          if (j < n && std::isdigit(static_cast<unsigned char>(text_[j]))) {
            i = j;
            while (i < n && std::isdigit(static_cast<unsigned char>(text_[i]))) ++i;
          }
        }
        t.type = token::kind::number;
        t.text = std::string(text_.substr(start, i - start));
      } else {
        static constexpr std::string_view symbols[] = {"<=>", "=>", "<=", ">=", "=?", "[", "]", "(", ")", "{", "}",
                                                       "!", "&", "|", "<", ">", "=", ":", "?", ","};
        bool found = false;
        for (std::string_view s : symbols)
          if (text_.substr(i, s.size()) == s) {
            t.type = token::kind::symbol;
            t.text = std::string(s);
            i += s.size();
            found = true;
            break;
          }
        if (!found) {
          t.type = token::kind::symbol;
          t.text = std::string(1, c);
          fail(t, "a PCTL token (a label in quotes, P, R, F, G, X, U, !, &, |, =>, brackets)");
        }
      }
      tokens_.push_back(std::move(t));
    }
  }

  // ---- helpers ----
  [[nodiscard]] const token& peek(std::size_t ahead = 0) const {
    return tokens_[std::min(pos_ + ahead, tokens_.size() - 1)];
  }
  const token& next() {
    const token& t = tokens_[pos_];
    if (pos_ + 1 < tokens_.size()) ++pos_;
    return t;
  }
  [[nodiscard]] bool is_symbol(const char* s, std::size_t ahead = 0) const {
    return peek(ahead).type == token::kind::symbol && peek(ahead).text == s;
  }
  [[nodiscard]] bool is_identifier(const char* s, std::size_t ahead = 0) const {
    return peek(ahead).type == token::kind::identifier && peek(ahead).text == s;
  }
  static std::string describe(const token& t) {
    switch (t.type) {
      case token::kind::end: return "the end of the property";
      case token::kind::string: return "the label \"" + t.text + "\"";
      case token::kind::identifier: return "'" + t.text + "'";
      case token::kind::number: return "the number " + t.text;
      case token::kind::symbol: return "'" + t.text + "'";
    }
    return "";
  }
  [[noreturn]] void fail(const token& t, const std::string& expected, const std::string& hint = "") const {
    throw error({.message = "malformed property",
                 .where = source_location{source_, t.line, t.column},
                 .expected = expected,
                 .found = describe(t),
                 .hint = hint});
  }
  void expect_symbol(const char* s, const std::string& expected, const std::string& hint = "") {
    if (!is_symbol(s)) fail(peek(), expected, hint);
    next();
  }
  void enter(const token& t) {
    if (++depth_ > 256) fail(t, "at most 256 nested sub-formulas", "the property nests too deeply");
  }

  static formula_ptr make(state_formula f) { return std::make_shared<const state_formula>(std::move(f)); }
  /// `C<=k` / `I=k` after its letter: the symbol, then the step count.
  void step_bound(reward_formula& r, reward_formula::kind op, const char* symbol, const std::string& expected,
                  const std::string& hint) {
    next();
    expect_symbol(symbol, expected, hint);
    r.op = op;
    r.steps = to_steps(peek());
    next();
  }
  /// A node `left op right`, at the left operand's column.
  static formula_ptr binary(state_formula::kind op, formula_ptr left, formula_ptr right) {
    state_formula f;
    f.op = op;
    f.column = left->column;
    f.left = std::move(left);
    f.right = std::move(right);
    return make(std::move(f));
  }

  // ---- grammar ----
  formula_ptr state(int) {
    const token& first = peek();
    enter(first);
    formula_ptr left = disjunction();
    if (is_symbol("=>") || is_symbol("<=>")) {
      const bool implication = peek().text == "=>";
      next();
      left = binary(implication ? state_formula::kind::implication : state_formula::kind::equivalence, std::move(left),
                    state(0));
    }
    --depth_;
    return left;
  }
  /// One level of left-associative connectives: operand (symbol operand)*.
  formula_ptr left_associative(const char* symbol, state_formula::kind op, formula_ptr (parser::*operand)()) {
    formula_ptr left = (this->*operand)();
    while (is_symbol(symbol)) {
      next();
      formula_ptr right = (this->*operand)();
      left = binary(op, std::move(left), std::move(right));
    }
    return left;
  }
  formula_ptr disjunction() { return left_associative("|", state_formula::kind::disjunction, &parser::conjunction); }
  formula_ptr conjunction() { return left_associative("&", state_formula::kind::conjunction, &parser::unary); }
  formula_ptr unary() {
    const token& t = peek();
    state_formula f;
    f.column = t.column;
    if (t.type == token::kind::symbol && t.text == "!") {
      next();
      enter(t);
      f.op = state_formula::kind::negation;
      f.left = unary();
      --depth_;
      return make(std::move(f));
    }
    if (t.type == token::kind::symbol && t.text == "(") {
      next();
      formula_ptr inner = state(0);
      expect_symbol(")", "')' to close the '(' at column " + std::to_string(t.column));
      return inner;
    }
    if (t.type == token::kind::string) {
      if (t.text.empty()) fail(t, "a label name between the quotes", "labels are named, e.g. \"goal\"");
      next();
      f.op = state_formula::kind::label;
      f.name = t.text;
      return make(std::move(f));
    }
    if (t.type == token::kind::identifier) {
      if (t.text == "true" || t.text == "false") {
        next();
        f.op = state_formula::kind::constant;
        f.value = t.text == "true";
        return make(std::move(f));
      }
      if (t.text == "P") return probability();
      if (t.text == "R") return reward();
      if (t.text == "Pmin" || t.text == "Pmax" || t.text == "Rmin" || t.text == "Rmax")
        fail(t, "P or R", "min and max are for MDPs; a DTMC (a model under a fixed policy) has one value: write " +
                               t.text.substr(0, 1));
      if (t.text == "S" || t.text == "E" || t.text == "A" || t.text == "L")
        fail(t, "a state formula", "the " + t.text + " operator is not supported by dtplan's checker");
      if (t.text == "X" || t.text == "F" || t.text == "G" || t.text == "U" || t.text == "C" || t.text == "I")
        fail(t, "a state formula", t.text + " is a path operator: write it inside P[ ... ] (or R[ ... ])");
      fail(t, "a state formula (a label in double quotes, true, false, !, (, P or R)",
           "labels are written in quotes, e.g. \"" + t.text + "\"; expressions over state variables are not supported");
    }
    fail(t, "a state formula (a label in double quotes, true, false, !, (, P or R)");
  }

  void operator_bound(state_formula& f, bool probability) {
    const token& t = peek();
    if (is_symbol("=?")) {
      next();
      f.cmp = comparison::query;
      return;
    }
    if (is_symbol("=") && is_symbol("?", 1)) {
      next();
      next();
      f.cmp = comparison::query;
      return;
    }
    if (is_symbol("<")) f.cmp = comparison::less;
    else if (is_symbol("<=")) f.cmp = comparison::less_equal;
    else if (is_symbol(">")) f.cmp = comparison::greater;
    else if (is_symbol(">=")) f.cmp = comparison::greater_equal;
    else fail(t, "=? or a comparison (<, <=, >, >=) followed by a bound", "e.g. P<=0.01 [ F \"collision\" ]");
    next();
    const token& num = peek();
    if (num.type != token::kind::number)
      fail(num, std::string("a number after '") + t.text + "'", probability ? "e.g. P>=0.95 [ F \"goal\" ]" : "");
    next();
    const real value = to_real(num);
    if (probability && !(value >= 0.0 && value <= 1.0)) fail(num, "a probability bound in [0, 1]");
    if (!probability && !(value >= 0.0)) fail(num, "a reward bound that is not negative");
    f.bound = value;
  }

  formula_ptr probability() {
    const token& p = next();
    state_formula f;
    f.op = state_formula::kind::probability;
    f.column = p.column;
    operator_bound(f, true);
    expect_symbol("[", "'[' to open the path formula", "e.g. P=? [ F \"goal\" ]");
    enter(p);
    f.path = path();
    --depth_;
    expect_symbol("]", "']' to close the path formula opened after P at column " + std::to_string(p.column));
    return make(std::move(f));
  }

  std::optional<std::uint64_t> step_bound() {
    if (!(is_symbol("<=") || is_symbol("<"))) {
      if (is_symbol(">=") || is_symbol(">") || is_symbol("["))
        fail(peek(), "an upper step bound (<=k or <k) or the operand", "lower and interval time bounds are not supported");
      return std::nullopt;
    }
    const bool strict = next().text == "<";
    const token& num = peek();
    const std::uint64_t k = to_steps(num);
    next();
    if (strict) {
      if (k == 0) fail(num, "a bound of at least 1 after '<'", "<k means at most k-1 steps");
      return k - 1;
    }
    return k;
  }

  path_formula path() {
    path_formula p;
    const token& t = peek();
    if (is_identifier("X")) {
      next();
      p.op = path_formula::kind::next;
      if (is_symbol("<=") || is_symbol("<")) fail(peek(), "the operand of X", "X takes no step bound");
      p.right = path_operand();
    } else if (is_identifier("F") || is_identifier("G")) {
      next();
      p.op = t.text == "F" ? path_formula::kind::until : path_formula::kind::globally;
      p.eventually = t.text == "F";
      p.bound = step_bound();
      p.right = path_operand();
      if (p.eventually) {
        state_formula truth;
        truth.op = state_formula::kind::constant;
        truth.value = true;
        truth.column = t.column;
        p.left = make(std::move(truth));
      }
    } else {
      if (peek().type == token::kind::symbol && peek().text == "]")
        fail(peek(), "a path formula (X, F, G or U)", "e.g. P=? [ F \"goal\" ]");
      p.op = path_formula::kind::until;
      p.left = state(0);
      if (!is_identifier("U"))
        fail(peek(), "U (or a path operator X, F, G before the state formula)",
             "a P operator needs a path formula, e.g. P=? [ \"safe\" U \"goal\" ]");
      next();
      p.bound = step_bound();
      p.right = path_operand();
    }
    if (is_identifier("U"))
      fail(peek(), "']' (one temporal operator per P[ ... ])", "PCTL does not nest path formulas; use parentheses or nested P operators");
    return p;
  }
  formula_ptr path_operand() {
    const token& t = peek();
    if (t.type == token::kind::end || (t.type == token::kind::symbol && t.text == "]"))
      fail(t, "a state formula after the path operator", "e.g. F \"goal\"");
    return state(0);
  }

  formula_ptr reward() {
    const token& r = next();
    state_formula f;
    f.op = state_formula::kind::reward;
    f.column = r.column;
    if (is_symbol("{")) {
      next();
      const token& name = peek();
      if (name.type == token::kind::string) {
        if (name.text.empty()) fail(name, "a reward structure name between the quotes");
        f.name = name.text;
      } else if (name.type == token::kind::number) {
        const std::uint64_t index = to_steps(name);
        if (index == 0) fail(name, "a reward structure index from 1");
        f.reward_index = static_cast<std::size_t>(index);
      } else {
        fail(name, "a reward structure name in double quotes or its index", "e.g. R{\"steps\"}=? [ F \"goal\" ]");
      }
      next();
      expect_symbol("}", "'}' to close the reward structure name");
    }
    operator_bound(f, false);
    expect_symbol("[", "'[' to open the reward formula", "e.g. R=? [ F \"goal\" ]");
    const token& t = peek();
    if (is_identifier("F")) {
      next();
      if (is_symbol("<=") || is_symbol("<")) fail(peek(), "the target of F", "bounded reachability rewards are not supported; use C<=k");
      f.reward.op = reward_formula::kind::reachability;
      enter(r);
      f.reward.target = path_operand();
      --depth_;
    } else if (is_identifier("C")) {
      step_bound(f.reward, reward_formula::kind::cumulative, "<=", "'<=' after C (cumulative reward up to k steps)",
                 "e.g. R=? [ C<=10 ]");
    } else if (is_identifier("I")) {
      step_bound(f.reward, reward_formula::kind::instantaneous, "=", "'=' after I (instantaneous reward at step k)",
                 "e.g. R=? [ I=10 ]");
    } else {
      fail(t, "a reward formula: F, C<=k or I=k", "e.g. R=? [ F \"goal\" ]");
    }
    expect_symbol("]", "']' to close the reward formula opened after R at column " + std::to_string(r.column));
    return make(std::move(f));
  }

  real to_real(const token& t) const {
    real value = 0.0;
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc() || ptr != last || !std::isfinite(value)) fail(t, "a number");
    return value;
  }
  std::uint64_t to_steps(const token& t) const {
    if (t.type != token::kind::number) fail(t, "a step count (a non-negative integer)");
    std::uint64_t value = 0;
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc() || ptr != last) fail(t, "a step count (a non-negative integer)", "step bounds count steps");
    return value;
  }

  // Queries (=?) are answers, not truth values: only the outermost operator may ask one.
  void check_queries(const state_formula& f, bool top) const {
    using k = state_formula::kind;
    if ((f.op == k::probability || f.op == k::reward) && f.cmp == comparison::query && !top) {
      token t;
      t.type = token::kind::identifier;
      t.text.assign(1, f.op == k::probability ? 'P' : 'R');  // not `= "P"`: GCC 12 misfires -Wrestrict on it
      t.column = f.column;
      t.line = line_of(f.column);
      fail(t, "a bounded operator (" + t.text + "<=p, " + t.text + ">=p, ...) inside a formula",
           "=? may only be the outermost operator");
    }
    if (f.left) check_queries(*f.left, false);
    if (f.right) check_queries(*f.right, false);
    if (f.op == k::probability) {
      if (f.path.left) check_queries(*f.path.left, false);
      if (f.path.right) check_queries(*f.path.right, false);
    }
    if (f.op == k::reward && f.reward.target) check_queries(*f.reward.target, false);
  }
  [[nodiscard]] std::size_t line_of(std::size_t) const { return 1; }

  std::string_view text_;
  std::string source_;
  std::vector<token> tokens_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace detail

/// Parses a property in PRISM syntax; `source` names it in errors ("property" by default).
/// Throws `dtplan::error` with the line and column of the first offending token.
[[nodiscard]] inline property parse(std::string_view text, std::string source = "property") {
  return detail::parser(text, std::move(source)).parse_property();
}

}  // namespace dtplan::pctl
