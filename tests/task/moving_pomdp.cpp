// The POMDP of the catch task with a moving ball whose sample is sensed with noise
// (observation_noise::sample_sigma, model/task_pomdp.hpp; config fig6_pomdp_moving_arm.json).
//
// Independent truth: the observation of a state is the product of the hand's Gaussian over its
// nearest cells (interior cell: itself with weight 1, six face neighbours with e^(-1/2)) and the
// sample's Gaussian over the nearest samples (interior sample k: k with 1, k ± 1 with e^(-1/2);
// at the first sample the three nearest are 0, 1, 2 with 1, e^(-1/2), e^(-2)), each normalised.
#include "../support.hpp"

#include <dtplan/io/task_config.hpp>
#include <dtplan/model/check_model.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_labels.hpp>
#include <dtplan/problems/catch_task.hpp>

#include <doctest/doctest.h>

#include <cmath>

using namespace dtplan;

namespace {
std::filesystem::path config_dir() { return test::data_dir() / ".." / ".." / "examples" / "icub_catch" / "configs"; }
}  // namespace

TEST_CASE("moving-ball POMDP: the hand and the ball sample sensed with independent Gaussian errors") {
  const task_config c = read_task_config(config_dir() / "fig6_pomdp_moving_arm.json");
  CHECK(c.observation.sample_sigma == 1.0);
  CHECK(c.observation.sample_neighbours == 3);
  with_task(c, [](const auto& p) {
    if constexpr (Pomdp<std::decay_t<decltype(p)>>) {
      CHECK(check_model(p).ok());
      const auto& m = p.underlying();
      const auto& g = m.params().workspace;
      REQUIRE(m.num_samples() == 5);
      CHECK(p.num_states() >= 8 * 3 * 7 * 5);
      const real w = std::exp(-0.5), hand_total = 1 + 6 * w;
      // An interior cell at an interior sample: 7 cells x 3 samples.
      const std::array<std::size_t, 3> centre{3, 1, 3};
      const state_index s = *m.index_of(g.index_of(centre), false, 2);
      const auto o = p.observation(0, s);
      CHECK(o.size() == 21);
      const real sample_total = 1 + 2 * w;
      CHECK(o[s] == doctest::Approx(1 / hand_total / sample_total));
      CHECK(o[*m.index_of(g.index_of(centre), false, 1)] == doctest::Approx(1 / hand_total * w / sample_total));
      auto up = centre;
      up[2] += 1;
      CHECK(o[*m.index_of(g.index_of(up), false, 3)] == doctest::Approx(w / hand_total * w / sample_total));
      // The first sample: the nearest three are 0, 1, 2.
      const state_index first = *m.index_of(g.index_of(centre), false, 0);
      const auto f = p.observation(0, first);
      const real edge_total = 1 + w + std::exp(-2.0);
      CHECK(f[first] == doctest::Approx(1 / hand_total / edge_total));
      CHECK(f[*m.index_of(g.index_of(centre), false, 2)] == doctest::Approx(std::exp(-2.0) / hand_total / edge_total));
      // Labels: the arm makes some states unsafe.
      const state_labels labels = catch_labels(p);
      CHECK(labels[0].second.count() > 0);
      const sparse_pomdp e = materialise(p);
      CHECK(check_model(e).ok());
    } else {
      FAIL("fig6_pomdp_moving_arm.json is not a POMDP configuration");
    }
  });
}

TEST_CASE("moving-ball POMDP: bad sample noise is refused with a message") {
  task_config c = read_task_config(config_dir() / "fig6_pomdp_moving_arm.json");
  c.observation.sample_neighbours = 10;  // 7 x 10 outcomes > 64
  CHECK_THROWS_WITH_AS(with_task(c, [](const auto&) { return 0; }), doctest::Contains("sample_neighbours"), error);
  CHECK_THROWS_AS((void)parse_task_config(R"({"model": "pomdp", "observation": {"sample_sigma": -1}})"), error);
  CHECK_THROWS_AS((void)parse_task_config(R"({"model": "pomdp", "observation": {"sample_neighbours": 0}})"), error);
}
