#pragma once
/// \file
/// Internal: a `.tra` file's transitions as CSR arrays. Rows come in any order and a pair may repeat
/// (two actions to one state): the entries are sorted by a stable counting sort on the row, then by
/// column with repeats summed (their action labels joined by '+'). Counts a file cannot hold are
/// refused before anything is allocated.
#include <dtplan/core/error.hpp>
#include <dtplan/detail/validate.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/prism_text.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/prism_model.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan::detail::prism_text {

struct tra_arrays {
  state_index num_states = 0;
  std::vector<nnz_index> offsets;
  std::vector<state_index> columns;
  std::vector<real> values;
};

inline tra_arrays parse_tra(std::string_view text, const std::string& source, const prism_read_options& options,
                            std::vector<std::string>* actions) {
  line_reader in(text, source);
  if (!in.next_line())
    throw error({.message = "empty transition file", .where = source_location{source}, .expected = "a line \"states transitions\""});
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
    throw error({.message = "fewer transitions than the header announces", .where = source_location{source, in.line_number()},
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
      throw error({.message = "state " + std::to_string(s) + " has no outgoing transition", .where = source_location{source},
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
                   .where = source_location{source, first_line[s], 1},
                   .expected = "1 within " + io_detail::format_real(options.tolerance),
                   .found = detail::number(sum),
                   .hint = "the row starts at this line"});
  }
  if (actions) *actions = any_action ? std::move(merged_actions) : std::vector<std::string>{};
  return {num_states, std::move(out_offsets), std::move(columns), std::move(values)};
}

}  // namespace dtplan::detail::prism_text
