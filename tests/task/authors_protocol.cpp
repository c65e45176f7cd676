// The paper's authors' protocol (configs authors_*.json): their numbering, their static-ball
// domain with state rewards in centimetres, their synchronous simulator and the chain their
// model checker was given, checked against hand derivations from facts/original-system.md and
// against an independent reading of the PRISM module dtplan writes.
#include "../support.hpp"

#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/authors_protocol.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/value_iteration.hpp>
#include <dtplan/verify/check.hpp>

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace dtplan;

namespace {

std::filesystem::path config_dir() { return dtplan::test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs"; }

task_config authors(const std::string& row) { return read_task_config(config_dir() / ("authors_" + row + ".json")); }

/// f(task) for an authors'-protocol configuration (fails the test for any other task type).
template <class F>
void with_authors(const task_config& c, F&& f) {
  bool called = false;
  with_task(c, [&](const auto& task) {
    if constexpr (is_authors_task<std::decay_t<decltype(task)>>) {
      called = true;
      f(task);
    }
  });
  REQUIRE(called);
}

/// The density of N(0, σ²) at x.
real phi(real x, real sigma) { return std::exp(-0.5 * (x / sigma) * (x / sigma)) / (sigma * std::sqrt(2.0 * std::numbers::pi)); }

/// The planner of the authors' protocol, as `dtplan catch` runs it.
template <class Task>
deterministic_policy plan(const Task& task) {
  return plan_authors(materialise(task)).policy;
}

}  // namespace

TEST_CASE("authors' protocol: 10,584 states and 16 actions in the authors' order") {
  with_authors(authors("arm_s1"), [](const auto& task) {
    CHECK(task.num_states() == 10'584);
    CHECK(task.num_actions() == 16);
    // combined index = robot · 9 + sample, robot = ((i_x · 3 + i_y) · 14 + i_z) · 2 + grasp (last fastest)
    const auto s = task.state(10'574);
    CHECK(s.hand[0] == doctest::Approx(0.13));
    CHECK(s.hand[1] == doctest::Approx(0.61));
    CHECK(s.hand[2] == doctest::Approx(0.48));
    CHECK_FALSE(s.grasp);
    CHECK(s.sample == 8);
    const auto s0 = task.state(0);
    CHECK(s0.hand[0] == doctest::Approx(-0.13));
    CHECK(s0.hand[1] == doctest::Approx(0.57));
    CHECK(s0.hand[2] == doctest::Approx(0.22));
    CHECK(s0.sample == 0);
    CHECK(task.state(9).grasp);           // robot 1: grasp on
    CHECK(task.state(18).hand[2] == doctest::Approx(0.24));  // robot 2: z one step up
    CHECK(task.state(2 * 14 * 9).hand[1] == doctest::Approx(0.59));  // y next
    CHECK(task.state(2 * 14 * 3 * 9).hand[0] == doctest::Approx(-0.11));  // x slowest
    // actions: ((i_x · 2 + i_y) · 2 + i_z) · 2 + grasp over {−2, +2} cm
    CHECK(task.action(0).move == std::array<int, 3>{-1, -1, -1});
    CHECK_FALSE(task.action(0).grasp);
    CHECK(task.action(1).grasp);
    CHECK(task.action(2).move == std::array<int, 3>{-1, -1, 1});
    CHECK(task.action(4).move == std::array<int, 3>{-1, 1, -1});
    CHECK(task.action(8).move == std::array<int, 3>{1, -1, -1});
    CHECK(task.action(15).move == std::array<int, 3>{1, 1, 1});
    for (state_index i = 0; i < task.num_states(); i += 97) CHECK(*task.index_of(task.decode(i).cell, task.decode(i).grasp, task.decode(i).sample) == i);
  });
}

TEST_CASE("authors' protocol: a static ball, state rewards in cm, absorbing collision and goal states") {
  with_authors(authors("arm_s1"), [](const auto& task) {
    // state 0: hand (-13, 57, 22) cm, ball 0 at its nominal pose (-10, 53, 35) cm, top 3 cm up
    const real z0 = 35.0;
    const real d0 = std::sqrt(3.0 * 3.0 + 1.0 * 1.0 + (22.0 - z0) * (22.0 - z0));
    CHECK(task.reward(0, 0) == doctest::Approx(-d0).epsilon(1e-12));
    CHECK(task.reward(0, 15) == doctest::Approx(-d0).epsilon(1e-12));  // a state reward: any action
    // the ball stays at its sample; the action sets the grasp bit; off the grid keeps the whole state
    const auto t = task.transition(0, 15);  // +2 on every axis, grasp on
    REQUIRE(t.size() == 1);
    const auto next = task.decode((*t.begin()).index);
    CHECK(next.sample == 0);
    CHECK(next.grasp);
    CHECK(task.state((*t.begin()).index).hand[0] == doctest::Approx(-0.11));
    const auto stay = task.transition(0, 1);  // -2 on every axis from the corner, grasp on: off the grid
    CHECK((*stay.begin()).index == 0);
    // collision and goal states: absorbing, their state reward repeated
    std::size_t goals = 0, collisions = 0;
    for (state_index s = 0; s < task.num_states(); ++s) {
      const auto x = task.state(s);
      if (!x.goal && !x.unsafe) continue;
      const auto row = task.transition(s, 3);
      REQUIRE((*row.begin()).index == s);
      real d = 0.0;
      for (int i = 0; i < 3; ++i) d += (x.hand[i] - x.target[i]) * (x.hand[i] - x.target[i]);
      d = std::sqrt(d) / 0.01;
      if (x.unsafe) {
        ++collisions;
        CHECK(task.reward(s, 3) == doctest::Approx(-d - 50.0).epsilon(1e-12));  // collision first
      } else {
        ++goals;
        CHECK(d <= 2.0 + 1e-9);
        CHECK(x.grasp);
        CHECK(task.reward(s, 3) == 500.0);
      }
    }
    CHECK(goals > 0);
    CHECK(collisions > 0);
    // a goal state is worth 500 / (1 - 0.95) for ever
    const sparse_mdp m = materialise(task);
    const mdp_solution sol = solve(value_iteration{.epsilon = 1e-9}, m);
    for (state_index s = 0; s < task.num_states(); ++s)
      if (task.is_goal(s)) {
        CHECK(sol.values[s] == doctest::Approx(10'000.0).epsilon(1e-9));
        break;
      }
  });
}

TEST_CASE("authors' protocol: the noise-free row is caught in 7 move commands, as the paper's Figure 6") {
  for (const char* row : {"free_nonoise", "free_s1", "free_s2", "free_s3"}) {
    CAPTURE(row);
    const task_config c = authors(row);
    REQUIRE(c.start_state);
    with_authors(c, [&](const auto& task) {
      const deterministic_policy pi = plan(task);
      const authors_simulation_result r =
          simulate_authors(task, pi, {.start = static_cast<state_index>(*c.start_state), .loop = c.simulator.loop});
      CHECK(r.reached);
      CHECK_FALSE(r.censored);
      // 6 control steps from (13, 61, 48): y 61 → 57 and z 48 → 36 while the hand and ball meet in x, plus the move to the start
      CHECK(r.steps == 7);
      CHECK(r.control_steps == 6);
    });
  }
}

TEST_CASE("authors' protocol: the chain's rows are the authors' noise over -2..2 samples, renormalised, and its sinks") {
  with_authors(authors("arm_s1"), [](const auto& task) {
    const deterministic_policy pi = plan(task);
    const auto n = static_cast<state_index>(task.num_states());
    const authors_chain_options o{.initial = 0, .mu = 0.0, .sigma = 2.0};
    CHECK(authors_module_row(task, pi, n, o) == std::vector<authors_update>{{n, false, 1.0}});
    CHECK(authors_module_row(task, pi, n + 1, o) == std::vector<authors_update>{{n + 1, true, 1.0}});
    bool saw_collision = false, saw_goal = false, saw_edge = false, saw_middle = false;
    for (state_index s = 0; s < n; ++s) {
      const auto row = authors_module_row(task, pi, s, o);
      if (task.is_unsafe(s)) {
        saw_collision = true;
        CHECK(row == std::vector<authors_update>{{n + 1, false, 1.0}});
        continue;
      }
      if (task.is_goal(s)) {
        saw_goal = true;
        CHECK(row == std::vector<authors_update>{{n, false, 1.0}});
        continue;
      }
      if (row.front().next >= n) continue;  // the move leaves the grid: the safe sink
      const auto q = task.decode(s);
      const std::size_t k = q.sample;
      std::vector<int> offsets;
      for (int z = -2; z <= 2; ++z)
        if (static_cast<int>(k) + z >= 0 && static_cast<int>(k) + z <= 8) offsets.push_back(z);
      REQUIRE(row.size() == offsets.size());
      real total = 0.0;
      for (int z : offsets) total += phi(z, 2.0);
      for (std::size_t i = 0; i < row.size(); ++i) {
        const auto nq = task.decode(row[i].next);
        CHECK(static_cast<int>(nq.sample) == static_cast<int>(k) + offsets[i]);  // the ball does not advance
        CHECK(row[i].probability == doctest::Approx(phi(offsets[i], 2.0) / total).epsilon(1e-12));
        CHECK(row[i].flag == task.is_unsafe(row[i].next));
        CHECK(nq.grasp == task.action(pi[s]).grasp);
      }
      if (k == 0) saw_edge = true;
      if (k == 4) saw_middle = true;
    }
    CHECK(saw_collision);
    CHECK(saw_goal);
    CHECK(saw_edge);
    CHECK(saw_middle);
  });
}

namespace {

/// The module's commands read back from the text dtplan writes, with what makes it PRISM-valid
/// checked line by line (facts/prism.md; PRISM's manual: model type, module, variable
/// declarations with ranges and init, guarded commands with probabilistic updates that sum to
/// one, labels).
struct read_module {
  state_index n_values = 0, init = 0;
  std::vector<std::vector<authors_update>> rows;
};

read_module parse_module(const std::string& text) {
  read_module m;
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line))
    if (!line.empty() && line.rfind("//", 0) != 0) lines.push_back(line);
  REQUIRE(lines.size() >= 6);
  CHECK(lines[0] == "dtmc");
  std::smatch match;
  REQUIRE(std::regex_match(lines[1], match, std::regex(R"(module ([A-Za-z_][A-Za-z0-9_]*))")));
  for (const char* keyword : {"rewards", "module", "endmodule", "label", "init", "dtmc", "const", "formula"})
    CHECK(match[1].str() != keyword);
  REQUIRE(std::regex_match(lines[2], match, std::regex(R"(  s : \[0\.\.(\d+)\] init (\d+);)")));
  m.n_values = static_cast<state_index>(std::stoul(match[1].str())) + 1;
  m.init = static_cast<state_index>(std::stoul(match[2].str()));
  CHECK(m.init < m.n_values);
  CHECK(lines[3] == "  f : bool init false;");
  const std::regex command(R"(  \[\] s=(\d+) -> (.+);)");
  const std::regex update(R"(([0-9.eE+-]+):\(s'=(\d+)\)&\(f'=(true|false)\))");
  std::size_t i = 4;
  for (; i < lines.size() && std::regex_match(lines[i], match, command); ++i) {
    const auto s = static_cast<state_index>(std::stoul(match[1].str()));
    REQUIRE(s == m.rows.size());  // one command per value of s, in order: no overlap, no deadlock
    const std::string body = match[2].str();
    std::vector<authors_update> row;
    real total = 0.0;
    for (auto it = std::sregex_iterator(body.begin(), body.end(), update); it != std::sregex_iterator(); ++it) {
      const real p = std::stod((*it)[1].str());
      const auto next = static_cast<state_index>(std::stoul((*it)[2].str()));
      CHECK(p > 0.0);
      CHECK(next < m.n_values);
      row.push_back({next, (*it)[3].str() == "true", p});
      total += p;
    }
    CHECK(total == doctest::Approx(1.0).epsilon(1e-12));
    m.rows.push_back(std::move(row));
  }
  CHECK(m.rows.size() == m.n_values);
  REQUIRE(i + 2 == lines.size());
  CHECK(lines[i] == "endmodule");
  CHECK(lines[i + 1] == "label \"unsafe\" = f;");
  return m;
}

}  // namespace

TEST_CASE("authors' protocol: the PRISM module in the authors' shape, read back, is the chain dtplan checks") {
  with_authors(authors("arm_s2"), [](const auto& task) {
    const deterministic_policy pi = plan(task);
    const authors_chain_options o{.initial = 0, .mu = 0.0, .sigma = 2.0};
    std::ostringstream out;
    write_authors_module(out, task, pi, o);
    const read_module mod = parse_module(out.str());
    CHECK(mod.n_values == task.num_states() + 2);
    CHECK(mod.init == 0);

    // PRISM's build: the (s, f) pairs reachable from (init, false), and P(F f) by a dense solve on them.
    std::map<std::pair<state_index, bool>, std::size_t> id;
    std::vector<std::pair<state_index, bool>> order{{mod.init, false}};
    id[order.front()] = 0;
    std::size_t transitions = 0;
    for (std::size_t i = 0; i < order.size(); ++i)
      for (const auto& u : mod.rows[order[i].first]) {
        ++transitions;
        if (id.emplace(std::pair{u.next, u.flag}, order.size()).second) order.emplace_back(u.next, u.flag);
      }
    const authors_chain_result r = authors_chain(task, pi, o);
    CHECK(r.states == order.size());
    CHECK(r.transitions == transitions);
    // x = P(F f): x = 1 on f, x = 0 where f is unreachable, else x = P x
    const std::size_t m = order.size();
    std::vector<bool> reaches(m, false);
    for (std::size_t i = 0; i < m; ++i) reaches[i] = order[i].second;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t i = 0; i < m; ++i)
        if (!reaches[i])
          for (const auto& u : mod.rows[order[i].first])
            if (reaches[id[{u.next, u.flag}]]) {
              reaches[i] = changed = true;
              break;
            }
    }
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
    Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
    for (std::size_t i = 0; i < m; ++i) {
      if (order[i].second) {
        b[static_cast<Eigen::Index>(i)] = 1.0;
        continue;
      }
      if (!reaches[i]) continue;
      for (const auto& u : mod.rows[order[i].first])
        a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(id[{u.next, u.flag}])) -= u.probability;
    }
    const Eigen::VectorXd x = a.partialPivLu().solve(b);
    const check_result c = check(r.chain, "P=? [ F \"unsafe\" ]");
    CHECK(std::abs(c.value - x[0]) <= c.error_bound + 1e-12);  // within the checker's guaranteed error
    CHECK(c.error_bound <= 1e-6);
    CHECK(x[0] > 0.0);
    // the bounded curve: the checker's own bounded engine at a few k, rising to the plateau
    const std::vector<real> curve = authors_bounded_curve(r, 1000);
    for (std::size_t k : {1u, 2u, 5u, 20u, 100u})
      CHECK(curve[k - 1] == doctest::Approx(check(r.chain, "P=? [ F<=" + std::to_string(k) + " \"unsafe\" ]").value).epsilon(1e-12));
    for (std::size_t k = 1; k < curve.size(); ++k) CHECK(curve[k] >= curve[k - 1] - 1e-15);
    CHECK(curve.back() == doctest::Approx(x[0]).epsilon(1e-6));
  });
}

TEST_CASE("authors' protocol: the chain's support does not depend on sigma, and sigma 0.01 is the noise-free chain") {
  with_authors(authors("arm_s1"), [](const auto& task) {
    const deterministic_policy pi = plan(task);
    const authors_chain_result a = authors_chain(task, pi, {.sigma = 1.0});
    const authors_chain_result b = authors_chain(task, pi, {.sigma = 3.0});
    CHECK(a.states == b.states);
    CHECK(a.transitions == b.transitions);
    // at sigma 0.01 the offsets ±1, ±2 weigh exp(-5000) and less: the ball stays where it is
    const authors_chain_result c = authors_chain(task, pi, {.sigma = 0.01});
    for (state_index i = 0; i < c.states; ++i) CHECK(c.chain.successors(i).size() == 1);
    CHECK_THROWS_AS((void)authors_chain(task, pi, {.mu = 0.5}), error);
    CHECK_THROWS_AS((void)authors_chain(task, pi, {.sigma = 0.0}), error);
    CHECK_THROWS_AS((void)authors_chain(task, pi, {.initial = 20'000}), error);
  });
}

TEST_CASE("configuration: units are named, and a mix-up is an error") {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      const task_config c = parse_task_config(text, "units.json");
      with_task(c, [](const auto&) {});
    } catch (const error& e) {
      return e.what();
    }
    return {};
  };
  CHECK(error_of(R"({"noise": {"sigma": 1, "unit": "samples"}})").empty());
  CHECK(error_of(R"({"noise": {"sigma": 0.01, "unit": "m"}})").find("/noise/unit") != std::string::npos);
  CHECK(error_of(R"({"simulator": {"noise": {"sigma": 0.01, "unit": "m"}}})").empty());
  CHECK(error_of(R"({"simulator": {"noise": {"sigma": 2, "unit": "cm"}}})").empty());
  const std::string metres = error_of(R"({"simulator": {"noise": {"sigma": 2}}})");  // 2 m: meant cm or samples
  CHECK(metres.find("/simulator/noise/sigma") != std::string::npos);
  CHECK(metres.find("metres") != std::string::npos);
  CHECK(error_of(R"({"simulator": {"noise": {"sigma": 1, "unit": "samples"}}})").find("/simulator/noise/unit") !=
        std::string::npos);
  CHECK(error_of(R"({"check": {"sigma": 1, "unit": "cm"}})").find("/check/unit") != std::string::npos);
  CHECK(error_of(R"({"start": {"state": 10574}})").find("/start/state") != std::string::npos);
  CHECK(error_of(R"({"protocol": "authors", "model": "pomdp"})").find("/protocol") != std::string::npos);
  CHECK(error_of(R"({"protocol": "authors", "start": {"state": 10584}})").find("/start/state") != std::string::npos);
  const task_config cm = parse_task_config(R"({"simulator": {"noise": {"sigma": 3, "mu": 1, "unit": "cm"}, "loop": true}})");
  CHECK(cm.simulator.sigma_m == doctest::Approx(0.03));
  CHECK(cm.simulator.mu_m == doctest::Approx(0.01));
  CHECK(cm.simulator.loop);
}

TEST_CASE("authors' protocol: the paper's Figure 7 numbers, 140 states, 501 transitions, P(F f) 0.36 / 0.48 / 0.51") {
  // Published values (paper, Section 8 and Figure 7): one chain of 140 states and 501 transitions
  // for every sigma, P(reaching a bad state) levelling off near 0.36, 0.48 and 0.51.
  const std::array<real, 3> published{0.36, 0.48, 0.51};
  for (int row = 1; row <= 3; ++row) {
    with_authors(authors("arm_s" + std::to_string(row)), [&](const auto& task) {
      const deterministic_policy pi = plan(task);
      const authors_chain_result r = authors_chain(task, pi, {.initial = 0, .mu = 0.0, .sigma = static_cast<real>(row)});
      CHECK(r.states == 140);
      CHECK(r.transitions == 501);
      const real p = check(r.chain, "P=? [ F \"unsafe\" ]").value;
      CHECK(std::abs(p - published[static_cast<std::size_t>(row - 1)]) < 0.01);
    });
  }
  // With the deterministic z bump in the domain (the facts file's reading) the chain is another one.
  const task_config bump = read_task_config(config_dir() / "authors_bump_arm_s1.json");
  with_authors(bump, [](const auto& task) {
    const authors_chain_result r = authors_chain(task, plan(task), {.initial = 0, .mu = 0.0, .sigma = 1.0});
    CHECK(r.states != 140);
  });
}
