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
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/detail/validate.hpp>
#include <dtplan/model/sparse_dtmc.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace dtplan {

/// One named reward structure of a PRISM model: state rewards and transition rewards
/// aligned with the chain's CSR non-zeros (either may be empty: zero).
struct prism_reward_structure {
  std::string name;
  std::vector<real> state_rewards;
  std::vector<real> transition_rewards;
};

/// A DTMC read from PRISM's explicit files.
struct prism_model {
  sparse_dtmc dtmc;                               ///< transitions, labels, initial distribution
  std::vector<prism_reward_structure> rewards;    ///< in the order of the files given
  std::vector<std::string> variables;             ///< from `.sta` (empty without one)
  std::vector<std::int64_t> valuations;           ///< |S| × |variables|, row-major (booleans as 0/1)
  std::vector<std::string> actions;               ///< per transition non-zero: the `.tra` action label (empty when none)
};

/// The files of one model; only `tra` is required.
struct prism_files {
  std::filesystem::path tra{}, lab{}, sta{};
  std::vector<std::filesystem::path> srew{}, trew{};  ///< paired by position when both are given
};

struct prism_read_options {
  real tolerance = 1e-6;  ///< on |Σ_t P(s,t) − 1| per row
  /// A declared state or transition count above this is refused before anything is allocated
  /// (2^28 states hold about 10 GB of chain and values). Counts a file cannot hold are refused
  /// whatever this says: each transition takes a line, and each state at least one transition.
  std::size_t max_states = std::size_t{1} << 28;
  std::size_t max_transitions = std::size_t{1} << 30;
};

namespace detail::prism_text {

/// Reads a whole file; `.gz` through `gzip -dc`. Throws an `error` naming the file when it cannot.
inline std::string read_whole_file(std::filesystem::path path) {
  if (!std::filesystem::exists(path) && std::filesystem::exists(path.string() + ".gz")) path += ".gz";
  if (!std::filesystem::is_regular_file(path))
    throw error({.message = "cannot open the file", .where = {path.string()}, .hint = "check the path"});
  std::string out;
  if (path.extension() == ".gz") {
    std::string quoted = "'";
    for (char c : path.string()) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    quoted += "'";
    const std::string command = "gzip -dc " + quoted + " 2>/dev/null";
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) throw error({.message = "cannot run gzip to decompress", .where = {path.string()}});
    {
      // The gzip trailer holds the uncompressed size modulo 2^32: reserve it, so the text is not copied as it grows.
      std::ifstream raw(path, std::ios::binary | std::ios::ate);
      if (raw && raw.tellg() >= 4) {
        raw.seekg(-4, std::ios::end);
        unsigned char size[4] = {};
        raw.read(reinterpret_cast<char*>(size), 4);
        out.reserve(std::size_t{size[0]} | std::size_t{size[1]} << 8 | std::size_t{size[2]} << 16 | std::size_t{size[3]} << 24);
      }
    }
    char buffer[1 << 16];
    std::size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, got);
    const int status = ::pclose(pipe);
    if (status != 0)
      throw error({.message = "gzip could not decompress the file", .where = {path.string()},
                   .hint = "is it a gzip file, and is gzip installed?"});
    return out;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw error({.message = "cannot open the file", .where = {path.string()}});
  in.seekg(0, std::ios::end);
  out.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  return out;
}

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
    skip_space();
    const std::size_t col = column();
    const std::string_view f = field(stops);
    Int value{};
    const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
    if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
      fail_at(col, std::string("expected ") + what, "a non-negative integer", describe(f));
    return value;
  }
  real number(const char* what, std::string_view stops = "") {
    skip_space();
    const std::size_t col = column();
    const std::string_view f = field(stops);
    real value{};
    const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
    if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(value))
      fail_at(col, std::string("expected ") + what, "a finite number", describe(f));
    return value;
  }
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
  static std::string describe(std::string_view f) {
    return f.empty() ? "the end of the line" : "\"" + std::string(f.substr(0, 40)) + "\"";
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

/// The shortest decimal that reads back as x.
inline std::string short_number(real x) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, ptr);
}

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

}  // namespace detail::prism_text

namespace detail::prism_text {
struct tra_arrays {
  state_index num_states = 0;
  std::vector<nnz_index> offsets;
  std::vector<state_index> columns;
  std::vector<real> values;
};

inline tra_arrays parse_tra(std::string_view text, const std::string& source, const prism_read_options& options,
                            std::vector<std::string>* actions) {
  detail::prism_text::line_reader in(text, source);
  if (!in.next_line())
    throw error({.message = "empty transition file", .where = {source}, .expected = "a line \"states transitions\""});
  if (in.line().starts_with("dtmc") || in.line().starts_with("mdp") || in.line().starts_with("ctmc"))
    in.fail("this is Storm's explicit format, not PRISM's", "a first line \"states transitions\"",
            "\"" + std::string(in.line()) + "\"", "replace the first line by the counts \"n m\"");
  const auto n = in.integer<std::uint64_t>("the number of states");
  const auto m = in.integer<std::uint64_t>("the number of transitions");
  if (!in.at_end_of_line())
    in.fail("this looks like an MDP transition file (\"states choices transitions\")",
            "a DTMC header \"states transitions\"", "", "dtplan reads DTMCs from .tra files");
  if (n == 0 || n > std::uint64_t{std::numeric_limits<state_index>::max()})
    in.fail_at(1, "invalid number of states", "between 1 and 2^32-1", std::to_string(n));
  // Refused before allocating: what no genuine file of this size declares, then the configured limits.
  // Small counts go on to the line-by-line checks, whose messages say more.
  constexpr std::uint64_t small = std::uint64_t{1} << 16;
  const std::uint64_t lines_held = text.size() / 6 + 1;  // "i j p\n" is at least 6 bytes
  if (m > lines_held && m > small)
    in.fail_at(1, "the header announces more transitions than the file can hold",
               "at most " + std::to_string(lines_held) + " (one line of at least 6 bytes each)", std::to_string(m));
  if (n > m && n > small)
    in.fail_at(1, "the header announces more states than transitions",
               "at most " + std::to_string(m) + " states (each needs an outgoing transition)", std::to_string(n));
  if (n > options.max_states)
    in.fail_at(1, "too many states", "at most " + std::to_string(options.max_states) + " (prism_read_options::max_states)",
               std::to_string(n), "raise prism_read_options::max_states if the model is genuine");
  if (m > options.max_transitions)
    in.fail_at(1, "too many transitions",
               "at most " + std::to_string(options.max_transitions) + " (prism_read_options::max_transitions)",
               std::to_string(m), "raise prism_read_options::max_transitions if the model is genuine");
  const auto num_states = static_cast<state_index>(n);
  std::vector<state_index> rows, cols;
  std::vector<real> probs;
  std::vector<std::string> labels;
  rows.reserve(m), cols.reserve(m), probs.reserve(m);
  bool any_action = false;
  std::vector<std::size_t> line_of;  // for row-sum errors: the first line of each row
  std::vector<std::size_t> first_line(num_states, 0);
  while (in.next_line()) {
    const std::size_t col_i = in.column();
    const auto i = in.integer<std::uint64_t>("a source state");
    const std::size_t col_j = in.column();
    const auto j = in.integer<std::uint64_t>("a target state");
    const std::size_t col_p = in.column();
    const real p = in.number("a probability");
    if (i >= n) in.fail_at(col_i, "source state out of range", "a state below " + std::to_string(n), std::to_string(i));
    if (j >= n) in.fail_at(col_j, "target state out of range", "a state below " + std::to_string(n), std::to_string(j));
    if (!(p >= 0.0 && p <= 1.0)) in.fail_at(col_p, "invalid probability", "a value in [0, 1]", detail::number(p));
    std::string action;
    if (!in.at_end_of_line()) {
      action = std::string(in.field());
      any_action = true;
      in.expect_end("the action label");
    }
    if (rows.size() == m)
      in.fail_at(1, "more transitions than the header announces", std::to_string(m) + " transitions",
                 "at least " + std::to_string(m + 1));
    if (first_line[i] == 0) first_line[i] = in.line_number();
    rows.push_back(static_cast<state_index>(i));
    cols.push_back(static_cast<state_index>(j));
    probs.push_back(p);
    if (actions && any_action) {
      labels.resize(rows.size() - 1);  // unlabelled rows before the first label
      labels.push_back(std::move(action));
    }
  }
  if (rows.size() != m)
    throw error({.message = "fewer transitions than the header announces", .where = {source, in.line_number()},
                 .expected = std::to_string(m) + " transitions", .found = std::to_string(rows.size())});
  // CSR by counting sort on the row (stable), then each row sorted by column with duplicates summed.
  std::vector<nnz_index> offsets(std::size_t{num_states} + 1, 0);
  for (state_index r : rows) ++offsets[r + 1];
  for (std::size_t s = 0; s < num_states; ++s) offsets[s + 1] += offsets[s];
  std::vector<std::size_t> order(rows.size());
  {
    std::vector<nnz_index> cursor(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < rows.size(); ++k) order[cursor[rows[k]]++] = k;
  }
  std::vector<state_index> columns;
  std::vector<real> values;
  std::vector<std::string> merged_actions;
  columns.reserve(rows.size()), values.reserve(rows.size());
  std::vector<nnz_index> out_offsets(std::size_t{num_states} + 1, 0);
  for (state_index s = 0; s < num_states; ++s) {
    const auto first = order.begin() + static_cast<std::ptrdiff_t>(offsets[s]);
    const auto last = order.begin() + static_cast<std::ptrdiff_t>(offsets[s + 1]);
    if (first == last)
      throw error({.message = "state " + std::to_string(s) + " has no outgoing transition", .where = {source},
                   .hint = "every state of a DTMC needs a distribution; PRISM adds a self-loop to deadlock states"});
    if (!std::is_sorted(first, last, [&](std::size_t a, std::size_t b) { return cols[a] < cols[b]; }))
      std::stable_sort(first, last, [&](std::size_t a, std::size_t b) { return cols[a] < cols[b]; });
    real sum = 0.0;
    for (auto it = first; it != last; ++it) {
      const std::size_t k = *it;
      sum += probs[k];
      if (!columns.empty() && columns.size() > out_offsets[s] && columns.back() == cols[k]) {
        values.back() += probs[k];
        if (actions && any_action && !labels[k].empty()) merged_actions.back() += (merged_actions.back().empty() ? "" : "+") + labels[k];
      } else {
        columns.push_back(cols[k]);
        values.push_back(probs[k]);
        if (actions && any_action) merged_actions.push_back(labels[k]);
      }
    }
    out_offsets[s + 1] = columns.size();
    if (!(std::abs(sum - 1.0) <= options.tolerance))
      throw error({.message = "the probabilities of state " + std::to_string(s) + " do not sum to one",
                   .where = {source, first_line[s], 1},
                   .expected = "1 within " + detail::prism_text::short_number(options.tolerance),
                   .found = detail::number(sum),
                   .hint = "the row starts at this line"});
  }
  if (actions) *actions = any_action ? std::move(merged_actions) : std::vector<std::string>{};
  return {num_states, std::move(out_offsets), std::move(columns), std::move(values)};
}
}  // namespace detail::prism_text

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
  if (!in.next_line()) throw error({.message = "empty state reward file", .where = {source}, .expected = "a line \"states entries\""});
  const auto n = in.integer<std::size_t>("the number of states");
  const auto k = in.integer<std::size_t>("the number of entries");
  in.expect_end("the header");
  if (n != num_states) in.fail_at(1, "the reward file is for another model", std::to_string(num_states) + " states", std::to_string(n));
  std::size_t count = 0;
  while (in.next_line()) {
    const std::size_t col = in.column();
    const auto s = in.integer<std::size_t>("a state");
    if (s >= num_states) in.fail_at(col, "state out of range", "a state below " + std::to_string(num_states), std::to_string(s));
    r[s] = in.number("a reward");
    in.expect_end("the reward");
    ++count;
  }
  if (count != k)
    throw error({.message = "the number of state rewards differs from the header", .where = {source, in.line_number()},
                 .expected = std::to_string(k), .found = std::to_string(count)});
  return r;
}

/// Transition rewards of a `.trew` text, aligned with the CSR non-zeros of `dtmc`.
[[nodiscard]] inline std::vector<real> parse_prism_trew(std::string_view text, const std::string& source,
                                                        const sparse_dtmc& dtmc) {
  detail::prism_text::line_reader in(text, source);
  std::vector<real> r(dtmc.num_transitions(), 0.0);
  if (!in.next_line()) throw error({.message = "empty transition reward file", .where = {source}, .expected = "a line \"states entries\""});
  const auto n = in.integer<std::size_t>("the number of states");
  const auto k = in.integer<std::size_t>("the number of entries");
  in.expect_end("the header");
  if (n != dtmc.num_states())
    in.fail_at(1, "the reward file is for another model", std::to_string(dtmc.num_states()) + " states", std::to_string(n));
  std::size_t count = 0;
  while (in.next_line()) {
    const std::size_t col = in.column();
    const auto s = in.integer<std::size_t>("a source state");
    const auto t = in.integer<std::size_t>("a target state");
    if (s >= n || t >= n) in.fail_at(col, "state out of range", "states below " + std::to_string(n));
    const std::size_t e = detail::prism_text::find_transition(dtmc, static_cast<state_index>(s), static_cast<state_index>(t));
    if (e == std::string_view::npos)
      in.fail_at(col, "a reward on a pair that is not a transition", "a transition of the .tra file",
                 std::to_string(s) + " -> " + std::to_string(t));
    r[e] = in.number("a reward");
    in.expect_end("the reward");
    ++count;
  }
  if (count != k)
    throw error({.message = "the number of transition rewards differs from the header", .where = {source, in.line_number()},
                 .expected = std::to_string(k), .found = std::to_string(count)});
  return r;
}

/// `.sta`: variable names and one valuation per state (booleans as 0/1).
inline void parse_prism_sta(std::string_view text, const std::string& source, std::size_t num_states,
                            std::vector<std::string>& variables, std::vector<std::int64_t>& valuations) {
  detail::prism_text::line_reader in(text, source);
  variables.clear();
  if (!in.next_line()) throw error({.message = "empty state file", .where = {source}, .expected = "a line \"(v1,...,vn)\""});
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
    const std::string tra_text = detail::prism_text::read_whole_file(files.tra);
    a = detail::prism_text::parse_tra(tra_text, files.tra.string(), options, &out.actions);
  }
  const state_index n = a.num_states;
  std::vector<std::pair<std::string, state_set>> labels;
  if (!files.lab.empty()) labels = parse_prism_lab(detail::prism_text::read_whole_file(files.lab), files.lab.string(), n);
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
      const std::string text = detail::prism_text::read_whole_file(files.srew[i]);
      r.name = detail::prism_text::reward_name_from_header(text);
      r.state_rewards = parse_prism_srew(text, files.srew[i].string(), n);
    }
    if (i < files.trew.size()) {
      const std::string text = detail::prism_text::read_whole_file(files.trew[i]);
      if (r.name.empty()) r.name = detail::prism_text::reward_name_from_header(text);
      r.transition_rewards = parse_prism_trew(text, files.trew[i].string(), out.dtmc);
    }
    out.rewards.push_back(std::move(r));
  }
  if (!files.sta.empty())
    parse_prism_sta(detail::prism_text::read_whole_file(files.sta), files.sta.string(), n, out.variables, out.valuations);
  return out;
}

// ---------------------------------------------------------------- writing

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
  out << "# Reward structure" << (name.empty() ? "" : " \"" + detail::prism_text::identifier(name) + "\"")
      << "\n# State rewards\n";
  const auto k = std::count_if(rewards.begin(), rewards.end(), [](real r) { return r != 0.0; });
  out << rewards.size() << ' ' << k << '\n';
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
  out << "# Reward structure" << (name.empty() ? "" : " \"" + detail::prism_text::identifier(name) + "\"")
      << "\n# Transition rewards\n";
  const auto k = std::count_if(rewards.begin(), rewards.end(), [](real r) { return r != 0.0; });
  out << d.num_states() << ' ' << k << '\n';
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
