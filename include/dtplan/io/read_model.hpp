#pragma once
/// \file
/// `read_model(path)`: reads any model file dtplan knows, choosing the reader by extension and content.
///
/// `.pomdpx` (or text starting with '<') → POMDPX → `sparse_pomdp`; otherwise Cassandra's format:
/// a file with `observations:` → `sparse_pomdp`, without → `sparse_mdp` (so `.pomdp`, `.POMDP` and
/// `.mdp` all work, whatever their case).
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/pomdpx.hpp>

#include <filesystem>
#include <variant>

namespace dtplan {

[[nodiscard]] inline std::variant<sparse_mdp, sparse_pomdp> read_model(const std::filesystem::path& path,
                                                                       const cassandra_options& options = {}) {
  io_detail::mapped_text mapped(path);
  const std::string_view text = mapped.view();
  const auto first = text.find_first_not_of(" \t\r\n");
  if (io_detail::lower_extension(path) == ".pomdpx" || (first != std::string_view::npos && text[first] == '<'))
    return parse_pomdpx(text, path.string(), options);
  cassandra_model m = io_detail::cassandra_parser(text, path.string(), options,
                                                  [&mapped](const char* p) { mapped.release_before(p); })
                          .parse();
  return std::move(m.model);
}

}  // namespace dtplan
