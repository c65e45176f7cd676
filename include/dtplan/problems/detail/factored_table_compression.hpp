#pragma once
/// \file
/// Internal to `problems/catch_factored.hpp`: a table of a factored POMDPX document written compactly.
/// A table's rows (one per parent tuple, each a sparse row of (value, number)) become a default row per
/// value of a few parents, the subset of parents chosen as the one that writes fewest entries, then the
/// rows that differ from it as overriding entries.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/factored_pomdpx.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dtplan::catch_factored_detail {

inline constexpr std::uint32_t any = std::numeric_limits<std::uint32_t>::max();
inline constexpr real tolerance = 1e-12;

/// Rows of a table, one per parent tuple: CSR of (value, number); a Func row has value 0.
struct rows {
  std::vector<std::size_t> offsets{0};
  std::vector<std::uint32_t> values;
  std::vector<real> numbers;
  [[nodiscard]] std::size_t size() const { return offsets.size() - 1; }
  void push(std::uint32_t v, real p) { values.push_back(v), numbers.push_back(p); }
  void end_row() { offsets.push_back(values.size()); }
  [[nodiscard]] std::string key(std::size_t r) const {
    const std::size_t b = offsets[r], n = offsets[r + 1] - b;
    std::string k(n * (sizeof(std::uint32_t) + sizeof(real)), '\0');
    std::memcpy(k.data(), values.data() + b, n * sizeof(std::uint32_t));
    std::memcpy(k.data() + n * sizeof(std::uint32_t), numbers.data() + b, n * sizeof(real));
    return k;
  }
  [[nodiscard]] bool same(std::size_t r, std::size_t q) const {
    const std::size_t n = offsets[r + 1] - offsets[r];
    if (n != offsets[q + 1] - offsets[q]) return false;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t x = offsets[r] + i, y = offsets[q] + i;
      if (values[x] != values[y] || !(std::abs(numbers[x] - numbers[y]) <= tolerance * (1.0 + std::abs(numbers[x]))))
        return false;
    }
    return true;
  }
  [[nodiscard]] bool zero(std::size_t r) const {
    for (std::size_t i = offsets[r]; i < offsets[r + 1]; ++i)
      if (numbers[i] != 0.0) return false;
    return true;
  }
};

/// A table to compress: its parents' sizes and names, its rows (row-major over the parents, the
/// last fastest), the variable's value names (empty for a reward Func), and which parents may be
/// merged into '*' for rows that differ from the default (in that order).
struct table_input {
  std::vector<std::uint32_t> sizes;
  std::vector<const std::vector<std::string>*> names;
  const rows* data = nullptr;
  const std::vector<std::string>* values = nullptr;
  std::vector<std::size_t> merge_order;
  std::vector<std::uint32_t> masks;  ///< the parent subsets to try for the defaults
};

struct override_entry {
  std::vector<std::uint32_t> digits;  // `any` for '*'
  std::size_t row;                    // the row written
  std::vector<std::uint32_t> zeros;   // values the defaults set that this row must clear (sparse rows)
};

struct compressed {
  std::vector<std::pair<std::vector<std::uint32_t>, std::size_t>> defaults;  // (digits with `any`, row)
  std::vector<override_entry> overrides;
  std::size_t entries = 0;
};

inline std::vector<std::uint32_t> digits_of(std::size_t r, const std::vector<std::uint32_t>& sizes) {
  std::vector<std::uint32_t> d(sizes.size());
  for (std::size_t i = sizes.size(); i-- > 0;) d[i] = static_cast<std::uint32_t>(r % sizes[i]), r /= sizes[i];
  return d;
}

inline bool dense(const table_input& t) { return t.values != nullptr && t.values->size() <= 16; }

inline std::size_t row_entries(const table_input& t, const rows& data, std::size_t row) {
  if (t.values == nullptr || dense(t)) return 1;
  return data.offsets[row + 1] - data.offsets[row];
}

/// Default rows per value of the parents in `mask`, the rows that differ as overrides, merged.
inline compressed compress_with(const table_input& t, std::uint32_t mask) {
  const rows& data = *t.data;
  const std::size_t n = data.size(), dims = t.sizes.size();
  const bool func = t.values == nullptr;
  // Group key: the masked digits as one number.
  std::vector<std::uint64_t> group(n);
  std::unordered_map<std::uint64_t, std::unordered_map<std::string, std::pair<std::size_t, std::size_t>>> counts;
  for (std::size_t r = 0; r < n; ++r) {
    const auto d = digits_of(r, t.sizes);
    std::uint64_t g = 0;
    for (std::size_t i = 0; i < dims; ++i)
      if (mask & (1u << i)) g = g * t.sizes[i] + d[i];
    group[r] = g;
    auto& c = counts[g][data.key(r)];
    if (c.second++ == 0) c.first = r;
  }
  compressed out;
  std::unordered_map<std::uint64_t, std::size_t> mode;  // group -> representative row
  for (const auto& [g, distinct] : counts) {
    std::size_t best = 0, best_row = 0;
    for (const auto& [k, c] : distinct)
      if (c.second > best || (c.second == best && c.first < best_row)) best = c.second, best_row = c.first;
    mode[g] = best_row;
  }
  // Defaults in the order of their first row.
  std::vector<std::pair<std::size_t, std::uint64_t>> order;
  for (const auto& [g, r] : mode) order.push_back({r, g});
  std::sort(order.begin(), order.end());
  for (const auto& [r, g] : order) {
    if (func && data.zero(r)) continue;  // a Func reads 0 where nothing is written
    auto d = digits_of(r, t.sizes);
    for (std::size_t i = 0; i < dims; ++i)
      if (!(mask & (1u << i))) d[i] = any;
    out.defaults.push_back({std::move(d), r});
    out.entries += row_entries(t, data, r);
  }
  // Overrides: every row unlike its group's default.
  std::vector<override_entry> list;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t def = mode[group[r]];
    if (data.same(r, def)) continue;
    override_entry e{digits_of(r, t.sizes), r, {}};
    if (!func && !dense(t))
      for (std::size_t i = data.offsets[def]; i < data.offsets[def + 1]; ++i) {
        const std::uint32_t v = data.values[i];
        bool kept = false;
        for (std::size_t j = data.offsets[r]; j < data.offsets[r + 1] && !kept; ++j) kept = data.values[j] == v;
        if (!kept) e.zeros.push_back(v);
      }
    list.push_back(std::move(e));
  }
  // Merge over each dimension in turn: all its values present with the same row -> '*'.
  for (std::size_t dim : t.merge_order) {
    std::unordered_map<std::string, std::vector<std::size_t>> by_rest;
    std::vector<std::string> keys(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::string k(dims * sizeof(std::uint32_t), '\0');
      auto d = list[i].digits;
      d[dim] = any;
      std::memcpy(k.data(), d.data(), k.size());
      keys[i] = k;
      by_rest[k].push_back(i);
    }
    std::vector<override_entry> merged;
    std::vector<bool> done(list.size(), false);
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (done[i]) continue;
      const auto& members = by_rest[keys[i]];
      bool all = members.size() == t.sizes[dim] && list[i].digits[dim] != any;
      for (std::size_t j : members) all = all && data.same(list[j].row, list[i].row);
      if (!all) {
        merged.push_back(list[i]);
        done[i] = true;
        continue;
      }
      override_entry e = list[i];
      e.digits[dim] = any;
      for (std::size_t j : members) {
        done[j] = true;
        e.zeros.insert(e.zeros.end(), list[j].zeros.begin(), list[j].zeros.end());
      }
      std::sort(e.zeros.begin(), e.zeros.end());
      e.zeros.erase(std::unique(e.zeros.begin(), e.zeros.end()), e.zeros.end());
      merged.push_back(std::move(e));
    }
    list.swap(merged);
  }
  for (const auto& e : list) out.entries += row_entries(t, data, e.row) + e.zeros.size();
  out.overrides = std::move(list);
  return out;
}

/// The compression with the fewest entries over the given subsets of the parents.
inline pomdpx_table compress(const table_input& t, std::string variable, std::vector<std::string> parents) {
  const std::size_t dims = t.sizes.size();
  std::optional<compressed> best;
  for (std::uint32_t mask : t.masks) {
    compressed c = compress_with(t, mask);
    if (!best || c.entries < best->entries) best = std::move(c);
  }
  pomdpx_table out{std::move(variable), std::move(parents), {}};
  const rows& data = *t.data;
  const auto instance = [&](const std::vector<std::uint32_t>& d) {
    std::vector<std::string> w;
    for (std::size_t i = 0; i < dims; ++i) w.push_back(d[i] == any ? "*" : (*t.names[i])[d[i]]);
    return w;
  };
  const auto write_row = [&](const std::vector<std::uint32_t>& d, std::size_t row) {
    auto w = instance(d);
    if (t.values == nullptr) {
      out.entries.push_back({std::move(w), {data.offsets[row + 1] > data.offsets[row] ? data.numbers[data.offsets[row]] : 0.0}, {}});
    } else if (dense(t)) {
      std::vector<real> p(t.values->size(), 0.0);
      for (std::size_t i = data.offsets[row]; i < data.offsets[row + 1]; ++i) p[data.values[i]] = data.numbers[i];
      w.push_back("-");
      out.entries.push_back({std::move(w), std::move(p), {}});
    } else {
      for (std::size_t i = data.offsets[row]; i < data.offsets[row + 1]; ++i) {
        auto e = w;
        e.push_back((*t.values)[data.values[i]]);
        out.entries.push_back({std::move(e), {data.numbers[i]}, {}});
      }
    }
  };
  for (const auto& [d, row] : best->defaults) write_row(d, row);
  for (const auto& e : best->overrides) {
    for (std::uint32_t v : e.zeros) {
      auto w = instance(e.digits);
      w.push_back((*t.values)[v]);
      out.entries.push_back({std::move(w), {0.0}, {}});
    }
    write_row(e.digits, e.row);
  }
  if (out.entries.empty()) {  // a Func that is zero everywhere
    std::vector<std::string> w(dims, "*");
    out.entries.push_back({std::move(w), {0.0}, {}});
  }
  return out;
}

inline std::vector<std::string> numbered(const char* prefix, std::size_t n) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

}  // namespace dtplan::catch_factored_detail
