// Ctrl-C during a long solve: the tool stops at the solver's next check, prints the bounds it had
// reached, writes no result file (nothing truncated, nothing that looks whole and is not), and
// exits with 130.
#include "../cli_support.hpp"
#include "../support.hpp"

#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using dtplan::test::quoted;

namespace {
fs::path config_dir() { return dtplan::test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs"; }

/// Runs the tool with `arguments` in the background, sends SIGINT once its standard error shows
/// `started` (a progress line of the running solver: the signal must find it running, however fast
/// the machine), and returns "status=N". Standard output goes to `stdout_file`.
std::string interrupted_run(const std::string& arguments, const std::string& started, const fs::path& stdout_file) {
  const fs::path err = stdout_file.string() + ".err";
  const std::string script = "( " + dtplan::test::tool().string() + " " + arguments + " > " + quoted(stdout_file) +
                             " 2> " + quoted(err) + " & pid=$!; for i in $(seq 1 1200); do grep -q -e " +
                             "'" + started + "' " + quoted(err) +
                             " && break; sleep 0.05; done; kill -INT $pid 2>/dev/null; wait $pid; echo status=$? )";
  return dtplan::test::shell_output(script);
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("dtplan solve: Ctrl-C stops SARSOP with its bounds, exit 130, no policy file") {
  DTPLAN_SKIP_UNLESS_BUILT(fs::exists(dtplan::test::tool()), "the dtplan tool is not built");
  const fs::path dir = fs::temp_directory_path() / "dtplan_interrupt_solve";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // precision 0 never converges: only the signal (or the 60 s limit) can stop it
  const std::string status =
      interrupted_run("solve " + quoted(dtplan::test::data_dir() / "grid.pomdp") +
                          " --algorithm sarsop --precision 0 --timeout 60 --json --progress --policy " +
                          quoted(dir / "grid.policy"),
                      "^ *[1-9][0-9]*[.]", dir / "out.json");  // a progress line at 1 s or later
  CHECK(status.find("status=130") != std::string::npos);
  const auto j = nlohmann::json::parse(text_of(dir / "out.json"));
  CHECK(j["status"] == "interrupted");
  CHECK(j["lower"].get<double>() <= j["upper"].get<double>());  // the bounds reached, sound as at any stop
  CHECK(j["iterations"].get<std::size_t>() > 0);
  CHECK_FALSE(fs::exists(dir / "grid.policy"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  CHECK(files == 2);  // out.json and its .err only: no temporary left behind
}

TEST_CASE("dtplan catch --out DIR: Ctrl-C during the plan leaves no policy and no partial file in DIR") {
  DTPLAN_SKIP_UNLESS_BUILT(fs::exists(dtplan::test::tool()), "the dtplan tool is not built");
  const fs::path dir = fs::temp_directory_path() / "dtplan_interrupt_catch";
  fs::remove_all(dir);
  // The Figure 6 arm row as a POMDP (the ball's sample seen through noise): seconds of SARSOP, not one.
  nlohmann::json c = nlohmann::json::parse(text_of(config_dir() / "fig6_arm_s1.json"));
  c["name"] = "pomdp_arm";
  c["model"] = "pomdp";
  c["observation"] = {{"sigma", 1.0}, {"neighbours", 2}};
  c.erase("simulator");
  const fs::path config = fs::temp_directory_path() / "dtplan_interrupt_pomdp_arm.json";
  std::ofstream(config) << c.dump(1);
  const std::string status = interrupted_run("catch " + quoted(config) + " --out " + quoted(dir) +
                                                 " --precision 0 --timeout 60 --model-files none --json",
                                             "\\[catch\\] solve: *[0-9]", fs::temp_directory_path() / "dtplan_interrupt_catch.json");
  CHECK(status.find("status=130") != std::string::npos);
  if (!fs::exists(dir)) return;  // stopped before it made the directory: nothing written either
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    INFO(name);
    CHECK(name.find(".tmp-") == std::string::npos);  // no temporary
    CHECK(e.path().extension() != ".policy");        // no policy of an unfinished plan
    CHECK(name.find("bounds.csv") == std::string::npos);
  }
}
