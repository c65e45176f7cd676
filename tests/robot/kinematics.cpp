// Kinematics: the iCub chain against published and recorded values, the Jacobian
// against finite differences, IK round trips.
#include <dtplan/kinematics.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace dtplan;

namespace {
constexpr real deg = std::numbers::pi / 180;

icub_arm::joint_vector degrees(std::initializer_list<real> v) {
  icub_arm::joint_vector q;
  int i = 0;
  for (real x : v) q[i++] = x * deg;
  return q;
}

icub_arm::joint_vector random_in_limits(const icub_arm& c, std::mt19937_64& rng) {
  icub_arm::joint_vector q;
  for (std::size_t i = 0; i < 10; ++i)
    q[static_cast<int>(i)] = std::uniform_real_distribution<real>(c.link(i).min, c.link(i).max)(rng);
  return c.clamp(q);
}

void check_pose(const icub_arm& c, const icub_arm::joint_vector& q, Eigen::Vector3d p, Eigen::Vector4d aa, real aa_tol) {
  const auto v = pose_vector(end_effector_pose(c, q));
  CHECK((v.segment<3>(0) - p).cwiseAbs().maxCoeff() <= 1e-4);
  CHECK((v.segment<4>(3) - aa).cwiseAbs().maxCoeff() <= aa_tol);
}
}  // namespace

TEST_CASE("icub_arm: the zero pose against the published orientation and the recorded positions") {
  // Orientation sourced (icub-tutorials cartesian_interface.dox): R = [[0,1,0],[0,0,-1],[-1,0,0]].
  Eigen::Matrix3d r;
  r << 0, 1, 0, 0, 0, -1, -1, 0, 0;
  const real s = 1 / std::sqrt(3.0);
  const Eigen::Vector4d aa(s, s, -s, 2 * std::numbers::pi / 3);
  for (double v : {1.0, 1.7, 2.5}) {
    const auto c = make_icub_arm({.version = v});
    CHECK((end_effector_pose(c, icub_arm::joint_vector::Zero()).linear() - r).cwiseAbs().maxCoeff() < 1e-6);
  }
  // Positions: facts icub.md §4.2 (FK of the iKin tables, 4 decimals).
  check_pose(make_icub_arm(), icub_arm::joint_vector::Zero(), {-0.0108, 0.0941, -0.1768}, aa, 1e-6);
  check_pose(make_icub_arm({.version = 1.7}), icub_arm::joint_vector::Zero(), {-0.0108, 0.0941, -0.1808}, aa, 1e-6);
  check_pose(make_icub_arm({.version = 2.5}), icub_arm::joint_vector::Zero(), {-0.0108, 0.0841, -0.1808}, aa, 1e-6);
  check_pose(make_icub_arm({.side = arm_side::left}), icub_arm::joint_vector::Zero(), {-0.0108, -0.0941, -0.1768}, aa, 1e-6);
}

TEST_CASE("icub_arm: home poses against the recorded values") {
  const auto sim_home = degrees({0, 0, 0, -25, 20, 0, 50, 0, 0, 0});
  const auto red_ball_home = degrees({0, 0, 0, -30, 30, 0, 45, 0, 0, 0});
  // The recorded axis-angles have 4 decimals.
  check_pose(make_icub_arm(), sim_home, {-0.2890, 0.1639, 0.0008}, {0.1178, 0.7624, -0.6363, 3.1109}, 1e-4);
  check_pose(make_icub_arm({.side = arm_side::left}), sim_home, {-0.2890, -0.1639, 0.0008},
             {0.0154, 0.6407, -0.7677, 2.9054}, 1e-4);
  check_pose(make_icub_arm(), red_ball_home, {-0.2982, 0.2105, 0.0292}, {-0.1442, -0.7903, 0.5955, 3.0633}, 1e-4);
  check_pose(make_icub_arm({.version = 2.5}), red_ball_home, {-0.3043, 0.2023, 0.0259},
             {-0.1442, -0.7903, 0.5955, 3.0633}, 1e-4);
}

TEST_CASE("icub_arm: defaults, blocking, limit sets and versions") {
  const auto c = make_icub_arm();
  CHECK(c.num_free() == 7);
  for (std::size_t i = 0; i < 3; ++i) CHECK(c.is_blocked(i));
  CHECK(make_icub_arm({.free_torso = true}).num_free() == 10);
  CHECK(c.link(3).min == doctest::Approx(-95.5 * deg));
  CHECK(c.link(6).min == doctest::Approx(5.5 * deg));
  const auto sim = make_icub_arm({.limits = icub_limits::simulator});
  CHECK(sim.link(6).min == doctest::Approx(15.5 * deg));   // elbow
  CHECK(sim.link(0).max == doctest::Approx(70 * deg));     // torso pitch, chain link 0 for v < 3
  CHECK(sim.link(2).min == doctest::Approx(-50 * deg));    // torso yaw
  CHECK(sim.link(8).min == doctest::Approx(-90 * deg));    // wrist pitch
  CHECK(parse_icub_version("v2.5") == 2.5);
  CHECK(parse_icub_version("3") == 3.0);
  CHECK_THROWS_AS((void)parse_icub_version("two"), error);
  CHECK_THROWS_AS((void)parse_icub_version("0.5"), error);
  CHECK(icub_arm_joint_names()[0] == "torso_pitch");
  // Clamping puts blocked joints at their value and the others in their limits.
  icub_arm::joint_vector q = icub_arm::joint_vector::Constant(10.0);
  const auto qc = c.clamp(q);
  CHECK(qc[0] == 0.0);
  CHECK(qc[6] == doctest::Approx(106 * deg));
  CHECK(c.within_limits(qc));
}

TEST_CASE("frames: the simulator world and the root frame") {
  // The paper's ball start, facts icub.md §2.3.
  const Eigen::Vector3d p = sim_world_point_to_root({-0.1, 0.53, 0.35});
  CHECK((p - Eigen::Vector3d(-0.376, 0.1, -0.0676)).norm() < 1e-12);
  CHECK((root_point_to_sim_world(p) - Eigen::Vector3d(-0.1, 0.53, 0.35)).norm() < 1e-12);
  // The simulator's default ball, world (−0.15, 0.65, 0.35), is at root (−0.376, 0.15, 0.0524).
  CHECK((sim_world_point_to_root({-0.15, 0.65, 0.35}) - Eigen::Vector3d(-0.376, 0.15, 0.0524)).norm() < 1e-12);
}

TEST_CASE("jacobian: against central finite differences at random in-limit configurations") {
  std::mt19937_64 rng(11);
  const real h = 1e-6;
  for (double v : {1.0, 2.5, 3.0})
    for (auto side : {arm_side::right, arm_side::left}) {
      const auto c = make_icub_arm({.side = side, .version = v, .free_torso = true});
      for (int trial = 0; trial < 50; ++trial) {
        const auto q = random_in_limits(c, rng);
        const auto frames = forward_kinematics(c, q);
        for (std::size_t k : {std::size_t{5}, std::size_t{7}, std::size_t{10}}) {
          const auto j = geometric_jacobian(frames, k);
          real worst = 0;
          for (int i = 0; i < 10; ++i) {
            icub_arm::joint_vector qp = q, qm = q;
            qp[i] += h;
            qm[i] -= h;
            const auto fp = forward_kinematics(c, qp), fm = forward_kinematics(c, qm);
            const Eigen::Isometry3d& hp = k == 10 ? fp.end_effector : fp.frame[k];
            const Eigen::Isometry3d& hm = k == 10 ? fm.end_effector : fm.frame[k];
            const Eigen::Vector3d dv = (hp.translation() - hm.translation()) / (2 * h);
            const Eigen::AngleAxisd dr(hp.linear() * hm.linear().transpose());
            const Eigen::Vector3d dw = dr.axis() * dr.angle() / (2 * h);
            worst = std::max(worst, (dv - j.block<3, 1>(0, i)).cwiseAbs().maxCoeff());
            worst = std::max(worst, (dw - j.block<3, 1>(3, i)).cwiseAbs().maxCoeff());
          }
          CHECK(worst < 1e-6);
        }
      }
    }
}

TEST_CASE("inverse_kinematics: FK(IK(x)) round trips within 1 mm, never outside the limits") {
  std::mt19937_64 rng(5);
  const auto home = degrees({0, 0, 0, -25, 20, 0, 50, 0, 0, 0});
  for (bool free_torso : {false, true})
    for (auto damping : {ik_damping::identity, ik_damping::diagonal}) {
      CAPTURE(free_torso);
      const auto c = make_icub_arm({.free_torso = free_torso});
      int converged_first = 0;
      for (int trial = 0; trial < 200; ++trial) {
        const Eigen::Vector3d target = end_effector_pose(c, random_in_limits(c, rng)).translation();
        const auto r = inverse_kinematics(c, target, home, {.damping = damping, .restarts = 20});
        converged_first += r.attempts == 1;
        CHECK(r.converged());
        CHECK(c.within_limits(r.q));
        for (std::size_t i = 0; i < 3; ++i)
          if (!free_torso) CHECK(r.q[static_cast<int>(i)] == 0.0);
        const Eigen::Vector3d reached = end_effector_pose(c, r.q).translation();
        CHECK((reached - target).norm() < 1e-3);
        CHECK((reached - r.position).norm() < 1e-12);
      }
      CHECK(converged_first > 160);  // most targets need no restart from the home pose
    }
}

TEST_CASE("inverse_kinematics: an unreachable target returns the closest point and says so") {
  const auto c = make_icub_arm();
  const auto home = degrees({0, 0, 0, -25, 20, 0, 50, 0, 0, 0});
  const Eigen::Vector3d far(-1.5, 0.3, 0.2);
  const auto r = inverse_kinematics(c, far, home, {.restarts = 5});
  CHECK_FALSE(r.converged());
  CHECK(c.within_limits(r.q));
  CHECK(r.error == doctest::Approx((far - r.position).norm()));
  // No sampled configuration comes closer than the returned point (up to 1 mm).
  std::mt19937_64 rng(3);
  real sampled_best = 1e9;
  for (int k = 0; k < 20000; ++k)
    sampled_best = std::min(sampled_best, (end_effector_pose(c, random_in_limits(c, rng)).translation() - far).norm());
  CHECK(r.error <= sampled_best + 1e-3);
  // Stop criteria: one iteration is not enough to converge from home.
  const auto one = inverse_kinematics(c, Eigen::Vector3d(-0.25, 0.1, 0.1), home, {.stop = iteration_limit{1}});
  CHECK(one.status == ik_status::iteration_limit);
  CHECK(one.iterations == 1);
  CHECK_THROWS_AS((void)inverse_kinematics(c, Eigen::Vector3d(NAN, 0, 0), home), error);
}

TEST_CASE("inverse_kinematics: the keep-the-elbow-low task lowers the elbow") {
  const auto c = make_icub_arm();
  const auto home = degrees({0, 0, 0, -25, 20, 0, 50, 0, 0, 0});
  const Eigen::Vector3d target(-0.3, 0.15, 0.05);
  const auto plain = inverse_kinematics(c, target, home);
  const auto low = inverse_kinematics(c, target, home, {.elbow_weight = 0.05});
  REQUIRE(plain.converged());
  REQUIRE(low.converged());
  const real z_plain = forward_kinematics(c, plain.q).frame[7].translation().z();
  const real z_low = forward_kinematics(c, low.q).frame[7].translation().z();
  CHECK(z_low < z_plain);
}

TEST_CASE("icub_arm_constraints: the solver's shoulder and elbow rows") {
  const auto c = icub_arm_constraints(1.0);
  CHECK(c.size() == 7);
  CHECK(icub_arm_constraints(3.0).size() == 4);  // no tendon rows from v3
  // The iCub_SIM home posture has shoulder roll 20° and yaw 0°: the torso-clearance row
  // needs roll − m_s·yaw ≥ 28° + 37°·m_s ≈ 26.42°, so it is violated by ≈ 6.42°.
  const Eigen::VectorXd home = degrees({0, 0, 0, -25, 20, 0, 50, 0, 0, 0});
  CHECK(c.violation(home) == doctest::Approx((28.0 - 5.0 * 37.0 / 117.0 - 20.0) * deg));
  REQUIRE(c.violated(home).size() == 1);
  CHECK(c.violated(home)[0] == "upper arm clear of the torso");
  // demoRedBall's home (roll 30°) satisfies every row.
  CHECK(c.satisfied(Eigen::VectorXd(degrees({0, 0, 0, -30, 30, 0, 45, 0, 0, 0}))));
  // Abduction beyond 100° is not allowed. At full elbow flexion (106°) the elbow rows
  // |q_ps| ≤ 302.5° − 2.5·q_el leave prosup only ±37.5°.
  CHECK_FALSE(c.satisfied(Eigen::VectorXd(degrees({0, 0, 0, -30, 110, 0, 45, 0, 0, 0}))));
  CHECK(c.satisfied(Eigen::VectorXd(degrees({0, 0, 0, -30, 30, 0, 106, 37, 0, 0}))));
  CHECK(c.violated(Eigen::VectorXd(degrees({0, 0, 0, -30, 30, 0, 106, 38, 0, 0}))) ==
        std::vector<std::string>{"forearm clear of the upper arm (1)"});
  CHECK(c.violated(Eigen::VectorXd(degrees({0, 0, 0, -30, 30, 0, 106, -38, 0, 0}))) ==
        std::vector<std::string>{"forearm clear of the upper arm (2)"});
  CHECK_THROWS_AS((void)c.violation(Eigen::VectorXd::Zero(3)), error);
}

TEST_CASE("inverse_kinematics: with the solver's constraints, feasible starts give feasible solutions") {
  const auto arm = make_icub_arm();
  const auto cons = icub_arm_constraints(1.0);
  const auto start = degrees({0, 0, 0, -30, 30, 0, 45, 0, 0, 0});
  REQUIRE(cons.satisfied(Eigen::VectorXd(start)));
  std::mt19937_64 rng(21);
  int converged = 0, tried = 0;
  while (tried < 100) {
    const auto q = random_in_limits(arm, rng);
    if (!cons.satisfied(Eigen::VectorXd(q))) continue;
    ++tried;
    const Eigen::Vector3d target = end_effector_pose(arm, q).translation();
    // Iterations only, never wall-clock time: the outcome must not depend on how fast the build
    // runs (sanitizers, a loaded machine).
    const auto r = inverse_kinematics(arm, target, start, {.stop = iteration_limit{300}, .constraints = &cons});
    CHECK(r.status != ik_status::time_limit);
    CHECK(cons.satisfied(Eigen::VectorXd(r.q), 1e-9));
    CHECK(arm.within_limits(r.q));
    converged += r.converged();
  }
  // 72 of 100 with g++ 12 at -O0, -O1 + ASan/UBSan and -O3, and with clang 14 + ASan/UBSan: the
  // count is deterministic (fixed seed, iteration limit only), so it is asserted exactly; the rest
  // stall in local optima against a constraint row.
  MESSAGE(converged << " of 100 constrained solves converged from one start");
  CHECK(converged == 72);
}
