// The JSON configuration: the paper's Figure 6 files give the paper's counts and the same
// tables as the compile-time composition; schema violations name the JSON pointer.
#include "../support.hpp"

#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/problems/static_ball.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <string>

using namespace dtplan;

namespace {

std::filesystem::path config_dir() { return dtplan::test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs"; }

struct counts {
  std::size_t states, actions, observations;
};

counts counts_of(const task_config& c) {
  return with_task(c, [](const auto& m) {
    if constexpr (Pomdp<std::decay_t<decltype(m)>>)
      return counts{m.num_states(), m.num_actions(), m.num_observations()};
    else
      return counts{m.num_states(), m.num_actions(), 0};
  });
}

/// The error message of parsing `text` (empty when it parses and builds).
std::string error_of(const std::string& text) {
  try {
    const task_config c = parse_task_config(text, "test.json");
    (void)counts_of(c);
  } catch (const error& e) {
    return e.what();
  }
  return {};
}

template <class A, class B>
void same_tables(const A& a, const B& b) {
  REQUIRE(a.num_states() == b.num_states());
  REQUIRE(a.num_actions() == b.num_actions());
  CHECK(a.discount() == b.discount());
  for (state_index s = 0; s < a.num_states(); ++s)
    for (action_index x = 0; x < a.num_actions(); ++x) {
      const auto ra = a.transition(s, x), rb = b.transition(s, x);
      REQUIRE(ra.size() == rb.size());
      for (std::size_t k = 0; k < ra.size(); ++k) {
        CHECK(ra.index(k) == rb.index(k));
        CHECK(ra.probability(k) == doctest::Approx(rb.probability(k)).epsilon(1e-14));
      }
      CHECK(a.reward(s, x) == doctest::Approx(b.reward(s, x)).epsilon(1e-12));
    }
}

}  // namespace

TEST_CASE("Figure 6 configuration files: 10,584 states and 16 actions, the static POMDP 404 and 404") {
  for (const char* name : {"fig6_free_nonoise", "fig6_free_s1", "fig6_free_s2", "fig6_free_s3", "fig6_arm_s1",
                           "fig6_arm_s2", "fig6_arm_s3"}) {
    CAPTURE(name);
    const task_config c = read_task_config(config_dir() / (std::string(name) + ".json"));
    CHECK(c.name == name);
    const counts n = counts_of(c);
    CHECK(n.states == 10584);
    CHECK(n.actions == 16);
  }
  const task_config p = read_task_config(config_dir() / "fig6_pomdp_static.json");
  const counts n = counts_of(p);
  CHECK(n.states == 404);
  CHECK(n.observations == 404);
  CHECK(n.actions == 16);
}

TEST_CASE("a configuration file builds the same tables as the compile-time composition") {
  for (const auto& row : {std::tuple{"fig6_free_s1.json", 1.0, false}, std::tuple{"fig6_arm_s3.json", 3.0, true},
                          std::tuple{"fig6_free_nonoise.json", 0.0, false}}) {
    // Named copies, not structured bindings: CAPTURE's lambda cannot capture those with clang 14.
    const char* const file = std::get<0>(row);
    const double sigma = std::get<1>(row);
    const bool arm = std::get<2>(row);
    CAPTURE(file);
    const task_config c = read_task_config(config_dir() / file);
    const sparse_mdp from_json = with_task_mdp(c, [](const auto& m) { return materialise(m); });
    const sparse_mdp composed = materialise(mdp<paper_task>(paper_parameters(sigma, arm)));
    same_tables(from_json, composed);
  }
  const task_config s = read_task_config(config_dir() / "fig6_pomdp_static.json");
  const sparse_pomdp from_json = with_task(s, [](const auto& m) {
    if constexpr (Pomdp<std::decay_t<decltype(m)>>) return materialise(m);
    else return sparse_pomdp{};
  });
  const sparse_pomdp composed = materialise(make_static_ball_pomdp(1.0));
  same_tables(from_json, composed);
  for (action_index a = 0; a < 16; a += 5)
    for (state_index x = 0; x < 404; ++x) {
      const auto oa = from_json.observation(a, x), ob = composed.observation(a, x);
      REQUIRE(oa.size() == ob.size());
      for (std::size_t k = 0; k < oa.size(); ++k) CHECK(oa.index(k) == ob.index(k));
    }
}

TEST_CASE("a missing key takes its default: the empty configuration is the paper's noise-free MDP") {
  const task_config c = parse_task_config("{}");
  CHECK(c.model == "mdp");
  CHECK(c.trajectory.samples == 9);
  CHECK(c.noise.sigma == 0.0);
  CHECK_FALSE(c.human.enabled);
  const counts n = counts_of(c);
  CHECK(n.states == 10584);
  CHECK(n.actions == 16);
  const sparse_mdp from_json = with_task_mdp(c, [](const auto& m) { return materialise(m); });
  same_tables(from_json, materialise(mdp<paper_task>(paper_parameters(0.0, false))));
}

TEST_CASE("other trajectory types and an L1 norm configure too") {
  const std::string ellipse = R"({"trajectory": {"type": "ellipse", "centre": [0, 0.53, 0.35], "semi_axes": [0.08, 0.04],
                                   "u": [1, 0, 0], "v": [0, 0, 1], "angle_step": 0.5, "samples": 6},
                                   "reward": {"norm": "l1"}})";
  CHECK(counts_of(parse_task_config(ellipse)).states == 588 * 2 * 6);
  const std::string polyline = R"({"trajectory": {"type": "polyline", "points": [[-0.1, 0.53, 0.35], [0.1, 0.53, 0.35]],
                                    "samples": 11}, "human": {"enabled": true}})";
  CHECK(counts_of(parse_task_config(polyline)).states == 588 * 2 * 11);
  // The 10-sample line of the paper's system (to x = +0.08) and a finer 1 cm action step.
  CHECK(counts_of(parse_task_config(R"({"trajectory": {"samples": 10}})")).states == 588 * 2 * 10);
  CHECK(counts_of(parse_task_config(R"({"workspace": {"step": [0.01, 0.01, 0.01]},
                                        "action": {"step": [0.02, 0.02, 0.02]}})")).actions == 3 * 3 * 3 * 2);
}

TEST_CASE("schema violations name the JSON pointer, what was expected and what was found") {
  const auto contains = [](const std::string& text, std::initializer_list<const char*> parts) {
    CAPTURE(text);
    for (const char* p : parts) CHECK(text.find(p) != std::string::npos);
  };
  contains(error_of(R"({"trajectory": {"velocty": 0.02}})"), {"test.json", "unknown configuration key /trajectory/velocty", "velocity"});
  contains(error_of(R"({"trajectory": {"velocity": "fast"}})"), {"/trajectory/velocity", "a number in [-1, 1]", "\"fast\""});
  contains(error_of(R"({"trajectory": {"velocity": 3}})"), {"/trajectory/velocity", "found 3"});
  contains(error_of(R"({"noise": {"sigma": -1}})"), {"/noise/sigma", "[0, 1000]", "-1"});
  contains(error_of(R"({"noise": {"neighbours": 4}})"), {"/noise/neighbours", "an odd integer"});
  contains(error_of(R"({"trajectory": {"samples": 2.5}})"), {"/trajectory/samples", "an integer"});
  contains(error_of(R"({"discount": 0})"), {"/discount", "(0, 1]"});
  contains(error_of(R"({"model": "dtmc"})"), {"/model", "\"mdp\" or \"pomdp\"", "\"dtmc\""});
  contains(error_of(R"({"human": {"enabled": "yes"}})"), {"/human/enabled", "true or false"});
  contains(error_of(R"({"human": {"phi": [2.0, 4.0]}})"), {"/human/phi/1", "[0, 3.14159"});
  contains(error_of(R"({"workspace": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1], "step": [0.03, 0.02, 0.02]}})"),
           {"/workspace", "whole number of steps"});
  contains(error_of(R"({"workspace": {"min": [0.2, 0.57, 0.22]}})"), {"/workspace/max/0"});
  contains(error_of(R"({"start": {"hand": [1, 1, 1]}})"), {"/start/hand", "outside the workspace"});
  contains(error_of(R"({"action": {"step": [0.03, 0.04, 0.04]}})"), {"/action/step/0", "whole number"});
  contains(error_of(R"({"action": {"min": [-0.01, -0.02, -0.02], "max": [0.01, 0.02, 0.02], "step": [0.02, 0.04, 0.04]}})"),
           {"/action", "whole number of workspace steps"});
  contains(error_of(R"({"trajectory": {"type": "line", "points": [[0, 0, 0]]}})"), {"unknown configuration key /trajectory/points"});
  contains(error_of(R"({"trajectory": {"type": "polyline"}})"), {"/trajectory/points", "found nothing"});
  contains(error_of(R"({"trajectory": {"direction": [1, 1, 0]}})"), {"/trajectory/direction", "unit vector"});
  contains(error_of(R"({"reward": {"weights": [1, 1]}})"), {"/reward/weights", "an array of 3 numbers"});
  contains(error_of("{\n  \"discount\": 0.9,\n  oops\n}"), {"test.json:3:", "malformed JSON"});
  contains(error_of("[1, 2]"), {"at /", "an object"});
  CHECK(error_of(R"({"noise": {"sigma": 2}, "human": {"enabled": true}})").empty());
}

TEST_CASE("a Cartesian-controller configuration builds the iCub task in the root frame") {
  task_config c = read_task_config(config_dir() / "fig6_arm_s1.json");
  c.controller.type = "cartesian";
  const sparse_mdp from_json = with_task_mdp(c, [](const auto& m) { return materialise(m); });
  CHECK(from_json.num_states() == 10584);
  const sparse_mdp composed = materialise(mdp<icub_paper_task>(icub_paper_parameters(1.0, true)));
  same_tables(from_json, composed);
  CHECK(parse_task_config(R"({"controller": {"type": "cartesian", "arm": "right", "version": "2.5"}})").controller.arm == "right");
}
