// Oversized declarations are refused before they cost memory: each reader checks what a header
// announces against what the text can hold and against its configured limit, and says which
// option raises it. Every case here would otherwise allocate terabytes.
#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/problems/catch_task.hpp>

#include "../support.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace dtplan;

namespace {
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const error& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE(".tra: a header announcing more than the file holds, or more than the limit, is refused") {
  const std::string huge = error_of([] { (void)parse_prism_tra("1000000000000 1000000000000\n0 0 1\n", "h.tra"); });
  CHECK(huge.find("invalid number of states") != std::string::npos);  // past a 32-bit state index
  const std::string lines = error_of([] { (void)parse_prism_tra("2 4000000000\n0 1 1\n1 1 1\n", "h.tra"); });
  CHECK(lines.find("more transitions than the file can hold") != std::string::npos);
  CHECK(lines.find("h.tra:1") != std::string::npos);
  const std::string states = error_of([] { (void)parse_prism_tra("4000000000 2\n0 1 1\n1 1 1\n", "h.tra"); });
  CHECK(states.find("more states than transitions") != std::string::npos);
  prism_read_options small;
  small.max_states = 2;
  const std::string limit = error_of([&] { (void)parse_prism_tra("3 3\n0 1 1\n1 2 1\n2 2 1\n", "h.tra", small); });
  CHECK(limit.find("too many states") != std::string::npos);
  CHECK(limit.find("prism_read_options::max_states") != std::string::npos);
  small = {};
  small.max_transitions = 2;
  CHECK(error_of([&] { (void)parse_prism_tra("3 3\n0 1 1\n1 2 1\n2 2 1\n", "h.tra", small); }).find("max_transitions") !=
        std::string::npos);
  // Within the limits the same file reads.
  CHECK(parse_prism_tra("3 3\n0 1 1\n1 2 1\n2 2 1", "ok.tra").num_states() == 3);
}

TEST_CASE("DRN: @nr_states past what the file holds, or past the limit, is refused") {
  const std::string head = "@type: DTMC\n@parameters\n\n@reward_models\n\n@nr_states\n";
  const std::string body = "@model\nstate 0\n\taction 0\n\t\t1 : 1\nstate 1\n\taction 0\n\t\t1 : 1\n";
  const std::string huge = error_of([&] { (void)parse_drn(head + "1000000000000\n" + body, "h.drn"); });
  CHECK(huge.find("more states than the file can hold") != std::string::npos);
  prism_read_options small;
  small.max_states = 1;
  CHECK(error_of([&] { (void)parse_drn(head + "2\n" + body, "h.drn", small); }).find("prism_read_options::max_states") !=
        std::string::npos);
  CHECK(parse_drn(head + "2\n" + body, "ok.drn").dtmc.num_states() == 2);
}

TEST_CASE(".policy: vectorLength × numVectors past the limit is refused before a vector is stored") {
  const std::string head = "<?xml version=\"1.0\"?>\n<Policy version=\"0.1\" type=\"value\" model=\"m\">\n";
  // One sparse vector of length 2^31 would be 16 GB once stored dense.
  const std::string sparse = head + "<AlphaVector vectorLength=\"2147483648\" numObsValue=\"1\" numVectors=\"1\">\n"
                                    "<SparseVector action=\"0\" obsValue=\"0\"><Entry>0 1</Entry></SparseVector>\n"
                                    "</AlphaVector></Policy>\n";
  const std::string e = error_of([&] { (void)parse_appl_policy(sparse, "h.policy"); });
  CHECK(e.find("more values than the limit") != std::string::npos);
  CHECK(e.find("appl_policy_read_options::max_entries") != std::string::npos);
  // More vectors than numVectors are refused as they come, not after all are stored.
  const std::string extra = head + "<AlphaVector vectorLength=\"1\" numObsValue=\"1\" numVectors=\"1\">\n"
                                   "<Vector action=\"0\" obsValue=\"0\">1</Vector><Vector action=\"1\" obsValue=\"0\">2</Vector>\n"
                                   "</AlphaVector></Policy>\n";
  CHECK(error_of([&] { (void)parse_appl_policy(extra, "h.policy"); }).find("more vectors than numVectors") !=
        std::string::npos);
  appl_policy_read_options roomy;
  roomy.max_entries = 4;
  const std::string two = head + "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"2\">\n"
                                 "<Vector action=\"0\" obsValue=\"0\">1 2</Vector><Vector action=\"1\" obsValue=\"0\">2 1</Vector>\n"
                                 "</AlphaVector></Policy>\n";
  CHECK(parse_appl_policy(two, "ok.policy", roomy).size() == 2);
  roomy.max_entries = 3;
  CHECK(error_of([&] { (void)parse_appl_policy(two, "h.policy", roomy); }).find("max_entries") != std::string::npos);
}

TEST_CASE("a task configuration is sized before it is built: too many cells, states or bytes are refused") {
  CHECK(error_of([] { (void)uniform_grid<3>(box<3>{{0, 0, 0}, {1, 1, 1}}, {1e-5, 1e-5, 1e-5}); }).find("too many cells") !=
        std::string::npos);
  CHECK(error_of([] { (void)uniform_grid<1>(box<1>{{0}, {1}}, {1e-14}); }).find("too many cells") != std::string::npos);
  // 0.26 / 0.0002 + 1 = 1301 cells per axis: 2.2e9 cells × 2 × 9 samples, past a 32-bit state index.
  const std::string fine = R"({"workspace": {"min": [-0.13, 0.35, 0.22], "max": [0.13, 0.61, 0.48],
                               "step": [0.0002, 0.0002, 0.0002]},
                               "action": {"min": [-0.0002, -0.0002, -0.0002], "max": [0.0002, 0.0002, 0.0002],
                                          "step": [0.0002, 0.0002, 0.0002]},
                               "trajectory": {"type": "line", "start": [-0.1, 0.53, 0.35], "direction": [1, 0, 0],
                                              "velocity": 0.02, "samples": 9}})";
  const task_config c = parse_task_config(fine, "fine.json");
  const std::string e = error_of([&] { with_task(c, [](const auto& t) { return t.num_states(); }); });
  CHECK(e.find("fine.json") != std::string::npos);
  CHECK(e.find("/workspace") != std::string::npos);
  CHECK(e.find("more states than a state index holds") != std::string::npos);
  // Against an explicit budget: 20 bytes per state (two double value vectors and a 32-bit policy).
  const task_config paper = parse_task_config(R"({"trajectory": {"samples": 9}})", "paper.json");
  const uniform_grid<3> ws = configured_workspace(paper);
  const task_size_estimate ok = check_task_size(paper, ws, std::uint64_t{1} << 30);
  CHECK(ok.states == ws.size() * 2 * 9);
  CHECK(ok.bytes == ok.states * 20);
  CHECK(error_of([&] { (void)check_task_size(paper, ws, ok.bytes - 1); }).find("more memory than the machine has") !=
        std::string::npos);
}
