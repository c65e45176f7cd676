#pragma once
// Shared by the test suites: where the data lives, and how a test that needs
// the public benchmark files reports itself skipped when they are absent.
#include <doctest/doctest.h>

#include <filesystem>
#include <optional>
#include <string>

namespace dtplan::test {

/// tests/data in the source tree (models the project writes itself).
inline std::filesystem::path data_dir() { return DTPLAN_TEST_DATA; }

/// The public benchmark models (shared/benchmarks), or nothing when not configured or absent.
inline std::optional<std::filesystem::path> benchmark_dir() {
  const std::filesystem::path dir = DTPLAN_BENCHMARK_DATA;
  if (dir.empty() || !std::filesystem::is_directory(dir)) return std::nullopt;
  return dir;
}

/// A benchmark file, or nothing; the caller then marks the test skipped.
inline std::optional<std::filesystem::path> benchmark_file(const std::string& relative) {
  const auto dir = benchmark_dir();
  if (!dir || !std::filesystem::exists(*dir / relative)) return std::nullopt;
  return *dir / relative;
}

}  // namespace dtplan::test

/// Marks the current test case skipped (doctest's skip decorator is static; this
/// one is decided at run time) and returns from it.
#define DTPLAN_SKIP_UNLESS(condition, reason)                    \
  do {                                                           \
    if (!(condition)) {                                          \
      MESSAGE("skipped: " << reason);                            \
      return;                                                    \
    }                                                            \
  } while (false)
