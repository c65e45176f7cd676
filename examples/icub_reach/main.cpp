// icub_reach: which cells of a workspace box the iCub right arm reaches (2 cm grid), and
// how close the robot arm comes to the human forearm along the paper's ball trajectory.
//
//   icub_reach [--free-torso] [--version V] [--csv DIR]
//
// The box (root frame, m): x in [-0.40, -0.14], y in [-0.16, 0.14], z in [-0.10, 0.16],
// around the paper's ball line (sim world x from -0.1 to +0.2 at y = 0.53, z = 0.35,
// i.e. root x = -0.376, z = -0.0676, y from 0.1 down to -0.2). The trajectory table
// samples the ball every 2 cm of that line with the elbow angle phi going linearly from
// 2pi/3 to pi/3, the human forearm a 0.30 m x 0.02 m cylinder from the ball, and gives
// the smallest robot-human distance (i) with the robot at the iCub_SIM home posture and
// (ii) with the robot hand at the ball (IK; the closest point when out of reach).
// With --csv DIR it writes DIR/reach.csv (x,y,z,reachable,error_m) and
// DIR/distance.csv (k,world_x,root_x,root_y,root_z,phi,d_home,d_reach,reach_error).
#include <dtplan/controller.hpp>
#include <dtplan/geometry.hpp>
#include <dtplan/kinematics.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

using namespace dtplan;

int main(int argc, char** argv) {
  bool free_torso = false;
  double version = 1.0;
  std::string csv_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--free-torso") free_torso = true;
    else if (a == "--version" && i + 1 < argc) version = parse_icub_version(argv[++i]);
    else if (a == "--csv" && i + 1 < argc) csv_dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: icub_reach [--free-torso] [--version V] [--csv DIR]\n");
      return 2;
    }
  }
  try {
    const auto arm = make_icub_arm({.version = version, .free_torso = free_torso});
    icub_arm::joint_vector home;
    home << 0, 0, 0, -25, 20, 0, 50, 0, 0, 0;
    home *= std::numbers::pi / 180;

    // 1. Reachability of the box.
    const uniform_grid<3> box_grid(box<3>{{-0.40, -0.16, -0.10}, {-0.14, 0.14, 0.16}}, {0.02, 0.02, 0.02});
    const cartesian_controller<icub_arm> ctrl(arm, box_grid, home);
    std::printf("iCub right arm v%.1f, torso %s: %zu of %zu cells of the 2 cm box reachable (within 1 mm)\n\n", version,
                free_torso ? "free" : "blocked", box_grid.size() - ctrl.unreachable_cells().size(), box_grid.size());
    for (std::size_t kz = box_grid.count(2); kz-- > 0;) {
      const double z = box_grid.region().lower[2] + static_cast<double>(kz) * 0.02;
      std::printf("z = %+.2f   y: %+.2f .. %+.2f (left to right), x: %+.2f (top) .. %+.2f (bottom)\n", z,
                  box_grid.region().lower[1], box_grid.region().upper[1], box_grid.region().upper[0],
                  box_grid.region().lower[0]);
      for (std::size_t kx = box_grid.count(0); kx-- > 0;) {
        std::printf("   ");
        for (std::size_t ky = 0; ky < box_grid.count(1); ++ky)
          std::printf("%c", ctrl.reachable(box_grid.index_of({kx, ky, kz})) ? '#' : '.');
        std::printf("\n");
      }
    }

    // 2. Robot-human distance along the ball line.
    std::printf("\nball line (sim world), elbow angle phi, smallest robot-human arm distance (m):\n");
    std::printf("%3s %8s %28s %7s %9s %9s %9s\n", "k", "world_x", "root (x, y, z)", "phi", "d_home", "d_reach",
                "reach_err");
    const auto home_shapes = icub_arm_shapes(arm, home);
    const int samples = 16;  // world x = -0.1, -0.08, ..., +0.2
    std::ofstream dist_csv, reach_csv;
    if (!csv_dir.empty()) {
      std::filesystem::create_directories(csv_dir);
      reach_csv.open(std::filesystem::path(csv_dir) / "reach.csv");
      dist_csv.open(std::filesystem::path(csv_dir) / "distance.csv");
      if (!reach_csv || !dist_csv) throw error({.message = "cannot write the CSV files in " + csv_dir});
      reach_csv << "x,y,z,reachable,error_m\n";
      for (std::size_t i = 0; i < box_grid.size(); ++i) {
        const auto c = box_grid.representative(i);
        reach_csv << c[0] << ',' << c[1] << ',' << c[2] << ',' << ctrl.reachable(i) << ','
                  << (ctrl.hand_position(i) - Eigen::Vector3d(c[0], c[1], c[2])).norm() << '\n';
      }
      dist_csv << "k,world_x,root_x,root_y,root_z,phi,d_home,d_reach,reach_error\n";
    }
    icub_arm::joint_vector q = home;
    for (int k = 0; k < samples; ++k) {
      const double wx = -0.1 + 0.02 * k;
      const double phi = 2 * std::numbers::pi / 3 - (std::numbers::pi / 3) * k / (samples - 1);
      const Eigen::Vector3d ball = sim_world_point_to_root({wx, 0.53, 0.35});
      const std::array<shape, 1> human{human_forearm(ball, phi)};
      const double d_home = min_distance(home_shapes, human).distance;
      const auto r = inverse_kinematics(arm, ball, q, {.restarts = 10});
      q = r.q;  // follow the ball
      const auto reach_shapes = icub_arm_shapes(arm, r.q);
      const double d_reach = min_distance(reach_shapes, human).distance;
      std::printf("%3d %+8.3f   (%+.3f, %+.3f, %+.3f) %7.4f %+9.4f %+9.4f %9.4f\n", k, wx, ball.x(), ball.y(), ball.z(),
                  phi, d_home, d_reach, r.error);
      if (dist_csv)
        dist_csv << k << ',' << wx << ',' << ball.x() << ',' << ball.y() << ',' << ball.z() << ',' << phi << ','
                 << d_home << ',' << d_reach << ',' << r.error << '\n';
    }
    std::printf("\nunsafe in the paper when d <= 0.02 m (the arm radius); negative d is penetration depth\n");
    if (!csv_dir.empty()) std::printf("wrote %s/reach.csv and %s/distance.csv\n", csv_dir.c_str(), csv_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "icub_reach: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
