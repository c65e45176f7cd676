#pragma once
/// \file
/// Labels as sets of model states, in a small text format: one line per label,
///
///     # comment
///     unsafe: s12 s13 40
///     goal:   catch
///
/// a label name (letters, digits and '_', not starting with a digit: a PRISM label), a ':', then
/// states separated by blanks, each a state name declared by the model or a 0-based index. A label
/// may list no state (it is then empty), may not appear twice, and a state may be repeated.
/// `parse_state_labels` checks names and indices against the model and throws `error` with the
/// file, line and column of the first problem; `write_state_labels` writes the format back.
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail_text.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dtplan {

/// Named sets of states, in the order of the file.
using state_labels = std::vector<std::pair<std::string, state_set>>;

/// Parses the labels file text for a model of `num_states` states named `state_names` (may be empty).
[[nodiscard]] inline state_labels parse_state_labels(std::string_view text, std::size_t num_states,
                                                     const std::vector<std::string>& state_names,
                                                     const std::string& file_name = {}) {
  std::unordered_map<std::string_view, std::size_t> by_name;
  for (std::size_t s = 0; s < state_names.size(); ++s) by_name.emplace(state_names[s], s);
  state_labels out;
  std::size_t line = 0, pos = 0;
  auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  auto fail = [&](std::size_t column, std::string message, std::string expected, std::string found, std::string hint = {}) {
    throw error({.message = std::move(message), .where = source_location{file_name, line, column}, .expected = std::move(expected),
                 .found = std::move(found), .hint = std::move(hint)});
  };
  auto shown = [](std::string_view s) {  // appended: GCC 12's -Wrestrict misfires on `"literal" + std::string&&`
    std::string out = "\"";
    out += s.substr(0, 60);
    out += s.size() > 60 ? "...\"" : "\"";
    return out;
  };
  while (pos <= text.size()) {
    ++line;
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view row = text.substr(pos, end - pos);
    pos = end + 1;
    std::size_t k = 0;
    while (k < row.size() && is_blank(row[k])) ++k;
    if (k == row.size() || row[k] == '#') {
      if (end == text.size()) break;
      continue;
    }
    const std::size_t name_start = k;
    while (k < row.size() && (std::isalnum(static_cast<unsigned char>(row[k])) || row[k] == '_')) ++k;
    const std::string_view name = row.substr(name_start, k - name_start);
    if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front())))
      fail(name_start + 1, "invalid label name", "a label name (letters, digits and '_', not starting with a digit)",
           shown(row.substr(name_start)));
    while (k < row.size() && is_blank(row[k])) ++k;
    if (k == row.size() || row[k] != ':')
      fail(k + 1, "missing ':' after the label name", "':' then the label's states",
           k == row.size() ? "the end of the line" : shown(row.substr(k)), "each line reads LABEL: STATE STATE ...");
    ++k;
    for (const auto& [n, set] : out)
      if (n == name) fail(name_start + 1, "label \"" + std::string(name) + "\" defined twice", "one line per label",
                          shown(name), "list all its states on one line");
    state_set set(num_states);
    for (;;) {
      while (k < row.size() && is_blank(row[k])) ++k;
      if (k == row.size() || row[k] == '#') break;
      const std::size_t start = k;
      while (k < row.size() && !is_blank(row[k])) ++k;
      const std::string_view token = row.substr(start, k - start);
      if (const auto it = by_name.find(token); it != by_name.end()) {
        set.insert(it->second);
        continue;
      }
      std::size_t index = 0;
      const auto r = std::from_chars(token.data(), token.data() + token.size(), index);
      if (r.ec != std::errc() || r.ptr != token.data() + token.size())
        fail(start + 1, "unknown state", state_names.empty() ? "a 0-based state index (the model names no states)"
                                                            : "a state name declared by the model or a 0-based index",
             shown(token));
      if (index >= num_states)
        fail(start + 1, "state index out of range", "an index below " + std::to_string(num_states), shown(token));
      set.insert(index);
    }
    out.emplace_back(std::string(name), std::move(set));
    if (end == text.size()) break;
  }
  return out;
}

/// Reads a labels file.
[[nodiscard]] inline state_labels read_state_labels(const std::filesystem::path& path, std::size_t num_states,
                                                    const std::vector<std::string>& state_names) {
  return parse_state_labels(io_detail::read_whole_file(path), num_states, state_names, path.string());
}

/// Writes labels in the format above, states by name where the model names them.
inline void write_state_labels(std::ostream& out, const state_labels& labels, const std::vector<std::string>& state_names) {
  for (const auto& [name, set] : labels) {
    out << name << ':';
    set.for_each([&](std::size_t s) {
      out << ' ';
      if (s < state_names.size() && !state_names[s].empty()) out << state_names[s];
      else out << s;
    });
    out << '\n';
  }
}

}  // namespace dtplan
