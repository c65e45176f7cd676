#pragma once
/// \file
/// The JSON configuration of a catch task (the paper's configuration file, section 5.3),
/// read into a `task_config` with schema validation.
///
/// Every key is optional and takes the default below (the paper's section 7, and the MDP
/// rows of its Figure 6 without noise or human arm); units are metres and radians. An unknown
/// key, a value of the wrong type or out of range is an `error` naming the JSON pointer
/// (`/trajectory/velocity`), what was expected and the value found. Nothing else is guessed.
///
/// ```json
/// { "name": "fig6_free_s1", "model": "mdp",
///   "workspace": { "min": [-0.13, 0.57, 0.22], "max": [0.13, 0.61, 0.48], "step": [0.02, 0.02, 0.02],
///                  "grasp_states": "all" },
///   "action": { "min": [-0.02, -0.02, -0.02], "max": [0.02, 0.02, 0.02], "step": [0.04, 0.04, 0.04] },
///   "trajectory": { "type": "line", "start": [-0.1, 0.53, 0.35], "direction": [1, 0, 0],
///                   "velocity": 0.02, "samples": 9 },
///   "noise": { "mu": 0, "sigma": 1, "neighbours": 5 },
///   "human": { "enabled": false, "length": 0.3, "radius": 0.02, "phi": [2.0943951, 1.0471976] },
///   "ball": { "radius": 0.03 }, "catch": { "distance": 0.02 },
///   "reward": { "norm": "l2", "weights": [1, 1, 1], "unsafe": 50, "goal": 500, "distance_scale": 0 },
///   "discount": 0.95,
///   "controller": { "type": "ideal", "edge": "stay", "arm": "left", "version": "1.0" },
///   "start": { "hand": [0.01, 0.61, 0.36] },
///   "observation": { "mu": 0, "sigma": 1, "neighbours": 7 } }
/// ```
/// Units: the model's noise (/noise, and the authors' chain noise /check) is in trajectory
/// samples (`"unit": "samples"`, the only unit it takes); the simulator's ball noise
/// (/simulator/noise) is in metres (`"unit": "m"`, or `"cm"`, converted), and a σ of more than
/// 0.5 m there is refused as a unit mix-up. The simulator's noise defaults to the model's,
/// σ · metres per sample.
///
/// `"protocol": "authors"` composes the task of the paper's authors' code (their `develop`
/// branch; `problems/authors_protocol.hpp`): robot-major state order, the ball static inside
/// the MDP, state rewards repeated in absorbing states, distances in /reward/distance_scale
/// units; with /start/state (the authors' start index), /trajectory/bump (their deterministic
/// bump: sigma in samples, vector in metres per unit of density) and /check (initial_state, mu,
/// sigma: the chain their model checker was given). `"protocol": "dtplan"` (the default) is
/// dtplan's own model of a moving, noisy ball.
///
/// Trajectory types: `line` (start, direction, velocity, samples), `ellipse` (centre,
/// semi_axes [a, b], u, v, start_angle, angle_step, samples) and `polyline` (points, samples).
/// `distance_scale` 0 means the diagonal of the workspace box in the chosen norm. `observation`
/// is used by `"model": "pomdp"` only: the hand sensed with Gaussian error (mu, sigma in grid steps
/// over `neighbours` cells) and, optionally, the ball's sample too (`sample_sigma` in samples over
/// `sample_neighbours` samples; default 0 and 1: seen exactly), see model/task_pomdp.hpp.
#include <dtplan/core/error.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/space/box.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dtplan {

/// A catch task as configured: plain values, one struct per JSON object.
struct task_config {
  struct workspace_values {
    point<3> min{-0.13, 0.57, 0.22};
    point<3> max{0.13, 0.61, 0.48};
    point<3> step{0.02, 0.02, 0.02};
    std::string grasp_states = "all";  ///< "all" or "graspable"
  };
  struct action_values {
    point<3> min{-0.02, -0.02, -0.02};  ///< per-axis hand displacement range (m)
    point<3> max{0.02, 0.02, 0.02};
    point<3> step{0.04, 0.04, 0.04};    ///< action discretisation step: values min, min + step, ..., max
  };
  struct trajectory_values {
    std::string type = "line";  ///< "line", "ellipse" or "polyline"
    std::size_t samples = 9;
    // line
    point<3> start{-0.10, 0.53, 0.35};
    point<3> direction{1.0, 0.0, 0.0};
    real velocity = 0.02;  ///< m per control step (V_x)
    // ellipse
    point<3> centre{0.0, 0.53, 0.35};
    std::array<real, 2> semi_axes{0.10, 0.05};
    point<3> u{1.0, 0.0, 0.0};
    point<3> v{0.0, 0.0, 1.0};
    real start_angle = 0.0;
    real angle_step = std::numbers::pi / 8.0;
    // polyline
    std::vector<point<3>> points{};
    // line: the authors' deterministic bump (0: none)
    real bump_sigma = 0.0;
    point<3> bump{0.0, 0.0, 0.0};
  };
  struct noise_values {
    real mu = 0.0;       ///< in trajectory samples
    real sigma = 0.0;    ///< in trajectory samples; 0 is no noise
    std::size_t neighbours = 5;
  };
  struct human_values {
    bool enabled = false;
    real length = 0.30;
    real radius = 0.02;
    std::array<real, 2> phi{2.0 * std::numbers::pi / 3.0, std::numbers::pi / 3.0};  ///< at start, at end
  };
  struct reward_values {
    std::string norm = "l2";  ///< "l1" or "l2"
    std::array<real, 3> weights{1.0, 1.0, 1.0};  ///< w = <w_s, w_u, w_g>
    real unsafe = 50.0;        ///< c_u (the penalty is -c_u)
    real goal = 500.0;         ///< c_g
    real distance_scale = 0.0; ///< 0: the workspace diagonal
    int digits = 0;            ///< protocol "authors": rewards rounded to this many significant digits (0: exact)
  };
  struct controller_values {
    std::string type = "ideal";  ///< "ideal" or "cartesian"
    std::string edge = "stay";   ///< "stay" (the paper's) or "clamp"
    std::string arm = "left";    ///< for "cartesian": the iCub arm
    std::string version = "1.0"; ///< for "cartesian": the iCub arm version
  };
  struct observation_values {
    real mu = 0.0;
    real sigma = 1.0;
    std::size_t neighbours = 7;
    real sample_sigma = 0.0;            ///< the ball sample sensed with noise (samples; 0: exactly)
    std::size_t sample_neighbours = 1;  ///< over this many nearest samples
  };
  struct simulator_values {
    bool noise_given = false;  ///< /simulator/noise present: else the model's σ · metres per sample
    real sigma_m = 0.0;        ///< m, on each coordinate
    real mu_m = 0.0;           ///< m, along the line of motion
    bool loop = false;         ///< the trajectory starts again after its last sample (the authors' simulator)
  };
  struct check_values {
    std::size_t initial_state = 0;  ///< the authors' chain: `s : [0..N+1] init` this
    real mu = 0.0;                  ///< samples
    real sigma = 1.0;               ///< samples
  };

  std::string name{};
  std::string description{};
  std::string model = "mdp";  ///< "mdp" or "pomdp"
  std::string protocol = "dtplan";  ///< "dtplan" or "authors"
  workspace_values workspace{};
  action_values action{};
  trajectory_values trajectory{};
  noise_values noise{};
  human_values human{};
  real ball_radius = 0.03;
  real catch_distance = 0.02;
  reward_values reward{};
  real discount = 0.95;
  controller_values controller{};
  point<3> start_hand{0.01, 0.61, 0.36};
  std::optional<std::size_t> start_state{};  ///< the authors' start index (protocol "authors")
  observation_values observation{};
  simulator_values simulator{};
  check_values check{};
  std::string source{};  ///< the file it was read from
};

namespace io_detail {

using json = nlohmann::json;

class config_reader {
 public:
  explicit config_reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& pointer, const std::string& expected, const json& found,
                         const std::string& hint = {}) const {
    throw error({.message = "invalid configuration value at " + (pointer.empty() ? std::string("/") : pointer),
                 .where = source_location{.file = file_},
                 .expected = expected,
                 .found = found.is_discarded() ? std::string("nothing") : found.dump(),
                 .hint = hint});
  }

  /// Checks that j is an object whose keys are all in `allowed`.
  void object(const json& j, const std::string& pointer, std::initializer_list<std::string_view> allowed) const {
    if (!j.is_object()) fail(pointer, "an object", j);
    for (const auto& [key, value] : j.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string list;
      for (auto k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
      throw error({.message = "unknown configuration key " + pointer + "/" + key, .where = source_location{.file = file_},
                   .expected = "one of: " + list, .found = "\"" + key + "\"",
                   .hint = "remove the key or correct its spelling"});
    }
  }

  static const json* find(const json& j, const char* key) {
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }

  /// A number in [lo, hi] (open at lo when `lo_open`).
  void number(const json& j, const char* key, const std::string& pointer, real& out, real lo, real hi,
              bool lo_open = false) const {
    const json* v = find(j, key);
    if (!v) return;
    const std::string p = pointer + "/" + key;
    const std::string range = std::string(lo_open ? "(" : "[") + format_real(lo) + ", " + format_real(hi) + "]";
    if (!v->is_number()) fail(p, "a number in " + range, *v);
    const real x = v->get<real>();
    if (!std::isfinite(x) || (lo_open ? !(x > lo) : !(x >= lo)) || !(x <= hi)) fail(p, "a number in " + range, *v);
    out = x;
  }

  void count(const json& j, const char* key, const std::string& pointer, std::size_t& out, std::size_t lo,
             std::size_t hi, bool odd = false) const {
    const json* v = find(j, key);
    if (!v) return;
    const std::string p = pointer + "/" + key;
    const std::string what = std::string(odd ? "an odd integer" : "an integer") + " in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]";
    if (!v->is_number_integer()) fail(p, what, *v);
    const auto x = v->get<long long>();
    if (x < static_cast<long long>(lo) || x > static_cast<long long>(hi) || (odd && x % 2 == 0)) fail(p, what, *v);
    out = static_cast<std::size_t>(x);
  }

  void boolean(const json& j, const char* key, const std::string& pointer, bool& out) const {
    const json* v = find(j, key);
    if (!v) return;
    if (!v->is_boolean()) fail(pointer + "/" + key, "true or false", *v);
    out = v->get<bool>();
  }

  void text(const json& j, const char* key, const std::string& pointer, std::string& out) const {
    const json* v = find(j, key);
    if (!v) return;
    if (!v->is_string()) fail(pointer + "/" + key, "a string", *v);
    out = v->get<std::string>();
  }

  void choice(const json& j, const char* key, const std::string& pointer, std::string& out,
              std::initializer_list<std::string_view> values) const {
    const json* v = find(j, key);
    if (!v) return;
    std::string list;
    for (auto k : values) {  // appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string
      list += list.empty() ? "\"" : " or \"";
      list += k;
      list += '"';
    }
    if (!v->is_string() || std::find(values.begin(), values.end(), v->get<std::string>()) == values.end())
      fail(pointer + "/" + key, list, *v);
    out = v->get<std::string>();
  }

  /// An array of N numbers, each in [lo, hi].
  template <std::size_t N>
  void numbers(const json& v, const std::string& p, std::array<real, N>& out, real lo, real hi) const {
    const std::string what = "an array of " + std::to_string(N) + " numbers in [" + format_real(lo) + ", " +
                             format_real(hi) + "]";
    if (!v.is_array() || v.size() != N) fail(p, what, v);
    std::array<real, N> tmp{};
    for (std::size_t i = 0; i < N; ++i) {
      if (!v[i].is_number()) fail(p + "/" + std::to_string(i), "a number in [" + format_real(lo) + ", " + format_real(hi) + "]", v[i]);
      tmp[i] = v[i].get<real>();
      if (!std::isfinite(tmp[i]) || tmp[i] < lo || tmp[i] > hi)
        fail(p + "/" + std::to_string(i), "a number in [" + format_real(lo) + ", " + format_real(hi) + "]", v[i]);
    }
    out = tmp;
  }
  template <std::size_t N>
  void numbers(const json& j, const char* key, const std::string& pointer, std::array<real, N>& out, real lo,
               real hi) const {
    if (const json* v = find(j, key)) numbers(*v, pointer + "/" + key, out, lo, hi);
  }

  /// A unit 3-vector (within 1e-6).
  void unit(const json& j, const char* key, const std::string& pointer, point<3>& out) const {
    const json* v = find(j, key);
    if (!v) return;
    point<3> tmp{};
    numbers(*v, pointer + "/" + key, tmp, -1.0, 1.0);
    const real n = std::sqrt(tmp[0] * tmp[0] + tmp[1] * tmp[1] + tmp[2] * tmp[2]);
    if (std::abs(n - 1.0) > 1e-6) fail(pointer + "/" + key, "a unit vector (length 1)", *v, "divide it by its length");
    out = tmp;
  }

  /// A noise given in trajectory samples: "unit", when present, must say so.
  void samples_unit(const json& j, const std::string& pointer) const {
    const json* v = find(j, "unit");
    if (!v || (v->is_string() && v->get<std::string>() == "samples")) return;
    fail(pointer + "/unit", "\"samples\" (this noise is in trajectory samples)", *v,
         "a noise in metres belongs to the simulator: /simulator/noise with \"unit\": \"m\"");
  }

  [[nodiscard]] const std::string& file() const noexcept { return file_; }

 private:
  std::string file_;
};

inline void read_config_body(const json& root, task_config& c, const config_reader& r) {
  constexpr real big = 1e6;
  r.object(root, "", {"name", "description", "model", "protocol", "workspace", "action", "trajectory", "noise",
                      "human", "ball", "catch", "reward", "discount", "controller", "start", "observation",
                      "simulator", "check"});
  r.text(root, "name", "", c.name);
  r.text(root, "description", "", c.description);
  r.choice(root, "model", "", c.model, {"mdp", "pomdp"});
  r.choice(root, "protocol", "", c.protocol, {"dtplan", "authors"});
  if (const json* w = config_reader::find(root, "workspace")) {
    r.object(*w, "/workspace", {"min", "max", "step", "grasp_states"});
    r.numbers(*w, "min", "/workspace", c.workspace.min, -big, big);
    r.numbers(*w, "max", "/workspace", c.workspace.max, -big, big);
    r.numbers(*w, "step", "/workspace", c.workspace.step, 1e-6, big);
    r.choice(*w, "grasp_states", "/workspace", c.workspace.grasp_states, {"all", "graspable"});
    for (std::size_t i = 0; i < 3; ++i)
      if (c.workspace.min[i] > c.workspace.max[i])
        r.fail("/workspace/max/" + std::to_string(i), "a number >= /workspace/min/" + std::to_string(i) + " (" +
                                                          format_real(c.workspace.min[i]) + ")",
               json(c.workspace.max[i]));
  }
  if (const json* a = config_reader::find(root, "action")) {
    r.object(*a, "/action", {"min", "max", "step"});
    r.numbers(*a, "min", "/action", c.action.min, -big, big);
    r.numbers(*a, "max", "/action", c.action.max, -big, big);
    r.numbers(*a, "step", "/action", c.action.step, 1e-6, big);
    for (std::size_t i = 0; i < 3; ++i)
      if (c.action.min[i] > c.action.max[i])
        r.fail("/action/max/" + std::to_string(i), "a number >= /action/min/" + std::to_string(i), json(c.action.max[i]));
  }
  if (const json* t = config_reader::find(root, "trajectory")) {
    const std::string p = "/trajectory";
    if (!t->is_object()) r.fail(p, "an object", *t);
    r.choice(*t, "type", p, c.trajectory.type, {"line", "ellipse", "polyline"});
    if (c.trajectory.type == "line") {
      r.object(*t, p, {"type", "samples", "start", "direction", "velocity", "bump"});
      r.numbers(*t, "start", p, c.trajectory.start, -big, big);
      r.unit(*t, "direction", p, c.trajectory.direction);
      r.number(*t, "velocity", p, c.trajectory.velocity, -1.0, 1.0);
      if (const json* b = config_reader::find(*t, "bump")) {
        r.object(*b, p + "/bump", {"sigma", "vector"});
        r.number(*b, "sigma", p + "/bump", c.trajectory.bump_sigma, 0.0, 1000.0);
        r.numbers(*b, "vector", p + "/bump", c.trajectory.bump, -1.0, 1.0);
      }
    } else if (c.trajectory.type == "ellipse") {
      r.object(*t, p, {"type", "samples", "centre", "semi_axes", "u", "v", "start_angle", "angle_step"});
      r.numbers(*t, "centre", p, c.trajectory.centre, -big, big);
      r.numbers(*t, "semi_axes", p, c.trajectory.semi_axes, 0.0, big);
      r.unit(*t, "u", p, c.trajectory.u);
      r.unit(*t, "v", p, c.trajectory.v);
      const auto& u = c.trajectory.u;
      const auto& v = c.trajectory.v;
      if (std::abs(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) > 1e-6)
        r.fail(p + "/v", "a unit vector orthogonal to /trajectory/u", (*t)["v"]);
      r.number(*t, "start_angle", p, c.trajectory.start_angle, -2 * std::numbers::pi, 2 * std::numbers::pi);
      r.number(*t, "angle_step", p, c.trajectory.angle_step, -2 * std::numbers::pi, 2 * std::numbers::pi);
    } else {
      r.object(*t, p, {"type", "samples", "points"});
      const json* pts = config_reader::find(*t, "points");
      if (!pts) r.fail(p + "/points", "an array of [x, y, z] points (a polyline needs its points)", json::value_t::discarded);
      if (!pts->is_array() || pts->empty()) r.fail(p + "/points", "a non-empty array of [x, y, z] points", *pts);
      c.trajectory.points.assign(pts->size(), {});
      for (std::size_t i = 0; i < pts->size(); ++i)
        r.numbers((*pts)[i], p + "/points/" + std::to_string(i), c.trajectory.points[i], -big, big);
    }
    r.count(*t, "samples", p, c.trajectory.samples, 1, 100'000'000);
  }
  if (const json* n = config_reader::find(root, "noise")) {
    r.object(*n, "/noise", {"mu", "sigma", "neighbours", "unit"});
    r.samples_unit(*n, "/noise");
    r.number(*n, "mu", "/noise", c.noise.mu, -1000.0, 1000.0);
    r.number(*n, "sigma", "/noise", c.noise.sigma, 0.0, 1000.0);
    r.count(*n, "neighbours", "/noise", c.noise.neighbours, 1, 63, true);
  }
  if (const json* h = config_reader::find(root, "human")) {
    r.object(*h, "/human", {"enabled", "length", "radius", "phi"});
    r.boolean(*h, "enabled", "/human", c.human.enabled);
    r.number(*h, "length", "/human", c.human.length, 0.0, 10.0, true);
    r.number(*h, "radius", "/human", c.human.radius, 0.0, 10.0);
    r.numbers(*h, "phi", "/human", c.human.phi, 0.0, std::numbers::pi);
  }
  if (const json* b = config_reader::find(root, "ball")) {
    r.object(*b, "/ball", {"radius"});
    r.number(*b, "radius", "/ball", c.ball_radius, 0.0, 10.0);
  }
  if (const json* k = config_reader::find(root, "catch")) {
    r.object(*k, "/catch", {"distance"});
    r.number(*k, "distance", "/catch", c.catch_distance, 0.0, 10.0);
  }
  if (const json* w = config_reader::find(root, "reward")) {
    r.object(*w, "/reward", {"norm", "weights", "unsafe", "goal", "distance_scale", "digits"});
    std::size_t digits = static_cast<std::size_t>(c.reward.digits);
    r.count(*w, "digits", "/reward", digits, 0, 17);
    c.reward.digits = static_cast<int>(digits);
    r.choice(*w, "norm", "/reward", c.reward.norm, {"l1", "l2"});
    r.numbers(*w, "weights", "/reward", c.reward.weights, -big, big);
    r.number(*w, "unsafe", "/reward", c.reward.unsafe, 0.0, big);
    r.number(*w, "goal", "/reward", c.reward.goal, 0.0, big);
    r.number(*w, "distance_scale", "/reward", c.reward.distance_scale, 0.0, big);
  }
  r.number(root, "discount", "", c.discount, 0.0, 1.0, true);
  if (const json* k = config_reader::find(root, "controller")) {
    r.object(*k, "/controller", {"type", "edge", "arm", "version"});
    r.choice(*k, "type", "/controller", c.controller.type, {"ideal", "cartesian"});
    r.choice(*k, "edge", "/controller", c.controller.edge, {"stay", "clamp"});
    r.choice(*k, "arm", "/controller", c.controller.arm, {"left", "right"});
    r.choice(*k, "version", "/controller", c.controller.version, {"1.0", "1.7", "2.0", "2.5", "3.0"});
  }
  if (const json* s = config_reader::find(root, "start")) {
    r.object(*s, "/start", {"hand", "state"});
    r.numbers(*s, "hand", "/start", c.start_hand, -big, big);
    if (config_reader::find(*s, "state")) {
      std::size_t index = 0;
      r.count(*s, "state", "/start", index, 0, 4'000'000'000);
      c.start_state = index;
    }
  }
  if (const json* m = config_reader::find(root, "simulator")) {
    r.object(*m, "/simulator", {"noise", "loop"});
    r.boolean(*m, "loop", "/simulator", c.simulator.loop);
    if (const json* n = config_reader::find(*m, "noise")) {
      const std::string p = "/simulator/noise";
      r.object(*n, p, {"mu", "sigma", "unit"});
      std::string unit = "m";
      r.choice(*n, "unit", p, unit, {"m", "cm"});
      const real scale = unit == "cm" ? 0.01 : 1.0;
      real sigma = 0.0, mu = 0.0;
      r.number(*n, "sigma", p, sigma, 0.0, 1000.0);
      r.number(*n, "mu", p, mu, -1000.0, 1000.0);
      if (sigma * scale > 0.5)
        r.fail(p + "/sigma", "a standard deviation of the ball's position in " + unit + " (at most 0.5 m)", (*n)["sigma"],
               "the simulator's noise is in metres (or \"unit\": \"cm\"); the model's /noise is in trajectory samples");
      c.simulator.noise_given = true;
      c.simulator.sigma_m = sigma * scale;
      c.simulator.mu_m = mu * scale;
    }
  }
  if (const json* k = config_reader::find(root, "check")) {
    r.object(*k, "/check", {"initial_state", "mu", "sigma", "unit"});
    r.samples_unit(*k, "/check");
    r.count(*k, "initial_state", "/check", c.check.initial_state, 0, 4'000'000'000);
    r.number(*k, "mu", "/check", c.check.mu, -1000.0, 1000.0);
    r.number(*k, "sigma", "/check", c.check.sigma, 0.0, 1000.0, true);
  }
  if (const json* o = config_reader::find(root, "observation")) {
    r.object(*o, "/observation", {"mu", "sigma", "neighbours", "sample_sigma", "sample_neighbours"});
    r.number(*o, "mu", "/observation", c.observation.mu, -1000.0, 1000.0);
    r.number(*o, "sigma", "/observation", c.observation.sigma, 0.0, 1000.0);
    r.count(*o, "neighbours", "/observation", c.observation.neighbours, 1, 64);
    r.number(*o, "sample_sigma", "/observation", c.observation.sample_sigma, 0.0, 1000.0);
    r.count(*o, "sample_neighbours", "/observation", c.observation.sample_neighbours, 1, 64);
  }
}

}  // namespace io_detail

/// Parses a task configuration from JSON text; `file` names it in errors. Throws `error` for
/// malformed JSON (with line and column) and for every schema violation (with the JSON pointer).
[[nodiscard]] inline task_config parse_task_config(std::string_view text, const std::string& file = {}) {
  io_detail::json root;
  try {
    root = io_detail::json::parse(text.begin(), text.end(), nullptr, true, /*ignore_comments=*/false);
  } catch (const io_detail::json::parse_error& e) {
    // Line and column of the byte nlohmann stopped at.
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, column = 1;
      else ++column;
    }
    throw error({.message = "malformed JSON", .where = source_location{.file = file, .line = line, .column = column},
                 .expected = "a JSON object", .found = e.what()});
  } catch (const io_detail::json::exception& e) {  // e.g. a number past the range of a double
    throw error({.message = "malformed JSON", .where = source_location{.file = file}, .expected = "numbers within the range of a double",
                 .found = e.what()});
  }
  task_config c;
  c.source = file;
  io_detail::read_config_body(root, c, io_detail::config_reader(file));
  return c;
}

/// Reads a task configuration file (see `parse_task_config`).
[[nodiscard]] inline task_config read_task_config(const std::filesystem::path& path) {
  return parse_task_config(io_detail::read_whole_file(path), path.string());
}

}  // namespace dtplan
