#pragma once
/// \file
/// Internal: the T and O tables of a Cassandra file as its statements assign them, and their packing
/// into CSR arrays. Syntax-free: statements reach a table only through `assign` and `clear`.
///
/// Later statements override earlier ones cell by cell. Rather than a dense table, each assignment is
/// logged; a per-row "cleared at" mark makes the entries before it void, so a wildcard that resets a
/// whole table costs one mark per row, and `pack` keeps, per cell, the latest assignment that counts.
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/cassandra_diagnostics.hpp>
#include <dtplan/io/detail_text.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::io_detail {

/// A table under construction: rows of (action, state) pairs, columns of next states or observations.
struct table_log {
  struct entry {  // 16 bytes: the log is the reader's main memory cost beyond the model
    std::uint32_t row;
    std::uint32_t column;
    real value;
  };
  std::vector<entry> log;
  std::vector<std::size_t> clear_at;    ///< per row: entries before this log position no longer count
  std::vector<std::uint32_t> row_line;  ///< per row: the last line of a statement that set it (for errors)

  void resize(std::size_t rows) {
    clear_at.assign(rows, 0);
    row_line.assign(rows, 0);
  }
  void assign(std::uint32_t row, std::uint32_t column, real value, std::uint32_t line) {
    log.push_back({row, column, value});
    row_line[row] = line;
  }
  void clear(std::uint32_t row) { clear_at[row] = log.size(); }
};

/// A packed table: CSR arrays with each cell's latest value, zeros dropped.
struct packed_table {
  std::vector<nnz_index> offsets;
  std::vector<std::uint32_t> columns;
  std::vector<real> values;
  std::vector<std::uint32_t> row_line;  ///< line of the last statement that set the row, 0 if none
};

/// Packs a log (and frees it): a counting sort by row, then per row a stable sort by column.
inline packed_table pack(table_log& t, std::size_t rows) {
  packed_table out;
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

/// Checks (and renormalises) every row of table `table` ("T" or "O"); `describe_row(r)` names row r in errors.
template <class Describe>
void check_rows(packed_table& t, const char* table, cassandra_diagnostics& diagnostics, Describe&& describe_row) {
  const cassandra_options& options = diagnostics.options;
  std::size_t renormalised = 0;
  real worst = 0.0;
  const std::size_t rows = t.offsets.size() - 1;
  for (std::size_t r = 0; r < rows; ++r) {
    real sum = 0.0;
    for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) sum += t.values[k];
    const real deviation = std::abs(sum - 1.0);
    if (!(deviation <= options.tolerance)) {
      if (t.offsets[r] == t.offsets[r + 1])
        diagnostics.fail_line(0, std::string("no ") + table + " probabilities for " + describe_row(r),
                              "a distribution summing to 1", "no non-zero entry",
                              std::string("give the row with ") + (table[0] == 'O' ? "an " : "a ") + table +
                                  ": statement, or cover it with a '*' wildcard");
      diagnostics.fail_line(t.row_line[r], std::string(table) + " probabilities of " + describe_row(r) + " do not sum to one",
                            "a sum of 1 within " + format_real(options.tolerance), "sum " + format_real(sum),
                            "the line is that of the last statement setting this row; later statements override earlier ones");
    }
    if (deviation > 1e-12 && options.renormalise) {
      for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) t.values[k] /= sum;
      ++renormalised;
      worst = std::max(worst, deviation);
    }
  }
  if (renormalised != 0)
    diagnostics.warn("renormalised " + std::to_string(renormalised) + " " + table + " row" + (renormalised == 1 ? "" : "s") +
                     " whose sums differed from one by up to " + format_real(worst) + " (within the tolerance " +
                     format_real(options.tolerance) + ")");
}

}  // namespace dtplan::io_detail
