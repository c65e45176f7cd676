#pragma once
// Shared by the tests that drive the dtplan tool end to end: where the built tool is, and running it.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace dtplan::test {

/// The dtplan tool built beside the tests (tests that need it are skipped when it is absent).
inline std::filesystem::path tool() { return std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / ".." / "bin" / "dtplan"; }

struct run_result {
  int status = -1;  ///< exit status, or -1 when the tool did not exit normally
  std::string out;  ///< standard output (standard error is discarded)
};

/// Runs the tool with `arguments` (passed through the shell) and collects its output and exit status.
inline run_result run(const std::string& arguments) {
  run_result r;
  const std::string command = tool().string() + " " + arguments + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, got);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs `command` through the shell; its standard output and error together.
inline std::string shell_output(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, got);
  ::pclose(pipe);
  return out;
}

/// The peers built beside the project (../shared/anchors from the source tree), or DTPLAN_ANCHORS.
inline std::filesystem::path anchors_dir() {
  if (const char* e = std::getenv("DTPLAN_ANCHORS"); e && *e) return e;
  return std::filesystem::path(DTPLAN_TEST_DATA) / ".." / ".." / ".." / "shared" / "anchors";
}

/// PRISM among the peers, when it and a Java runtime to run it are present.
inline bool prism_available() {
  return std::filesystem::exists(anchors_dir() / "prism" / "bin" / "prism") &&
         std::system("java -version >/dev/null 2>&1") == 0;
}

/// A path quoted for the shell.
inline std::string quoted(const std::filesystem::path& p) {
  std::string out = "'";  // appended: GCC 12's -Wrestrict misfires on "literal" + std::string
  out += p.string();
  out += '\'';
  return out;
}

}  // namespace dtplan::test
