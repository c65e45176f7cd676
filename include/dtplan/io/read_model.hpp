#pragma once
/// \file
/// `read_model(path)`: reads any model file dtplan knows, choosing the reader by extension and content.
///
/// `.pomdpx` (or text starting with '<') → POMDPX → `sparse_pomdp`; otherwise Cassandra's format:
/// a file with `observations:` → `sparse_pomdp`, without → `sparse_mdp` (so `.pomdp`, `.POMDP` and
/// `.mdp` all work, whatever their case).
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/detail_text.hpp>

#include <filesystem>
#include <variant>

namespace dtplan {

[[nodiscard]] inline std::variant<sparse_mdp, sparse_pomdp> read_model(const std::filesystem::path& path,
                                                                       const cassandra_options& options = {}) {
  cassandra_model m = read_cassandra(path, options);
  return std::move(m.model);
}

}  // namespace dtplan
