// Geometry throughput: signed distance queries per second (target: >= 500,000 capsule–cylinder
// queries per core). Baselines in the same run: the closed-form segment–segment distance,
// and capsule–capsule (polytope cores, exact GJK).
#include <dtplan/geometry.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

using namespace dtplan;

namespace {

struct pair_set {
  std::vector<shape> a, b;
};

template <class MakeA, class MakeB>
pair_set make_pairs(MakeA make_a, MakeB make_b) {
  std::mt19937_64 rng(42);
  pair_set p;
  for (int k = 0; k < 1024; ++k) {
    p.a.push_back(make_a(rng));
    p.b.push_back(make_b(rng));
  }
  return p;
}

vec3 random_point(std::mt19937_64& rng, real half = 0.25) {
  std::uniform_real_distribution<real> u(-half, half);
  return {u(rng), u(rng), u(rng)};
}
shape random_capsule(std::mt19937_64& rng) {
  const vec3 c = random_point(rng), d = random_point(rng, 1.0).normalized() * 0.07;
  return capsule{c - d, c + d, 0.02};
}
shape random_forearm(std::mt19937_64& rng) {
  const vec3 c = random_point(rng), d = random_point(rng, 1.0).normalized() * 0.15;
  return cylinder{c - d, c + d, 0.02};
}

// Closed-form segment–segment distance (Ericson 5.1.9), the baseline.
real segment_distance(const capsule& x, const capsule& y) {
  const vec3 d1 = x.b - x.a, d2 = y.b - y.a, r = x.a - y.a;
  const real a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r), c = d1.dot(r), b = d1.dot(d2);
  const real denom = a * e - b * b;
  real s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  real t = (b * s + f) / e;
  if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
  else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
  return ((x.a + s * d1) - (y.a + t * d2)).norm() - x.radius - y.radius;
}

void BM_closed_form_capsule_capsule(benchmark::State& state) {
  const auto p = make_pairs(random_capsule, random_capsule);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& x = std::get<capsule>(p.a[k & 1023]);
    const auto& y = std::get<capsule>(p.b[k & 1023]);
    benchmark::DoNotOptimize(segment_distance(x, y));
    ++k;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_closed_form_capsule_capsule);

void BM_distance_capsule_capsule(benchmark::State& state) {
  const auto p = make_pairs(random_capsule, random_capsule);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(distance(p.a[k & 1023], p.b[k & 1023]).distance);
    ++k;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_distance_capsule_capsule);

void BM_distance_capsule_cylinder(benchmark::State& state) {
  const auto p = make_pairs(random_capsule, random_forearm);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(distance(p.a[k & 1023], p.b[k & 1023]).distance);
    ++k;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_distance_capsule_cylinder);

void BM_mpr_intersect_capsule_cylinder(benchmark::State& state) {
  const auto p = make_pairs(random_capsule, random_forearm);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(intersect(p.a[k & 1023], p.b[k & 1023]));
    ++k;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_mpr_intersect_capsule_cylinder);

// The paper's safety query: 3 robot shapes (upper arm, forearm, palm) against the forearm.
void BM_min_distance_arm_forearm(benchmark::State& state) {
  std::mt19937_64 rng(7);
  std::vector<std::array<shape, 3>> robots;
  std::vector<std::array<shape, 1>> humans;
  for (int k = 0; k < 256; ++k) {
    const vec3 s = random_point(rng);
    robots.push_back({capsule{s, s + vec3(0, 0, -0.15), 0.026}, capsule{s + vec3(0, 0, -0.15), s + vec3(-0.137, 0, -0.15), 0.02},
                      oriented_box{s + vec3(-0.2, 0, -0.15), Eigen::Matrix3d::Identity(), vec3(0.0345, 0.0325, 0.011)}});
    humans.push_back({random_forearm(rng)});
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(min_distance(robots[k & 255], humans[k & 255]).distance);
    ++k;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_min_distance_arm_forearm);

}  // namespace
