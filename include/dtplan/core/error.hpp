#pragma once
/// \file
/// The error type of dtplan: where (file, line, column), what was expected,
/// what was found, and a hint on how to fix it.
#include <concepts>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace dtplan {

/// A position in an input: a file, a line and a column (1-based; 0 means unknown).
struct source_location {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;

  /// "file:line:col", leaving out the parts that are unknown.
  [[nodiscard]] std::string to_string() const {
    // Appended piece by piece: GCC 12's -Wrestrict misfires on `"literal" + std::string&&`.
    std::string out = file;
    if (line != 0) {
      out += out.empty() ? "line " : ":";
      out += std::to_string(line);
      if (column != 0) {
        out += ':';
        out += std::to_string(column);
      }
    }
    return out;
  }
};

/// Every error dtplan throws. `what()` reads
/// "file:line:col: message: expected X, found Y; hint: H" with the empty parts left out.
class error : public std::runtime_error {
 public:
  struct details {
    std::string message;
    // Value-initialised, not `where{}`: GCC 12 (not clang) destroys a member aggregate that was
    // brace-initialised from its default member initializer twice when a later member's
    // initialisation throws (a std::bad_alloc building `found` or `hint`), the cause of its
    // -Wmaybe-uninitialized warnings at every `error({.message = ..., .found = ...})`. A caller
    // that gives the position writes `.where = source_location{...}` for the same reason.
    source_location where = source_location();
    std::string expected{};
    std::string found{};
    std::string hint{};
  };

  explicit error(details d) : std::runtime_error(format(d)), details_(std::move(d)) {}
  /// A template, so that a braced `error({.message = ...})` can only mean `details`.
  template <class S>
    requires std::convertible_to<S, std::string>
  explicit error(S&& message) : error(details{.message = std::string(std::forward<S>(message))}) {}

  [[nodiscard]] const std::string& message() const noexcept { return details_.message; }
  [[nodiscard]] const source_location& where() const noexcept { return details_.where; }
  [[nodiscard]] const std::string& expected() const noexcept { return details_.expected; }
  [[nodiscard]] const std::string& found() const noexcept { return details_.found; }
  [[nodiscard]] const std::string& hint() const noexcept { return details_.hint; }

 private:
  static std::string format(const details& d) {
    std::string out = d.where.to_string();
    if (!out.empty()) out += ": ";
    out += d.message;
    if (!d.expected.empty()) {
      out += d.message.empty() ? "expected " : ": expected ";
      out += d.expected;
    }
    if (!d.found.empty()) {
      out += d.expected.empty() ? ": found " : ", found ";
      out += d.found;
    }
    if (!d.hint.empty()) {
      out += "; hint: ";
      out += d.hint;
    }
    return out;
  }

  details details_;
};

}  // namespace dtplan
