// The tests' main: doctest's, plus the bookkeeping of skipped test cases.
//
// A test case that lacks what it needs (DTPLAN_SKIP_UNLESS in support.hpp) records itself here. When every
// test case a run executed was skipped, the executable exits with test::skip_return_code, which
// tests/CMakeLists.txt registers as ctest's SKIP_RETURN_CODE: ctest runs one test case per process, so a skipped
// test case is shown as skipped, not passed. A run of several test cases prints how many were skipped; a run
// in which no test case ran at all fails.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "support.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

#ifndef DTPLAN_REQUIRE_BENCHMARK_DATA_DEFAULT
#define DTPLAN_REQUIRE_BENCHMARK_DATA_DEFAULT 0
#endif

namespace {
std::string current_test_case;
std::set<std::string> test_cases_run;
std::set<std::string> test_cases_skipped;

struct skip_listener : doctest::IReporter {
  explicit skip_listener(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats&) override {}
  void test_case_start(const doctest::TestCaseData& tc) override {
    current_test_case = tc.m_name;
    test_cases_run.insert(current_test_case);
  }
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};
}  // namespace

DOCTEST_REGISTER_LISTENER("dtplan_skips", 1, skip_listener);

namespace dtplan::test {

std::optional<std::filesystem::path> benchmark_dir() {
  const std::filesystem::path dir = DTPLAN_BENCHMARK_DATA;
  if (dir.empty() || !std::filesystem::is_directory(dir)) return std::nullopt;
  return dir;
}

bool benchmark_data_required() {
  if (const char* env = std::getenv("DTPLAN_REQUIRE_BENCHMARK_DATA"))
    return std::strcmp(env, "") != 0 && std::strcmp(env, "0") != 0 && std::strcmp(env, "OFF") != 0;
  return DTPLAN_REQUIRE_BENCHMARK_DATA_DEFAULT != 0;
}

void mark_skipped() { test_cases_skipped.insert(current_test_case); }

}  // namespace dtplan::test

int main(int argc, char** argv) {
  doctest::Context context(argc, argv);
  const int result = context.run();
  if (result != 0 || context.shouldExit()) return result;
  if (test_cases_run.empty()) {
    // A filter that matches nothing must not pass: doctest_discover_tests splits a test case name at ';' into
    // two ctest tests, each matching no test case.
    std::fputs("[dtplan] no test case ran: the filters match none (no ';' in test case names)\n", stderr);
    return 1;
  }
  if (test_cases_skipped.empty()) return result;
  std::fprintf(stderr, "[dtplan] %zu of %zu test cases skipped\n", test_cases_skipped.size(), test_cases_run.size());
  return test_cases_skipped.size() == test_cases_run.size() ? dtplan::test::skip_return_code : result;
}
