#pragma once
/// \file
/// Cassandra's `.pomdp` and `.mdp` files: read and write.
///
/// Reading follows the whole grammar as the standard benchmark files use it (see
/// io/detail_cassandra.hpp for the grammar): preamble keys in any order, `discount` missing
/// (then 1, with a warning) or integer, `values: reward|cost` (costs are negated and
/// `metadata().rewards_were_costs` is set), anonymous or named states/actions/observations,
/// indices used with names, every `start` form (vector, `uniform`, a state, `include:`,
/// `exclude:`, none = uniform), T/O/R in single-entry, row and matrix forms, `identity`,
/// `uniform`, `reset`, `*` wildcards, later statements overriding earlier ones, comments anywhere.
/// A file without `observations:` is an MDP.
///
/// Rewards: the file's R(a, s, s′, o) is kept in `cassandra_model::rewards`; the model holds
/// the expected immediate reward R(s, a) = Σ_s′ T(s′|s,a) Σ_o O(o|a,s′) R(a,s,s′,o), which is what
/// every dtplan solver uses.
///
/// Errors name file, line and column, what was expected and what was found. A T or O row (or the
/// start belief) whose sum is further than `cassandra_options::tolerance` from one is an error
/// naming the row and its sum; within the tolerance it is renormalised, with a warning.
///
/// Writing emits a canonical sparse form (single-entry statements, non-zeros only, shortest exact
/// decimal values unless a precision is chosen) that dtplan and SARSOP read back to the same model;
/// names are kept when the model has them. R(s, a) is written as `R: a : s : * : * r`.
///
/// Complexity: reading is linear in the file size plus O(nnz log(row length)) to resolve overrides;
/// memory beyond the final model is the assignment log (16 bytes per T/O value in the file); files are
/// memory-mapped and their pages handed back as the reader passes them, so the text never sits in memory whole.
#include <dtplan/io/detail_cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <variant>

namespace dtplan {

/// Parses Cassandra text; `file_name` is used in error messages.
[[nodiscard]] inline cassandra_model parse_cassandra(std::string_view text, const std::string& file_name = {},
                                                     const cassandra_options& options = {}) {
  return io_detail::cassandra_parser(text, file_name, options).parse();
}

/// Reads a `.pomdp` or `.mdp` file, keeping the file's rewards and the warnings.
[[nodiscard]] inline cassandra_model read_cassandra(const std::filesystem::path& path,
                                                    const cassandra_options& options = {}) {
  io_detail::mapped_text text(path);
  return io_detail::cassandra_parser(text.view(), path.string(), options,
                                     [&text](const char* p) { text.release_before(p); })
      .parse();
}

/// Reads a Cassandra `.pomdp` file. Throws `error` if the file has no `observations:` (it is an MDP).
[[nodiscard]] inline sparse_pomdp read_pomdp(const std::filesystem::path& path, const cassandra_options& options = {}) {
  cassandra_model m = read_cassandra(path, options);
  if (!m.is_pomdp())
    throw error({.message = "the file is an MDP, not a POMDP", .where = source_location{.file = path.string()},
                 .expected = "an 'observations:' line in the preamble", .found = "none",
                 .hint = "read it with read_mdp, or read_model"});
  return std::get<sparse_pomdp>(std::move(m.model));
}

/// Reads a Cassandra `.mdp` file. Throws `error` if the file declares observations (it is a POMDP).
[[nodiscard]] inline sparse_mdp read_mdp(const std::filesystem::path& path, const cassandra_options& options = {}) {
  cassandra_model m = read_cassandra(path, options);
  if (m.is_pomdp())
    throw error({.message = "the file is a POMDP, not an MDP", .where = source_location{.file = path.string()},
                 .expected = "no 'observations:' line", .found = "observations",
                 .hint = "read it with read_pomdp (its as_mdp() is the underlying MDP), or read_model"});
  return std::get<sparse_mdp>(std::move(m.model));
}

/// How the writers format values.
struct cassandra_write_options {
  int precision = 0;  ///< 0: the shortest decimal that reads back exactly; otherwise `%.<precision>g`
};

namespace io_detail {

inline bool valid_cassandra_name(std::string_view w) {
  if (w.empty() || !((w[0] >= 'a' && w[0] <= 'z') || (w[0] >= 'A' && w[0] <= 'Z'))) return false;
  for (char c : w)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_'))
      return false;
  for (const char* k : {"T", "O", "R", "discount", "values", "states", "actions", "observations", "start", "reward",
                        "cost", "uniform", "identity", "reset", "include", "exclude"})
    if (w == k) return false;
  return true;
}

/// The names to write, or none when they are absent, of the wrong count, not valid identifiers or repeated.
inline std::vector<std::string> writable_names(const std::vector<std::string>& names, std::size_t count) {
  if (names.size() != count) return {};
  std::unordered_map<std::string_view, int> seen;
  for (const auto& n : names)
    if (!valid_cassandra_name(n) || !seen.emplace(n, 0).second) return {};
  return names;
}

inline void write_cassandra(const sparse_mdp& m, const sparse_pomdp* pomdp, std::ostream& out,
                            const cassandra_write_options& options) {
  const auto num = [&](real x) { return format_real(x, options.precision); };
  const auto& meta = m.metadata();
  const std::uint32_t n = m.num_states(), na = m.num_actions();
  const auto states = writable_names(meta.state_names, n);
  const auto actions = writable_names(meta.action_names, na);
  const auto observations = pomdp ? writable_names(meta.observation_names, pomdp->num_observations())
                                  : std::vector<std::string>{};
  auto name = [](const std::vector<std::string>& names, std::uint32_t i) {
    return names.empty() ? std::to_string(i) : names[i];
  };
  auto list = [&](const char* key, const std::vector<std::string>& names, std::size_t count) {
    out << key << ':';
    if (names.empty()) {
      out << ' ' << count << '\n';
      return;
    }
    std::size_t width = 0;
    for (const auto& s : names) {
      if (width > 100) out << "\n ", width = 0;
      out << ' ' << s;
      width += s.size() + 1;
    }
    out << '\n';
  };
  const bool costs = meta.rewards_were_costs;
  out << "# written by dtplan" << (meta.source.empty() ? "" : " from " + meta.source) << "\n";
  out << "discount: " << num(m.discount()) << '\n';
  out << "values: " << (costs ? "cost" : "reward") << '\n';
  list("states", states, n);
  list("actions", actions, na);
  if (pomdp) list("observations", observations, pomdp->num_observations());

  const sparse_distribution& b = m.initial_distribution();
  bool uniform = b.size() == n;
  for (std::size_t k = 0; uniform && k < b.size(); ++k) uniform = b.probability(k) == b.probability(0);
  if (uniform) {
    out << "start: uniform\n";
  } else {
    out << "start:";
    std::size_t k = 0;
    for (std::uint32_t s = 0; s < n; ++s) {
      if (s % 16 == 0) out << "\n";
      else out << ' ';
      if (k < b.size() && b.index(k) == s) out << num(b.probability(k++));
      else out << '0';
    }
    out << '\n';
  }
  out << '\n';
  for (std::uint32_t a = 0; a < na; ++a)
    for (std::uint32_t s = 0; s < n; ++s)
      for (auto [s2, p] : m.transition(s, a))
        out << "T: " << name(actions, a) << " : " << name(states, s) << " : " << name(states, s2) << ' ' << num(p) << '\n';
  if (pomdp) {
    out << '\n';
    for (std::uint32_t a = 0; a < na; ++a)
      for (std::uint32_t s2 = 0; s2 < n; ++s2)
        for (auto [o, p] : pomdp->observation(a, s2))
          out << "O: " << name(actions, a) << " : " << name(states, s2) << " : " << name(observations, o) << ' '
              << num(p) << '\n';
  }
  out << '\n';
  for (std::uint32_t a = 0; a < na; ++a)
    for (std::uint32_t s = 0; s < n; ++s) {
      const real r = m.reward(s, a);
      if (r != 0.0)
        out << "R: " << name(actions, a) << " : " << name(states, s) << " : * : * " << num(costs ? -r : r) << '\n';
    }
  if (!out) throw error("error while writing a Cassandra file");
}

}  // namespace io_detail

/// Writes a POMDP in Cassandra's format.
inline void write_pomdp(const sparse_pomdp& m, std::ostream& out, const cassandra_write_options& options = {}) {
  io_detail::write_cassandra(m.as_mdp(), &m, out, options);
}
/// Writes a POMDP to a file, through a temporary file renamed into place.
inline void write_pomdp(const sparse_pomdp& m, const std::filesystem::path& path,
                        const cassandra_write_options& options = {}) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_pomdp(m, out, options); });
}
/// Writes an MDP in Cassandra's format (no `observations:` line, no O statements).
inline void write_mdp(const sparse_mdp& m, std::ostream& out, const cassandra_write_options& options = {}) {
  io_detail::write_cassandra(m, nullptr, out, options);
}
/// Writes an MDP to a file, through a temporary file renamed into place.
inline void write_mdp(const sparse_mdp& m, const std::filesystem::path& path, const cassandra_write_options& options = {}) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_mdp(m, out, options); });
}

}  // namespace dtplan
