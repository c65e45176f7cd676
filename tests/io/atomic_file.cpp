// Files written whole or not at all: a committed file appears under its name complete; an
// exception, a failed stream or a discard leaves the target as it was and no temporary behind.
#include <dtplan/io/atomic_file.hpp>

#include "../support.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

using namespace dtplan;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dtplan_atomic_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string content(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
std::size_t entries(const fs::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}
}  // namespace

TEST_CASE("atomic_ofstream: nothing under the final name until committed, then the whole file") {
  const fs::path d = fresh_dir("commit");
  const fs::path target = d / "model.tra";
  {
    atomic_ofstream out(target);
    out << "2 2\n0 1 1\n";
    CHECK_FALSE(fs::exists(target));  // half-written: only the temporary exists
    CHECK(fs::exists(out.temporary()));
    CHECK(out.temporary().parent_path() == d);  // same directory: the rename is atomic
    out << "1 1 1\n";
    out.commit();
    CHECK_FALSE(fs::exists(out.temporary()));
  }
  CHECK(content(target) == "2 2\n0 1 1\n1 1 1\n");
  CHECK(entries(d) == 1);
  {  // the destructor commits a stream that ended normally
    atomic_ofstream out(target, durability::flushed);
    out << "replaced\n";
  }
  CHECK(content(target) == "replaced\n");
  CHECK(entries(d) == 1);
}

TEST_CASE("atomic_ofstream: an exception, a failed stream or a discard leaves the target as it was") {
  const fs::path d = fresh_dir("abort");
  const fs::path target = d / "policy.policy";
  {
    std::ofstream old(target);
    old << "the previous run's whole file\n";
  }
  CHECK_THROWS_AS(([&] {
                    atomic_ofstream out(target);
                    out << "a partial";
                    throw std::runtime_error("interrupted");
                  }()),
                  std::runtime_error);
  CHECK(content(target) == "the previous run's whole file\n");
  CHECK(entries(d) == 1);
  {
    atomic_ofstream out(target);
    out << "a partial";
    out.setstate(std::ios::badbit);  // what a full disk does to the stream
    CHECK_THROWS_WITH_AS(out.commit(), doctest::Contains("error while writing the file"), error);
  }
  CHECK(content(target) == "the previous run's whole file\n");
  {
    atomic_ofstream out(d / "never.txt");
    out << "dropped";
    out.discard();
  }
  CHECK_FALSE(fs::exists(d / "never.txt"));
  CHECK(entries(d) == 1);
  CHECK_THROWS_WITH_AS(atomic_ofstream(d / "no" / "such" / "dir.txt"), doctest::Contains("cannot write the file"), error);
}

TEST_CASE("the library's file writers are atomic: a writer that throws leaves no file") {
  const fs::path d = fresh_dir("writer");
  CHECK_THROWS_AS(write_file_atomically(d / "x.pomdp", [](std::ostream& out) {
                    out << "discount: 0.95\n";
                    throw error("the model is not finished");
                  }),
                  error);
  CHECK(entries(d) == 0);
  write_file_atomically(d / "y.txt", [](std::ostream& out) { out << "whole\n"; });
  CHECK(content(d / "y.txt") == "whole\n");
  CHECK(entries(d) == 1);
}
