#pragma once
/// \file
/// Internal: the tokens of Cassandra's `.pomdp` format (the lexical table of facts/pomdp-syntax.md).
///
/// Whitespace, line breaks included, separates tokens and `#` comments to the end of the line, so
/// a statement may spread over lines. Numbers follow Cassandra's lexer, `Digit+ ("." Digit* Exp? | Exp)`:
/// `.5` is refused rather than read, and a sign is its own token unless a digit follows it. Every
/// error of the reader is located here: by the token it stopped at, or by a line (`cassandra_diagnostics`).
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/cassandra_diagnostics.hpp>
#include <dtplan/io/detail_text.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace dtplan::io_detail {

enum class tk : std::uint8_t { end, colon, star, plus, minus, integer, real_number, name };

struct cassandra_token {
  tk kind = tk::end;
  std::string_view text;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

/// The words that open a preamble entry or a statement: a name list stops before them.
inline bool is_statement_keyword(std::string_view w) {
  return w == "T" || w == "O" || w == "R" || w == "discount" || w == "values" || w == "states" ||
         w == "actions" || w == "observations" || w == "start";
}
/// Cassandra's reserved words: none may name a state, action or observation.
inline bool is_reserved(std::string_view w) {
  return is_statement_keyword(w) || w == "reward" || w == "cost" || w == "uniform" || w == "identity" ||
         w == "reset" || w == "include" || w == "exclude";
}

class cassandra_lexer {
 public:
  using token = cassandra_token;

  cassandra_lexer(std::string_view text, cassandra_diagnostics& diagnostics)
      : p_(text.data()), end_(text.data() + text.size()), line_start_(text.data()), diagnostics_(diagnostics) {}

  [[nodiscard]] cassandra_diagnostics& diagnostics() const noexcept { return diagnostics_; }
  [[nodiscard]] const cassandra_options& options() const noexcept { return diagnostics_.options; }
  /// How far the text has been read (the look-ahead token included).
  [[nodiscard]] const char* position() const noexcept { return p_; }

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

  [[noreturn]] void throw_at(const token& t, std::string message, std::string expected, std::string found,
                             std::string hint = {}) const {
    throw error({.message = std::move(message), .where = source_location{.file = diagnostics_.file, .line = t.line, .column = t.column},
                 .expected = std::move(expected), .found = std::move(found), .hint = std::move(hint)});
  }
  [[noreturn]] void fail(const token& t, std::string message, std::string expected, std::string hint = {}) const {
    throw_at(t, std::move(message), std::move(expected), describe(t), std::move(hint));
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
      t = next();
      if (t.kind != tk::integer && t.kind != tk::real_number) fail(t, std::string("expected ") + what + " after the sign", "a number");
      if (t.text.front() == '-' || t.text.front() == '+') fail(t, "two signs in a number", "one sign at most");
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
    if (!(p >= 0.0 && p <= 1.0)) throw_at(at, std::string("invalid ") + what, "a probability in [0, 1]", format_real(p));
    return p;
  }

  /// A non-negative integer count or index (`states: N`, `T: 3 ...`).
  std::uint64_t parse_count(const token& t) const {
    std::uint64_t n = 0;
    const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), n);
    if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
      fail(t, t.text.front() == '-' || t.text.front() == '+' ? "signed number where a count or index is expected"
                                                           : "number too large",
           "a non-negative integer below 2^32");
    return n;
  }

 private:
  static bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }

  static std::string shorten(std::string_view s) {
    return s.size() <= 40 ? std::string(s) : std::string(s.substr(0, 37)) + "...";
  }
  static std::string describe_char(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x21 && u < 0x7f) return std::string("character '") + c + "'";
    static const char* digits = "0123456789abcdef";
    return std::string("byte 0x") + digits[u >> 4] + digits[u & 15];
  }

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

  const char* p_;
  const char* end_;
  const char* line_start_;
  std::uint32_t line_ = 1;
  token look_;
  bool has_look_ = false;
  cassandra_diagnostics& diagnostics_;
};

}  // namespace dtplan::io_detail
