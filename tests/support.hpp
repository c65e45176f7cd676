#pragma once
// Shared by the test suites: where the data lives, and how a test that needs
// the public benchmark files reports itself skipped when they are absent (ctest
// shows it as skipped), or fails when DTPLAN_REQUIRE_BENCHMARK_DATA is on.
#include <doctest/doctest.h>

#include <filesystem>
#include <optional>
#include <string>

namespace dtplan::test {

/// tests/data in the source tree (models the project writes itself).
inline std::filesystem::path data_dir() { return DTPLAN_TEST_DATA; }

/// The public benchmark models (shared/benchmarks), or nothing when not configured or absent. Defined in
/// test_main.cpp, the one file that sees the configured DTPLAN_BENCHMARK_DATA (changing it rebuilds only that).
std::optional<std::filesystem::path> benchmark_dir();

/// A benchmark file, or nothing; the caller then marks the test skipped.
inline std::optional<std::filesystem::path> benchmark_file(const std::string& relative) {
  const auto dir = benchmark_dir();
  if (!dir || !std::filesystem::exists(*dir / relative)) return std::nullopt;
  return *dir / relative;
}

/// The exit status of a test executable whose test cases were all skipped (ctest's SKIP_RETURN_CODE).
inline constexpr int skip_return_code = 77;

/// Whether missing benchmark data is a failure rather than a skip: the environment variable
/// DTPLAN_REQUIRE_BENCHMARK_DATA when set (anything but "", "0" or "OFF" is on), else the CMake option of
/// that name. Defined in test_main.cpp.
bool benchmark_data_required();

/// Records the running test case as skipped (test_main.cpp turns a run of only skipped ones into exit 77).
void mark_skipped();

}  // namespace dtplan::test

/// Needs benchmark data: when `condition` is false, skips the current test case (ctest shows it skipped) and
/// returns from it — or, when benchmark data is required (DTPLAN_REQUIRE_BENCHMARK_DATA), fails it.
#define DTPLAN_SKIP_UNLESS(condition, reason)                                                         \
  do {                                                                                                \
    if (!(condition)) {                                                                               \
      if (::dtplan::test::benchmark_data_required())                                                  \
        FAIL("benchmark data required (DTPLAN_REQUIRE_BENCHMARK_DATA) but missing: " << reason);      \
      ::dtplan::test::mark_skipped();                                                                 \
      MESSAGE("skipped: " << reason);                                                                 \
      return;                                                                                         \
    }                                                                                                 \
  } while (false)

/// Needs something the build may leave out (the dtplan tool without DTPLAN_BUILD_EXAMPLES): a skip, never a
/// failure.
#define DTPLAN_SKIP_UNLESS_BUILT(condition, reason)                                                   \
  do {                                                                                                \
    if (!(condition)) {                                                                               \
      ::dtplan::test::mark_skipped();                                                                 \
      MESSAGE("skipped: " << reason);                                                                 \
      return;                                                                                         \
    }                                                                                                 \
  } while (false)

/// One of several benchmark files a test case loops over is absent: a message, or a failure (the loop goes on)
/// when benchmark data is required. A test case with nothing at all to run uses DTPLAN_SKIP_UNLESS first.
#define DTPLAN_PARTLY_ABSENT(reason)                                                                  \
  do {                                                                                                \
    if (::dtplan::test::benchmark_data_required())                                                    \
      FAIL_CHECK("benchmark data required (DTPLAN_REQUIRE_BENCHMARK_DATA) but missing: " << reason);     \
    else                                                                                              \
      MESSAGE("absent, not tested: " << reason);                                                      \
  } while (false)
