#pragma once
/// \file
/// Internal: what the readers of PRISM's (and Storm's) explicit text files share: a line reader of
/// whitespace-separated fields that locates its errors, the reward files' common shape, and the
/// reward structure's name in a header comment.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/model/sparse_dtmc.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

namespace dtplan::detail::prism_text {

/// The one file reader of io/ (kept here under its old name for callers outside io/).
using io_detail::read_whole_file;

/// A line-by-line reader of whitespace-separated fields with positions for errors.
class line_reader {
 public:
  line_reader(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  /// Moves to the next line; false at the end. Comment lines (`#`) and blank lines are
  /// skipped unless `keep_comments`.
  bool next_line(bool keep_comments = false) {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      line_ = text_.substr(pos_, end - pos_);
      if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
      line_start_ = pos_;
      pos_ = end + 1;
      ++line_number_;
      cursor_ = 0;
      skip_space();
      if (cursor_ >= line_.size()) continue;
      if (line_[cursor_] == '#' && !keep_comments) continue;
      return true;
    }
    return false;
  }
  [[nodiscard]] std::string_view line() const noexcept { return line_; }
  [[nodiscard]] std::size_t line_number() const noexcept { return line_number_; }
  /// Bytes of the text consumed so far (up to the end of the current line).
  [[nodiscard]] std::size_t offset() const noexcept { return std::min(pos_, text_.size()); }
  [[nodiscard]] bool at_end_of_line() {
    skip_space();
    return cursor_ >= line_.size();
  }
  /// The column of the next field (whitespace skipped).
  [[nodiscard]] std::size_t column() noexcept {
    skip_space();
    return cursor_ + 1;
  }

  /// The next field, up to whitespace or one of `stops`.
  std::string_view field(std::string_view stops = "") {
    skip_space();
    const std::size_t start = cursor_;
    while (cursor_ < line_.size() && line_[cursor_] != ' ' && line_[cursor_] != '\t' &&
           stops.find(line_[cursor_]) == std::string_view::npos)
      ++cursor_;
    return line_.substr(start, cursor_ - start);
  }
  bool consume(char c) {
    skip_space();
    if (cursor_ < line_.size() && line_[cursor_] == c) {
      ++cursor_;
      return true;
    }
    return false;
  }
  void expect(char c, const std::string& what) {
    if (!consume(c)) fail("expected " + what, std::string("'") + c + "'", found_here());
  }
  [[nodiscard]] std::string_view rest() {
    skip_space();
    return line_.substr(cursor_);
  }

  template <class Int>
  Int integer(const char* what, std::string_view stops = "") {
    return scalar<Int>(what, stops, "a non-negative integer");
  }
  real number(const char* what, std::string_view stops = "") { return scalar<real>(what, stops, "a finite number"); }
  void expect_end(const char* what) {
    if (!at_end_of_line()) fail_at(column(), std::string("unexpected text after ") + what, "the end of the line", describe(rest()));
  }

  [[nodiscard]] source_location here(std::size_t col) const { return {source_, line_number_, col}; }
  [[noreturn]] void fail(const std::string& message, const std::string& expected = "", const std::string& found = "",
                         const std::string& hint = "") {
    fail_at(column(), message, expected, found, hint);
  }
  [[noreturn]] void fail_at(std::size_t col, const std::string& message, const std::string& expected = "",
                            const std::string& found = "", const std::string& hint = "") const {
    throw error({.message = message, .where = here(col), .expected = expected, .found = found, .hint = hint});
  }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }

 private:
  /// The next field read whole as a T (a finite one for a floating-point T), else an error naming `what`.
  template <class T>
  T scalar(const char* what, std::string_view stops, const char* expected) {
    skip_space();
    const std::size_t col = column();
    const std::string_view f = field(stops);
    T value{};
    const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
    bool ok = !f.empty() && ec == std::errc() && ptr == f.data() + f.size();
    if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(value);
    if (!ok) fail_at(col, std::string("expected ") + what, expected, describe(f));
    return value;
  }
  static std::string describe(std::string_view f) {
    if (f.empty()) return "the end of the line";
    std::string out = "\"";  // appended: GCC 12's -Wrestrict misfires on "literal" + std::string
    out += f.substr(0, 40);
    out += '"';
    return out;
  }
  std::string found_here() {
    skip_space();
    return cursor_ < line_.size() ? describe(line_.substr(cursor_, 1)) : "the end of the line";
  }
  void skip_space() {
    while (cursor_ < line_.size() && (line_[cursor_] == ' ' || line_[cursor_] == '\t')) ++cursor_;
  }

  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0, line_start_ = 0, line_number_ = 0, cursor_ = 0;
  std::string_view line_;
};

/// The name in a `# Reward structure "name"` header line (empty when none).
inline std::string reward_name_from_header(std::string_view text) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos) continue;
    if (line[first] != '#') break;
    const std::size_t key = line.find("Reward structure");
    if (key == std::string_view::npos) continue;
    const std::size_t open = line.find('"', key);
    if (open == std::string_view::npos) return {};
    const std::size_t close = line.find('"', open + 1);
    if (close == std::string_view::npos) return {};
    return std::string(line.substr(open + 1, close - open - 1));
  }
  return {};
}

/// Position of (s, t) among the CSR non-zeros, or npos.
inline std::size_t find_transition(const sparse_dtmc& d, state_index s, state_index t) {
  const auto offsets = d.row_offsets();
  const auto columns = d.columns();
  const auto first = columns.begin() + static_cast<std::ptrdiff_t>(offsets[s]);
  const auto last = columns.begin() + static_cast<std::ptrdiff_t>(offsets[s + 1]);
  const auto it = std::lower_bound(first, last, t);
  return it != last && *it == t ? static_cast<std::size_t>(it - columns.begin()) : std::string_view::npos;
}


/// The shape `.srew` and `.trew` share: a header "states entries" for a model of `num_states`
/// states, then one entry a line ending in its reward. `slot(in)` reads the entry's indices and
/// returns the position of its reward in `rewards`; `kind` ("state", "transition") names the file.
template <class Slot>
void read_reward_entries(line_reader& in, const char* kind, std::size_t num_states, std::vector<real>& rewards,
                         Slot&& slot) {
  const std::string& source = in.source();
  if (!in.next_line())
    throw error({.message = std::string("empty ") + kind + " reward file", .where = source_location{source},
                 .expected = "a line \"states entries\""});
  const auto n = in.integer<std::size_t>("the number of states");
  const auto k = in.integer<std::size_t>("the number of entries");
  in.expect_end("the header");
  if (n != num_states) in.fail_at(1, "the reward file is for another model", std::to_string(num_states) + " states", std::to_string(n));
  std::size_t count = 0;
  while (in.next_line()) {
    const std::size_t at = slot(in);
    rewards[at] = in.number("a reward");
    in.expect_end("the reward");
    ++count;
  }
  if (count != k)
    throw error({.message = std::string("the number of ") + kind + " rewards differs from the header",
                 .where = source_location{source, in.line_number()}, .expected = std::to_string(k), .found = std::to_string(count)});
}

}  // namespace dtplan::detail::prism_text
