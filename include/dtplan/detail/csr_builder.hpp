#pragma once
/// \file
/// Internal: collects (row, column, value) triplets and packs them into CSR,
/// summing duplicates. Shared by the model builders.
#include <dtplan/fwd.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dtplan::detail {

struct csr_arrays {
  std::vector<nnz_index> offsets;
  std::vector<std::uint32_t> columns;
  std::vector<real> values;
};

class csr_builder {
 public:
  explicit csr_builder(std::size_t num_rows) : num_rows_(num_rows) {}

  void add(std::size_t row, std::uint32_t column, real value) { triplets_.push_back({row, column, value}); }
  [[nodiscard]] std::size_t num_rows() const noexcept { return num_rows_; }

  /// Counting sort by row, then sort each row by column and merge duplicates.
  /// Zero values are kept out: explicit zeros carry no information in a transition table.
  [[nodiscard]] csr_arrays pack() && {
    csr_arrays out;
    out.offsets.assign(num_rows_ + 1, 0);
    for (const auto& t : triplets_) ++out.offsets[t.row + 1];
    for (std::size_t r = 0; r < num_rows_; ++r) out.offsets[r + 1] += out.offsets[r];
    std::vector<nnz_index> cursor(out.offsets.begin(), out.offsets.end() - 1);
    std::vector<std::pair<std::uint32_t, real>> entries(triplets_.size());
    for (const auto& t : triplets_) entries[cursor[t.row]++] = {t.column, t.value};
    triplets_.clear();
    triplets_.shrink_to_fit();

    out.columns.reserve(entries.size());
    out.values.reserve(entries.size());
    nnz_index write = 0;
    for (std::size_t r = 0; r < num_rows_; ++r) {
      const auto first = entries.begin() + static_cast<std::ptrdiff_t>(out.offsets[r]);
      const auto last = entries.begin() + static_cast<std::ptrdiff_t>(out.offsets[r + 1]);
      std::sort(first, last, [](const auto& a, const auto& b) { return a.first < b.first; });
      out.offsets[r] = write;
      for (auto it = first; it != last;) {
        const std::uint32_t column = it->first;
        real sum = 0.0;
        for (; it != last && it->first == column; ++it) sum += it->second;
        if (sum != 0.0) {
          out.columns.push_back(column);
          out.values.push_back(sum);
          ++write;
        }
      }
    }
    out.offsets[num_rows_] = write;
    return out;
  }

 private:
  struct triplet {
    std::size_t row;
    std::uint32_t column;
    real value;
  };
  std::size_t num_rows_;
  std::vector<triplet> triplets_;
};

}  // namespace dtplan::detail
