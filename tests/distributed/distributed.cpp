// The MPI back end (include/dtplan/distributed/), run by ctest under mpirun with 1, 2 and 4 ranks: every rank
// runs every test case; each compares the distributed answer with the single-process solver or checker on the
// same model (every rank builds it whole, as the truth) or with a closed form.
//
// One translation unit with its own main (MPI_Init before doctest, MPI_Finalize after; the exit status is the
// worst over the ranks, 77 when every test case was skipped, as tests/test_main.cpp does).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "../solver/generators.hpp"
#include "../support.hpp"

#include <dtplan/distributed.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <vector>

using namespace dtplan;
namespace dd = dtplan::distributed;

namespace {

const dd::communicator& world() {
  static const dd::communicator c;
  return c;
}

/// A random DTMC: k successors per state (some states absorbing), labels "goal" (~5%), "bad" (~5%), "a" (~70%),
/// state rewards in [0, 1).
sparse_dtmc random_dtmc(state_index n, unsigned k, std::uint64_t seed) {
  test::splitmix64 rng(seed);
  sparse_dtmc_builder b(n);
  std::vector<real> rewards(n);
  for (state_index s = 0; s < n; ++s) {
    const double u = rng.unit();
    rewards[s] = rng.unit();
    if (u < 0.05) b.add_label("goal", s);
    else if (u < 0.10) b.add_label("bad", s);
    if (rng.unit() < 0.7) b.add_label("a", s);
    if (u < 0.10) {
      b.add_transition(s, s, 1.0);
      continue;
    }
    std::set<state_index> succ;
    while (succ.size() < k) succ.insert(static_cast<state_index>(rng.next() % n));
    std::vector<double> w;
    double sum = 0.0;
    for (std::size_t j = 0; j < succ.size(); ++j) sum += w.emplace_back(rng.pos());
    std::size_t j = 0;
    for (state_index t : succ) b.add_transition(s, t, w[j++] / sum);
  }
  b.add_label("goal", 0).add_label("init", n / 2);
  for (state_index s = 0; s < n; ++s) b.set_state_reward(s, rewards[s]);
  return std::move(b).build();
}
}  // namespace

TEST_SUITE("solve") {
TEST_CASE("random MDPs: the distributed Jacobi solve equals the single-process one, and its bound holds") {
  const auto& comm = world();
  struct instance {
    state_index n;
    action_index a;
    unsigned k;
    real discount;
  };
  // Fewer states than ranks, a few, and enough for every rank to have a halo.
  for (const instance& in : {instance{1, 1, 1, 0.9}, instance{3, 2, 2, 0.5}, instance{57, 3, 4, 0.9},
                             instance{400, 4, 6, 0.95}, instance{1000, 2, 3, 0.99}}) {
    CAPTURE(in.n);
    const sparse_mdp m = test::random_sparse_mdp(in.n, in.a, in.k, 1234 + in.n, in.discount);
    const value_iteration cfg{.epsilon = 1e-6};
    const mdp_solution one = solve(cfg, m);
    const mdp_solution truth = solve(value_iteration{.epsilon = 1e-12}, m);
    const dd::local_mdp block = dd::distribute(comm, m);
    CHECK(block.global_states() == in.n);
    CHECK(block.global_transitions() == m.num_transitions());
    const dd::mdp_block_solution s = dd::solve(comm, cfg, block);
    CHECK(s.status == solver_status::converged);
    CHECK(s.iterations == one.iterations);
    CHECK(s.bound == one.bound);
    CHECK(s.bound <= cfg.epsilon);
    const std::uint64_t first = block.first_state();
    real worst = 0.0, worst_truth = 0.0;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      worst = std::max(worst, std::abs(s.values[i] - one.values[first + i]));
      worst_truth = std::max(worst_truth, std::abs(s.values[i] - truth.values[first + i]));
      CHECK(s.actions[i] == one.policy[static_cast<state_index>(first + i)]);
    }
    CHECK(worst == 0.0);  // the same arithmetic in the same order
    CHECK(worst_truth <= s.bound + truth.bound + 1e-12);
    const std::vector<real> all = dd::gather(comm, block.partition(), std::span<const real>(s.values));
    if (comm.root()) CHECK(all == one.values);
    CHECK(dd::start_value(comm, block.partition(), m.initial_distribution(), s.values) ==
          start_value(m, std::span<const real>(one.values)));
  }
}

TEST_CASE("the halo holds exactly the off-rank successors of a rank's rows") {
  const auto& comm = world();
  const sparse_mdp m = test::gridrand_mdp(20, 15, 7);
  const dd::local_mdp block = dd::distribute(comm, m);
  const std::uint64_t begin = block.first_state(), end = begin + block.num_states();
  std::set<state_index> needed;
  for (std::uint64_t s = begin; s < end; ++s)
    for (action_index a = 0; a < m.num_actions(); ++a)
      for (auto [t, p] : m.transition(static_cast<state_index>(s), a))
        if (t < begin || t >= end) needed.insert(t);
  REQUIRE(block.halo().size() == needed.size());
  std::size_t k = 0;
  for (state_index t : needed) CHECK(block.halo().global(k++) == t);
  // The exchange brings the owners' values: here each state's global index.
  std::vector<real> v(block.num_states() + block.halo().size(), -1.0);
  for (std::size_t i = 0; i < block.num_states(); ++i) v[i] = static_cast<real>(begin + i);
  block.halo().exchange(comm, std::span<real>(v));
  for (std::size_t j = 0; j < block.halo().size(); ++j) CHECK(v[block.num_states() + j] == block.halo().global(j));
  if (comm.size() == 1) CHECK(block.halo().size() == 0);
}

TEST_CASE("rows generated per rank give the model materialised whole") {
  const auto& comm = world();
  const sparse_mdp m = test::gridrand_mdp(12, 9, 3, 0.9);
  const dd::local_mdp generated = dd::generate_mdp(
      comm, m.num_states(), m.num_actions(), m.discount(), m.initial_distribution(),
      [&](state_index s, action_index a, std::vector<std::pair<state_index, real>>& out) {
        for (auto [t, p] : m.transition(s, a)) out.emplace_back(t, p);
        return m.reward(s, a);
      });
  const mdp_solution one = solve(value_iteration{.epsilon = 1e-8}, m);
  const dd::mdp_block_solution s = dd::solve(comm, value_iteration{.epsilon = 1e-8}, generated);
  for (std::size_t i = 0; i < s.values.size(); ++i) CHECK(s.values[i] == one.values[generated.first_state() + i]);
}

TEST_CASE("the implicit catch task: each rank computes only its rows, values as the single-process solve") {
  const auto& comm = world();
  const mdp<paper_task> m(paper_parameters(1.0, true));  // the paper's task, sigma 1, with the human arm
  REQUIRE(m.num_states() == 10584);
  const value_iteration cfg{.epsilon = 1e-6};
  const mdp_solution one = solve(cfg, m);
  const dd::local_mdp block = dd::generate_mdp(comm, m);
  CHECK(block.num_states() <= (10584 + comm.size() - 1) / comm.size());  // this rank's rows only
  const dd::mdp_block_solution s = dd::solve(comm, cfg, block);
  REQUIRE(s.status == solver_status::converged);
  CHECK(s.bound <= cfg.epsilon);
  // The same sweeps; the successors sorted per row, so sums may differ in the last bits.
  CHECK(s.iterations == one.iterations);
  real worst = 0.0;
  for (std::size_t i = 0; i < s.values.size(); ++i)
    worst = std::max(worst, std::abs(s.values[i] - one.values[block.first_state() + i]));
  CHECK(worst <= s.bound + one.bound);
  CHECK(worst <= 1e-9);
  CHECK(dd::start_value(comm, block.partition(), block.global_initial(), s.values) ==
        doctest::Approx(start_value(m, std::span<const real>(one.values))).epsilon(1e-12));
}

TEST_CASE("bad input fails on every rank alike, never a hang") {
  const auto& comm = world();
  // A row whose probabilities do not sum to one, in the last state's block only.
  const state_index n = 40;
  CHECK_THROWS_WITH_AS(
      (void)dd::generate_mdp(comm, n, 1, 0.9, sparse_distribution::point(0),
                             [&](state_index s, action_index, std::vector<std::pair<state_index, real>>& out) {
                               out.emplace_back((s + 1) % n, s == n - 1 ? 0.5 : 1.0);
                               return 0.0;
                             }),
      doctest::Contains("row (state 39, action 0): probabilities sum to 0.5"), error);
  const sparse_mdp m = test::random_sparse_mdp(30, 2, 3, 5, 1.0);
  const dd::local_mdp block = dd::distribute(comm, m);
  CHECK_THROWS_WITH_AS((void)dd::solve(comm, value_iteration{}, block), doctest::Contains("discount below 1"), error);
  CHECK_THROWS_WITH_AS((void)dd::solve(comm, value_iteration{.order = sweep_order::gauss_seidel, .discount = 0.9}, block),
                       doctest::Contains("Jacobi only"), error);
  CHECK_THROWS_AS((void)dd::solve(comm, value_iteration{.epsilon = -1.0, .discount = 0.9}, block), error);
  // The limits stop every rank at the same sweep.
  const dd::mdp_block_solution s = dd::solve(comm, value_iteration{.discount = 0.999, .max_iterations = 7}, block);
  CHECK(s.status == solver_status::iteration_limit);
  CHECK(s.iterations == 7);
}
}  // TEST_SUITE("solve")

namespace {
/// Distributed and single-process answers agree within the two stated bounds, at every state.
void compare(const sparse_dtmc& d, const std::string& property, const verify_options& options = {}) {
  CAPTURE(property);
  const auto& comm = world();
  const check_result one = check(d, property, options);
  std::vector<dd::reward_input> rewards;
  for (const auto& r : options.rewards) rewards.push_back({r.name, r.state_rewards, r.transition_rewards});
  const dd::local_dtmc block = dd::distribute(comm, d, rewards);
  const dd::check_block_result c = dd::check(comm, block, pctl::parse(property), options);
  const check_result& r = c.result;
  CHECK(r.num_states == one.num_states);
  CHECK(r.is_query == one.is_query);
  CHECK(r.holds == one.holds);
  CHECK(r.error_bound <= options.precision);
  const auto tolerance = [](real a, real b) { return 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}); };
  if (std::isinf(one.value)) CHECK(r.value == one.value);
  else CHECK(std::abs(r.value - one.value) <= r.error_bound + one.error_bound + tolerance(r.value, one.value));
  const std::uint64_t first = block.first_state();
  std::size_t bad = 0;
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    const std::size_t s = first + i;
    if (std::isinf(one.values[s]) || std::isinf(r.values[i])) {
      bad += one.values[s] != r.values[i];
      continue;
    }
    // Both intervals hold the exact value: they overlap.
    bad += r.lower[i] > one.upper[s] + tolerance(r.lower[i], one.upper[s]) ||
           one.lower[s] > r.upper[i] + tolerance(one.lower[s], r.upper[i]);
    bad += r.upper[i] - r.lower[i] > 2 * r.precision + tolerance(r.upper[i], r.lower[i]);
  }
  CHECK(bad == 0);
}
}  // namespace

TEST_SUITE("check") {
TEST_CASE("random DTMCs: reachability, until, globally, bounded and reward properties agree with the checker") {
  for (std::uint64_t seed : {11u, 12u}) {
    const sparse_dtmc d = random_dtmc(300, 3, seed);
    compare(d, "P=? [ F \"goal\" ]");
    compare(d, "P=? [ \"a\" U \"goal\" ]");
    compare(d, "P=? [ G !\"bad\" ]");
    compare(d, "P=? [ F<=12 \"goal\" ]");
    compare(d, "P=? [ \"a\" U<=40 \"goal\" | \"bad\" ]");
    compare(d, "P>=0.5 [ F \"goal\" ]");
    compare(d, "R=? [ F \"goal\" | \"bad\" ]");
    compare(d, "R=? [ F \"goal\" ]");  // infinite where goal is not reached surely
    compare(d, "P=? [ F \"goal\" ]", {.precision = 1e-10});
  }
}

TEST_CASE("a random walk: probability and expected time to absorption match the closed forms") {
  // States 0..N, from 0 < i < N up with p, down with q = 1 − p; 0 and N absorbing.
  const state_index N = 60;
  const real p = 0.45, q = 1 - p, ratio = q / p;
  sparse_dtmc_builder b(N + 1);
  for (state_index i = 0; i <= N; ++i) {
    if (i == 0 || i == N) b.add_transition(i, i, 1.0);
    else b.add_transition(i, i + 1, p).add_transition(i, i - 1, q);
  }
  b.add_label("top", N).add_label("end", 0).add_label("end", N).add_label("init", 25);
  for (state_index i = 0; i <= N; ++i) b.set_state_reward(i, 1.0);
  const sparse_dtmc d = std::move(b).build();
  const auto& comm = world();
  const dd::local_dtmc block = dd::distribute(comm, d);
  const verify_options options{.precision = 1e-9};
  const dd::check_block_result up = dd::check(comm, block, pctl::parse("P=? [ F \"top\" ]"), options);
  const dd::check_block_result steps = dd::check(comm, block, pctl::parse("R=? [ F \"end\" ]"), options);
  const auto reach = [&](real i) { return (1 - std::pow(ratio, i)) / (1 - std::pow(ratio, N)); };
  const auto time = [&](real i) { return i / (q - p) - N / (q - p) * reach(i); };
  CHECK(std::abs(up.result.value - reach(25)) <= up.result.error_bound + 1e-12);
  CHECK(std::abs(steps.result.value - time(25)) <= steps.result.error_bound + 1e-9);
  for (std::size_t i = 0; i < up.result.values.size(); ++i) {
    const real s = static_cast<real>(block.first_state() + i);
    CHECK(up.result.lower[i] <= reach(s) + 1e-12);
    CHECK(up.result.upper[i] >= reach(s) - 1e-12);
    CHECK(steps.result.lower[i] <= time(s) + 1e-9);
    CHECK(steps.result.upper[i] >= time(s) - 1e-9);
  }
  CHECK(up.result.status == check_status::converged);
}

TEST_CASE("PRISM benchmark DTMCs: the distributed checker agrees with the checker") {
  struct model {
    const char* name;
    std::vector<const char*> srew, trew, properties;
  };
  const std::vector<model> models = {
      {"dice", {".srew"}, {".trew"}, {"P=? [ F \"target\" ]", "P=? [ F<=3 \"target\" ]", "R{\"coin_flips\"}=? [ F \"done\" ]"}},
      {"brp_16_2", {}, {}, {"P=? [ F \"target\" ]", "P=? [ F<=50 \"target\" ]"}},
      {"leader_sync_4_4", {".srew"}, {".trew"}, {"P=? [ F \"target\" ]", "R{\"num_rounds\"}=? [ F \"target\" ]"}},
      {"egl_5_2", {"1.srew", "2.srew"}, {"1.trew", "2.trew"}, {"P=? [ F \"target\" ]", "R{\"messages_A_needs\"}=? [ F \"phase4\" ]"}},
  };
  DTPLAN_SKIP_UNLESS(test::benchmark_file("dtmc"), "benchmark DTMCs absent");
  for (const model& m : models) {
    CAPTURE(m.name);
    const auto dir = test::benchmark_file(std::string("dtmc/") + m.name);
    if (!dir) {
      DTPLAN_PARTLY_ABSENT("benchmark DTMC " << std::string(m.name));
      continue;
    }
    prism_files f;
    const std::string base = (*dir / m.name).string();
    f.tra = base + ".tra";
    f.lab = base + ".lab";
    for (const char* s : m.srew) f.srew.emplace_back(base + s);
    for (const char* s : m.trew) f.trew.emplace_back(base + s);
    const prism_model pm = read_prism(f);
    std::vector<reward_structure> rewards;
    for (const auto& r : pm.rewards) rewards.push_back({r.name, r.state_rewards, r.transition_rewards});
    for (const char* property : m.properties) compare(pm.dtmc, property, {.precision = 1e-9, .rewards = rewards});
  }
}

TEST_CASE("unsupported properties and unknown names fail on every rank alike") {
  const auto& comm = world();
  const sparse_dtmc d = random_dtmc(50, 2, 3);
  const dd::local_dtmc block = dd::distribute(comm, d);
  CHECK_THROWS_AS((void)dd::check(comm, block, pctl::parse("P=? [ X \"goal\" ]")), dd::unsupported_property);
  CHECK_THROWS_AS((void)dd::check(comm, block, pctl::parse("P=? [ F P>0.5 [ F \"goal\" ] ]")), dd::unsupported_property);
  CHECK_THROWS_AS((void)dd::check(comm, block, pctl::parse("R=? [ C<=3 ]")), dd::unsupported_property);
  CHECK_THROWS_WITH_AS((void)dd::check(comm, block, pctl::parse("P=? [ F \"nowhere\" ]")),
                       doctest::Contains("unknown label \"nowhere\""), error);
  CHECK_THROWS_WITH_AS((void)dd::check(comm, block, pctl::parse("R{\"cost\"}=? [ F \"goal\" ]")),
                       doctest::Contains("unknown reward structure"), error);
  // A negative reward in one state (one rank's block) is reported by every rank.
  sparse_dtmc_builder b(20);
  std::vector<real> r(20, 1.0);
  r[19] = -1.0;
  for (state_index s = 0; s < 20; ++s) b.add_transition(s, (s + 1) % 20, 0.5).add_transition(s, 0, 0.5);
  b.add_label("goal", 0);
  for (state_index s = 0; s < 20; ++s) b.set_state_reward(s, r[s]);
  const dd::local_dtmc neg = dd::distribute(comm, std::move(b).build());
  CHECK_THROWS_WITH_AS((void)dd::check(comm, neg, pctl::parse("R=? [ F \"goal\" ]")),
                       doctest::Contains("negative reward in state 19"), error);
}
}  // TEST_SUITE("check")

// ---- the tests' main, with MPI ----
namespace {
std::string current_test_case;
std::set<std::string> test_cases_run, test_cases_skipped;
struct skip_listener : doctest::IReporter {
  explicit skip_listener(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats&) override {}
  void test_case_start(const doctest::TestCaseData& tc) override { test_cases_run.insert(current_test_case = tc.m_name); }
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
  const dd::environment mpi(&argc, &argv);
  const dd::communicator& comm = world();
  // `--fail-on-last-rank`: the last rank fails inside run_or_abort while the others wait in a barrier; the job must
  // end with exit status 2 and the failing rank's message, not hang (registered with ctest by CMakeLists.txt).
  if (argc > 1 && std::strcmp(argv[1], "--fail-on-last-rank") == 0) {
    dd::run_or_abort(comm, [&] {
      if (comm.rank() == comm.size() - 1) throw error("a failure on the last rank only");
      comm.barrier();
    });
    return 0;
  }
  doctest::Context context(argc, argv);
  if (!comm.root()) context.setOption("out", "/dev/null");  // rank 0 reports; the exit status covers all
  int result = context.run();
  if (result == 0 && !context.shouldExit()) {
    if (test_cases_run.empty()) {
      std::fputs("[dtplan] no test case ran: the filters match none (no ';' in test case names)\n", stderr);
      result = 1;
    } else if (!test_cases_skipped.empty() && test_cases_skipped.size() == test_cases_run.size()) {
      result = test::skip_return_code;
    }
  }
  // A failure on any rank fails the run; a skip counts only when every rank skipped.
  const int failed = comm.allreduce(result != 0 && result != test::skip_return_code ? 1 : 0, MPI_MAX);
  const int skipped = comm.allreduce(result == test::skip_return_code ? 1 : 0, MPI_MIN);
  if (comm.root() && failed) std::fputs("[dtplan] failed on at least one rank\n", stderr);
  return failed ? 1 : skipped ? test::skip_return_code : 0;
}
