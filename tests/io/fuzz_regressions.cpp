// Inputs the fuzzers found (tests/fuzz/regressions/, named READER-WHAT): each must now be read or
// refused with dtplan::error, never end in another exception, a crash or a hang.
#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/io/task_config.hpp>
#include <dtplan/verify/pctl_parser.hpp>

#include "../support.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace dtplan;
namespace fs = std::filesystem;

namespace {
std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Reads `text` with the reader its file name starts with; true when it was read or refused with a
/// dtplan::error (anything else escapes and fails the test).
bool read_or_refused(const std::string& name, const std::string& text) {
  try {
    if (name.starts_with("task_config")) (void)parse_task_config(text, name);
    else if (name.starts_with("drn")) (void)parse_drn(text, name);
    else if (name.starts_with("prism_tra")) (void)parse_prism_tra(text, name);
    else if (name.starts_with("appl_policy")) (void)parse_appl_policy(text, name);
    else if (name.starts_with("pctl")) {
      const pctl::property p = pctl::parse(text, name);
      const std::string printed = pctl::to_string(p);  // what is printed must parse back to itself
      if (pctl::to_string(pctl::parse(printed, "printed")) != printed) return false;
    }
    else return false;
  } catch (const error&) {
  }
  return true;
}
}  // namespace

TEST_CASE("fuzz regressions: every committed finding is read or refused with a dtplan::error") {
  const fs::path dir = test::data_dir() / ".." / "fuzz" / "regressions";
  REQUIRE(fs::is_directory(dir));
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    INFO(name);
    CHECK(read_or_refused(name, text_of(e.path())));
    ++n;
  }
  CHECK(n >= 1);
}

TEST_CASE("task configuration: a number past a double's range is malformed JSON, not an escaping exception") {
  try {
    (void)parse_task_config(R"({"workspace": {"step": [0.01e30802, 0.02, 0.02]}})", "big.json");
    FAIL("accepted");
  } catch (const error& e) {
    const std::string m = e.what();
    CHECK(m.find("big.json") != std::string::npos);
    CHECK(m.find("malformed JSON") != std::string::npos);
    CHECK(m.find("range of a double") != std::string::npos);
  }
}

TEST_CASE("PCTL: the printed form of a deeply nested property parses back (it nested twice as deep before)") {
  std::string text = "\"a\"";
  for (int i = 0; i < 200; ++i) text = "\"a\" => " + text;  // 200 right-nested implications
  const pctl::property p = pctl::parse("P>=0.5 [ F " + text + " ]");
  const std::string printed = pctl::to_string(p);
  CHECK(printed.find('(') == std::string::npos);  // right nesting needs no parentheses
  CHECK(pctl::to_string(pctl::parse(printed)) == printed);
  // Parentheses stay where the tree needs them.
  CHECK(pctl::to_string(pctl::parse("(\"a\" => \"b\") => \"c\"")) == "(\"a\" => \"b\") => \"c\"");
  CHECK(pctl::to_string(pctl::parse("\"a\" & (\"b\" | \"c\")")) == "\"a\" & (\"b\" | \"c\")");
  CHECK(pctl::to_string(pctl::parse("(\"a\" & \"b\") | \"c\"")) == "\"a\" & \"b\" | \"c\"");
  CHECK(pctl::to_string(pctl::parse("!(\"a\" | \"b\") & !\"c\"")) == "!(\"a\" | \"b\") & !\"c\"");
  CHECK(pctl::to_string(pctl::parse("\"a\" | (\"b\" | \"c\")")) == "\"a\" | (\"b\" | \"c\")");
}
