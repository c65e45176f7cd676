#pragma once
/// \file
/// Internal: where the Cassandra reader's errors and warnings go. Apart from the lexer so that the
/// syntax-free table code (cassandra_tables.hpp) can report a row by line without knowing tokens.
#include <dtplan/core/error.hpp>
#include <dtplan/io/cassandra_model.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::io_detail {

struct cassandra_diagnostics {
  std::string file;
  const cassandra_options& options;
  std::vector<std::string> warnings{};

  /// An error located by line only: a row or list whose fault is known after its last token.
  [[noreturn]] void fail_line(std::size_t line, std::string message, std::string expected, std::string found,
                              std::string hint = {}) const {
    throw error({.message = std::move(message), .where = source_location{.file = file, .line = line},
                 .expected = std::move(expected), .found = std::move(found), .hint = std::move(hint)});
  }

  void warn(std::string text) {
    std::string full = file.empty() ? text : file + ": warning: " + text;
    if (options.on_warning) options.on_warning(full);
    warnings.push_back(std::move(full));
  }
};

}  // namespace dtplan::io_detail
