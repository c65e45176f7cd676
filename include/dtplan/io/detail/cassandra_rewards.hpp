#pragma once
/// \file
/// Internal: R(s, a) from a Cassandra file's R(a, s, s′, o) statements, as the expectation under the
/// packed T and O tables: R(s, a) = Σ_s′ T(s′|s,a) Σ_o O(o|a,s′) R(a,s,s′,o).
///
/// A cell's value is that of the latest statement matching it. Statements are indexed by which of the
/// four fields they fix (16 masks), so a lookup is one hash probe per mask in use rather than a scan of
/// every statement; the sums over s′ and o run only when some statement fixes them.
#include <dtplan/fwd.hpp>
#include <dtplan/io/cassandra_model.hpp>
#include <dtplan/io/detail/cassandra_diagnostics.hpp>
#include <dtplan/io/detail/cassandra_preamble.hpp>
#include <dtplan/io/detail/cassandra_tables.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dtplan::io_detail {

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

/// R(s, a) for every row s·|A| + a; `o` is null for an MDP.
inline std::vector<real> expected_rewards(const std::vector<cassandra_reward>& statements, const cassandra_preamble& pre,
                                          const packed_table& t, const packed_table* o,
                                          const cassandra_diagnostics& diagnostics) {
  constexpr std::uint32_t wild = cassandra_wild;
  const std::uint32_t num_states = pre.num_states, num_actions = pre.num_actions;
  const std::size_t max_entries = diagnostics.options.max_entries;
  const std::size_t rows = std::size_t{num_states} * num_actions;
  std::vector<real> out(rows, 0.0);
  if (statements.empty()) return out;
  std::array<std::unordered_map<reward_key, std::pair<real, std::uint32_t>, reward_key_hash>, 16> maps;
  std::array<bool, 16> used{};
  bool needs_next = false, needs_obs = false;
  for (std::uint32_t k = 0; k < statements.size(); ++k) {
    const auto& r = statements[k];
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
    for (std::uint32_t s = 0; s < num_states; ++s)
      for (std::uint32_t a = 0; a < num_actions; ++a) {
        const std::size_t r = std::size_t{s} * num_actions + a;
        for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) {
          const std::size_t orow = std::size_t{a} * num_states + t.columns[k];
          work += o->offsets[orow + 1] - o->offsets[orow];
        }
      }
    if (work > 4 * max_entries)
      diagnostics.fail_line(0, "observation-dependent rewards need too many evaluations for the reader's limit",
                            "at most " + std::to_string(4 * max_entries) + " (T, O) entry pairs", std::to_string(work),
                            "raise cassandra_options::max_entries if the model is genuine");
  }
  for (std::uint32_t s = 0; s < num_states; ++s)
    for (std::uint32_t a = 0; a < num_actions; ++a) {
      const std::size_t r = std::size_t{s} * num_actions + a;
      if (!needs_next && !needs_obs) {
        out[r] = lookup(a, s, 0, 0);
        continue;
      }
      real total = 0.0;
      for (nnz_index k = t.offsets[r]; k < t.offsets[r + 1]; ++k) {
        const std::uint32_t s2 = t.columns[k];
        real inner = 0.0;
        if (needs_obs && o != nullptr) {
          const std::size_t orow = std::size_t{a} * num_states + s2;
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

}  // namespace dtplan::io_detail
