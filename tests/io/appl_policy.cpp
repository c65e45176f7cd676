// APPL .policy: SARSOP's own output for Tiger, round trips (dense, sparse, MOMDP) and malformed files.
#include <dtplan/io/appl_policy.hpp>

#include "../support.hpp"

#include <doctest/doctest.h>

#include <sstream>
#include <string>

using namespace dtplan;

namespace {
std::string policy_error(const std::string& text) {
  try {
    (void)parse_appl_policy(text, "p.policy");
  } catch (const error& e) {
    return e.what();
  }
  return "no error";
}
const std::string head =
    "<?xml version=\"1.0\"?>\n<Policy version=\"0.1\" type=\"value\" model=\"m\">\n";
}  // namespace

TEST_CASE("SARSOP's Tiger policies: five vectors, V(b0) = 19.3711 (its lower bound) by listening") {
  for (const char* f : {"pomdp/example-policies/Tiger.policy", "pomdp/example-policies/Tiger.pomdpx.policy"}) {
    const auto path = test::benchmark_file(f);
    DTPLAN_SKIP_UNLESS(path, "benchmark files absent");
    const alpha_vector_policy p = read_appl_policy(*path);
    REQUIRE(p.size() == 5);
    CHECK(p.num_states() == 2);
    CHECK(p.vectors()[0].action == 1);
    CHECK(p.vectors()[0].values[0] == -81.5975);
    CHECK(p.vectors()[3].values[1] == -81.5975);
    CHECK(p.vectors()[0].observed_state == no_observed_state);
    const sparse_distribution b0 = sparse_distribution::uniform(2);
    // facts/sarsop.md: SARSOP's lower bound at the initial belief of Tiger is 19.3711.
    CHECK(value(p, b0) == doctest::Approx(19.3711).epsilon(1e-9));
    CHECK(action(p, b0) == 0);  // listen
    // Sure the tiger is left: open the right door (action 2), 28.4025.
    CHECK(action(p, sparse_distribution::point(0)) == 2);
    CHECK(value(p, sparse_distribution::point(0)) == doctest::Approx(28.4025));
    // Our writer's output reads back to the same vectors.
    std::ostringstream out;
    write_appl_policy(p, out, {.model = "Tiger.pomdp"});
    const auto back = parse_appl_policy(out.str());
    REQUIRE(back.size() == 5);
    for (std::size_t k = 0; k < 5; ++k) {
      CHECK(back.vectors()[k].action == p.vectors()[k].action);
      CHECK(back.vectors()[k].values == p.vectors()[k].values);
      CHECK(back.vectors()[k].observed_state == no_observed_state);
    }
    CHECK(out.str().find("numObsValue=\"1\"") != std::string::npos);
  }
}

TEST_CASE("dense, sparse and MOMDP policies round-trip exactly") {
  std::vector<alpha_vector> v(3);
  v[0] = {.action = 2, .values = {0.1, -1e-300, 3.0, 0.0}, .observed_state = 0};
  v[1] = {.action = 0, .values = {1.0 / 3, 0.0, 0.0, 7.25}, .observed_state = 4};
  v[2] = {.action = 1, .values = {-2.0, 2.0, 1e17, 5e-324}, .observed_state = 1};
  const alpha_vector_policy p(v);
  for (bool sparse : {false, true}) {
    std::ostringstream out;
    write_appl_policy(p, out, {.model = "a&b.pomdpx", .sparse = sparse});
    CHECK(out.str().find("numObsValue=\"5\"") != std::string::npos);
    CHECK(out.str().find("model=\"a&amp;b.pomdpx\"") != std::string::npos);
    const auto back = parse_appl_policy(out.str());
    REQUIRE(back.size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(back.vectors()[k].action == v[k].action);
      CHECK(back.vectors()[k].values == v[k].values);
      CHECK(back.vectors()[k].observed_state == v[k].observed_state);
    }
  }
  // A file path goes through a temporary file.
  const auto path = std::filesystem::path(DTPLAN_TEST_BINARY_DIR) / "io-policy.policy";
  write_appl_policy(p, path);
  CHECK(read_appl_policy(path).size() == 3);
  CHECK(!std::filesystem::exists(path.string() + ".tmp-dtplan"));
}

TEST_CASE("malformed policies name the element and what was wrong") {
  CHECK(policy_error("<Policy>") .rfind("p.policy:1: malformed XML", 0) == 0);
  CHECK(policy_error("<Foo/>") == "p.policy: in the document: no <Policy> root element: expected an APPL .policy file");
  CHECK(policy_error(head + "</Policy>") ==
        "p.policy: in <Policy>: no <AlphaVector> element: expected <AlphaVector vectorLength=... numObsValue=... "
        "numVectors=...>");
  CHECK(policy_error(head + "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\">"
                            "<Vector action=\"0\" obsValue=\"0\">1 2 3</Vector></AlphaVector></Policy>") ==
        "p.policy: in <Vector> 1: wrong number of values: expected 2 (vectorLength), found 3");
  CHECK(policy_error(head + "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"2\">"
                            "<Vector action=\"0\" obsValue=\"0\">1 2</Vector></AlphaVector></Policy>") ==
        "p.policy: in <AlphaVector>: numVectors does not match the vectors: expected 2 vectors, found 1");
  CHECK(policy_error(head + "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\">"
                            "<Vector action=\"-1\" obsValue=\"0\">1 2</Vector></AlphaVector></Policy>") ==
        "p.policy: in <Vector> 1: invalid action: expected an integer from 0 to 2^31, found '-1'");
  CHECK(policy_error(head + "<AlphaVector vectorLength=\"2\" numObsValue=\"2\" numVectors=\"1\">"
                            "<Vector action=\"0\" obsValue=\"2\">1 2</Vector></AlphaVector></Policy>") ==
        "p.policy: in <Vector> 1: obsValue out of range: expected a value below numObsValue = 2, found 2");
  CHECK(policy_error(head + "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\">"
                            "<Vector action=\"0\" obsValue=\"0\">1 x</Vector></AlphaVector></Policy>") ==
        "p.policy: in <Vector> 1: invalid number: expected a finite number, found 'x'");
  CHECK(policy_error(head + "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\">"
                            "<SparseVector action=\"0\" obsValue=\"0\"><Entry>2 1.5</Entry></SparseVector>"
                            "</AlphaVector></Policy>") ==
        "p.policy: in <SparseVector> 1 <Entry>: invalid entry: expected an index below vectorLength = 2 and a value, "
        "found '2 1.5'");
  CHECK(policy_error(head + "<AlphaVector numObsValue=\"1\" numVectors=\"1\"></AlphaVector></Policy>") ==
        "p.policy: in <AlphaVector>: no vectorLength attribute: expected a non-negative integer");
  CHECK(policy_error(head + "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"0\"></AlphaVector></Policy>") ==
        "p.policy: in <AlphaVector>: no vectors: expected at least one <Vector>");
}
