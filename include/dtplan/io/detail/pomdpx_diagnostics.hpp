#pragma once
/// \file
/// Internal: what the three steps of reading POMDPX (document, compile, flatten) share: the file name
/// and options, errors that name the element, and one budget of table cells for all three, so a file
/// cannot pass each step's limit alone and still exhaust memory in sum.
#include <dtplan/io/cassandra_model.hpp>
#include <dtplan/io/detail/xml.hpp>

#include <cstddef>
#include <string>
#include <utility>

namespace dtplan::io_detail {

struct pomdpx_diagnostics {
  std::string file;
  const cassandra_options& options;
  std::size_t cells = 0;  ///< table cells charged so far

  [[noreturn]] void fail(const std::string& element, std::string message, std::string expected = {},
                         std::string found = {}, std::string hint = {}) const {
    fail_in_element(file, element, std::move(message), std::move(expected), std::move(found), std::move(hint));
  }
  void warn(std::string text) const {
    std::string full = file + ": warning: " + text;
    if (options.on_warning) options.on_warning(full);
  }
  void charge(std::size_t n, const std::string& where) {
    cells += n;
    if (cells > 4 * options.max_entries)
      fail(where, "the file expands to more table cells than the reader's limit",
           "at most " + std::to_string(4 * options.max_entries) + " (4 · cassandra_options::max_entries)");
  }
};

}  // namespace dtplan::io_detail
