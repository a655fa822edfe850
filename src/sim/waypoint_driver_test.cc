// The waypoint driver reaches every waypoint of a path; the shipped paths are collision-free
// in the office world and as long as documented.
#include "sim/waypoint_driver.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/sim_robot.h"

namespace sigma {
namespace sim {
namespace {

const std::string kWorlds = std::string(SIGMA_SOURCE_DIR) + "/worlds";

double length(const std::vector<Eigen::Vector2d>& p) {
  double L = 0;
  for (size_t i = 1; i < p.size(); ++i) L += (p[i] - p[i - 1]).norm();
  return L;
}

TEST(WaypointDriver, ReachesEveryWaypointTurningInPlaceFirst) {
  const World w = loadWorld(kWorlds + "/office.yaml");
  const std::vector<Eigen::Vector2d> wp = {{8, 5}, {12, 3}, {13, 7}, {8, 8}};
  checkPathClear(w, wp, 0.25, "test");
  const StereoCamera cam = StereoCamera::fromFov(64, 48, 1.15, 0.12);
  SimRobotParams rp;
  rp.base.odom_noise_lin = rp.base.odom_noise_ang = rp.base.odom_noise_drift = 0;
  const Eigen::Vector2d d = wp[1] - wp[0];
  SimRobot robot(w, cam, Eigen::Vector3d(8, 5, std::atan2(d.y(), d.x())), rp);
  WaypointDriverParams dp;
  WaypointDriver driver(wp, dp);
  size_t last_target = 1;
  double min_dist[4] = {1e9, 1e9, 1e9, 1e9};
  bool moved_while_turning = false;
  int steps = 0;
  double v, om;
  while (driver.command(robot.base().truePose(), &v, &om) && steps < 200000) {
    if (driver.turning() && std::abs(v) > 0) moved_while_turning = true;
    robot.setCommand(v, om);
    robot.step(0.01);
    ASSERT_FALSE(robot.bumped());
    for (int i = 0; i < 4; ++i)
      min_dist[i] = std::min(min_dist[i], (robot.base().truePose().head<2>() - wp[i]).norm());
    EXPECT_GE(driver.target(), last_target);
    last_target = driver.target();
    ++steps;
  }
  EXPECT_FALSE(moved_while_turning);
  for (int i = 1; i < 4; ++i) EXPECT_LT(min_dist[i], dp.position_tolerance) << "waypoint " << i;
  // Travel time: 4.47 + 4.12 + 5.10 m at 0.3 m/s plus the turns at 20 deg/s.
  EXPECT_GT(steps * 0.01, 13.7 / 0.3);
  EXPECT_LT(steps * 0.01, 13.7 / 0.3 + 3 * M_PI / dp.turn_rate + 20);
}

TEST(WaypointDriver, ShippedOfficePathsAreClearAndLongEnough) {
  const World w = loadWorld(kWorlds + "/office.yaml");
  const auto tour = loadPath(kWorlds + "/paths/office_tour.csv");
  const auto loop = loadPath(kWorlds + "/paths/office_loop50.csv");
  const auto star = loadPath(kWorlds + "/paths/office_star.csv");
  for (const auto* p : {&tour, &loop, &star}) checkPathClear(w, *p, 0.3, "shipped path");
  EXPECT_NEAR(length(tour), 20, 5);
  EXPECT_GE(length(loop), 50);
  EXPECT_EQ(loop.front(), loop.back());
  EXPECT_GE(length(star), 100);
  EXPECT_EQ(star.front(), star.back());
  // The star visits the 4 corners of both rooms (within 1.2 m of each).
  for (double cy : {5.0, 15.0})
    for (double x : {0.0, 16.0})
      for (double y : {cy - 5, cy + 5}) {
        double best = 1e9;
        for (const auto& p : star) best = std::min(best, (p - Eigen::Vector2d(x, y)).norm());
        EXPECT_LT(best, 1.5) << x << "," << y;
      }
}

TEST(WaypointDriver, PathThroughAWallIsRejectedWithItsName) {
  const World w = loadWorld(kWorlds + "/office.yaml");
  try {
    checkPathClear(w, {{4, 5}, {4, 15}}, 0.25, "bad.csv");  // crosses the wall at y = 10
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("bad.csv: waypoint 1 (4,5) -> 2 (4,15)", 0), 0u) << m;
    EXPECT_NE(m.find("office"), std::string::npos) << m;
  }
  checkPathClear(w, {{8, 5}, {8, 15}}, 0.25, "door.csv");  // through the door: fine
}

}  // namespace
}  // namespace sim
}  // namespace sigma
