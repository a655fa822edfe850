#include "nav/navigator.h"

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "pomdp/pomdp_reader.h"

namespace sigma {
namespace nav {
namespace {

// 6 x 4 m, 0.1 m cells, outer walls, a wall at x = 3 m with a 1 m door at y 2.5..3.5 m.
std::shared_ptr<Costmap> doorMap() {
  GridMap m(60, 40, 0.1);
  for (int i = 0; i < 60; ++i) m.at(i, 0) = m.at(i, 39) = 100;
  for (int j = 0; j < 40; ++j) {
    m.at(0, j) = m.at(59, j) = 100;
    if (j < 25 || j >= 35) m.at(30, j) = 100;
  }
  CostmapParams p;
  p.robot_radius = 0.2;
  p.clearance = 0.05;
  p.inflation_radius = 0.6;
  return std::make_shared<Costmap>(m, p);
}

// What the floor detector would see: share of obstacle cells in three sectors ahead.
WindowOccupancy synthView(const Costmap& cm, const Eigen::Vector3d& q) {
  auto sector = [&](double a0, double a1) {
    int n = 0, occ = 0;
    for (double r = 0.4; r <= 1.4; r += 0.1)
      for (double a = a0; a <= a1; a += 0.05) {
        const Eigen::Vector2d p = q.head<2>() + r * Eigen::Vector2d(std::cos(q.z() + a), std::sin(q.z() + a));
        ++n;
        occ += cm.costAt(p) >= Costmap::kLethal;
      }
    return double(occ) / n;
  };
  WindowOccupancy w;
  w.left = sector(0.2, 0.5);
  w.centre = sector(-0.2, 0.2);
  w.right = sector(-0.5, -0.2);
  return w;
}

struct DriveResult {
  NavStatus status;
  std::string text;
  Eigen::Vector3d pose;
  double min_clearance = 1e9, time = 0;
};

DriveResult drive(Navigator& nav, Eigen::Vector3d q, const Eigen::Vector3d& goal, double t_max) {
  const double dt = 0.2;
  DriveResult r;
  NavCommand c = nav.setGoal(goal, 0.0, &q);
  for (double t = 0; t < t_max && c.status != NavStatus::kSucceeded && c.status != NavStatus::kAborted; t += dt) {
    const WindowOccupancy v = synthView(*nav.costmap(), q);
    c = nav.update(t, &q, &v);
    q.z() += c.w * dt;
    q.x() += c.v * dt * std::cos(q.z());
    q.y() += c.v * dt * std::sin(q.z());
    int cx, cy;
    if (nav.costmap()->cellOf(q.head<2>(), &cx, &cy))
      r.min_clearance = std::min(r.min_clearance, nav.costmap()->obstacleDistance(cx, cy));
    r.time = t;
    if (getenv("NAV_TRACE") && std::fmod(t, 1.0) < dt / 2) std::printf("t %.1f q %.2f %.2f %.0f v %.2f w %.2f %s L%.2f C%.2f R%.2f\n", t, q.x(), q.y(), q.z() * 57.3, c.v, c.w, c.text.c_str(), v.left, v.centre, v.right);
  }
  if (nav.active()) c.status = NavStatus::kActive;
  r.status = c.status;
  r.text = c.text;
  r.pose = q;
  return r;
}

std::shared_ptr<PathFollowPomdp> pomdp() {
  pomdp::Model m = pomdp::parsePomdp(pathFollowPomdp(PathFollowNoise()), "path_follow");
  const auto v = pomdp::ValueFunction::read(std::string(SIGMA_SOURCE_DIR) + "/models/path_follow.alpha", 32, 3);
  return std::make_shared<PathFollowPomdp>(m, v);
}

class NavigatorFollowers : public ::testing::TestWithParam<std::string> {};

TEST_P(NavigatorFollowers, ThroughTheDoorToThePreciseGoalPose) {
  NavigatorParams p;
  p.follower = GetParam();
  Navigator nav(p, PlannerParams(), pomdp());
  nav.setCostmap(doorMap());
  const Eigen::Vector3d goal(4.5, 1.0, M_PI / 2);
  const DriveResult r = drive(nav, {1.0, 1.0, 0.0}, goal, 300);
  EXPECT_EQ(r.status, NavStatus::kSucceeded) << r.text;
  EXPECT_LT((r.pose.head<2>() - goal.head<2>()).norm(), p.xy_goal_tolerance + 1e-9);
  EXPECT_LT(std::abs(std::remainder(r.pose.z() - goal.z(), 2 * M_PI)), p.yaw_goal_tolerance);
  EXPECT_GT(r.min_clearance, 0.2) << "the robot disc (0.2 m) never touched a wall";
  std::printf("[ %s ] %.1f s, min clearance %.2f m, %s\n", GetParam().c_str(), r.time, r.min_clearance,
              r.text.c_str());
}

INSTANTIATE_TEST_SUITE_P(Both, NavigatorFollowers, ::testing::Values("pure_pursuit", "pomdp"));

TEST(Navigator, AbortReasons) {
  NavigatorParams p;
  p.follower = "pure_pursuit";
  Navigator nav(p, PlannerParams(), nullptr);
  Eigen::Vector3d q(1, 1, 0);
  EXPECT_NE(nav.setGoal({2, 2, 0}, 0, &q).text.find("no map"), std::string::npos);
  nav.setCostmap(doorMap());
  EXPECT_NE(nav.setGoal({3.0, 1.0, 0}, 0, &q).text.find("goal in an obstacle"), std::string::npos);
  EXPECT_NE(nav.setGoal({9.0, 1.0, 0}, 0, &q).text.find("goal is off the map"), std::string::npos);
  EXPECT_NE(nav.setGoal({2, 2, 0}, 0, nullptr).text.find("not localized"), std::string::npos);
  // Lost localization while driving.
  ASSERT_EQ(nav.setGoal({2, 2, 0}, 0, &q).status, NavStatus::kActive);
  EXPECT_EQ(nav.update(1.0, nullptr, nullptr).status, NavStatus::kActive);
  const NavCommand lost = nav.update(3.5, nullptr, nullptr);
  EXPECT_EQ(lost.status, NavStatus::kAborted);
  EXPECT_NE(lost.text.find("not localized"), std::string::npos) << lost.text;
  // A robot that does not move: recoveries, then "blocked".
  ASSERT_EQ(nav.setGoal({5, 1, 0}, 0, &q).status, NavStatus::kActive);
  NavCommand c;
  double t = 0;
  for (; t < 200 && c.status != NavStatus::kAborted; t += 0.5) c = nav.update(t, &q, nullptr);
  EXPECT_EQ(c.status, NavStatus::kAborted);
  EXPECT_NE(c.text.find("blocked for"), std::string::npos) << c.text;
  EXPECT_EQ(nav.recoveries(), p.max_recoveries);
  EXPECT_NEAR(t, (p.max_recoveries + 1) * p.blocked_time, 2.0);
  // A closed door: no path.
  GridMap m = doorMap()->staticMap();
  for (int j = 0; j < 40; ++j) m.at(30, j) = 100;
  nav.setCostmap(std::make_shared<Costmap>(m, doorMap()->params()));
  EXPECT_NE(nav.setGoal({5, 1, 0}, 0, &q).text.find("no path"), std::string::npos);
  EXPECT_THROW(Navigator(NavigatorParams(), PlannerParams(), nullptr), std::invalid_argument);
}

TEST(Navigator, ReplansWhenAnObstacleBlocksThePath) {
  NavigatorParams p;
  p.follower = "pure_pursuit";
  Navigator nav(p, PlannerParams(), nullptr);
  auto cm = doorMap();
  cm->setParams([&] {
    CostmapParams cp = cm->params();
    cp.obstacle_hits = 1;
    return cp;
  }());
  nav.setCostmap(cm);
  Eigen::Vector3d q(1, 1, 0);
  ASSERT_EQ(nav.setGoal({2.5, 1.0, 0}, 0, &q).status, NavStatus::kActive);
  const int before = nav.replans();
  // A box appears on the straight path at x = 1.8 m.
  std::vector<Eigen::Vector2d> box;
  for (double y = 0.6; y <= 1.4; y += 0.05) box.emplace_back(1.8, y);
  cm->updateObstacles(box, {}, 2.0);
  nav.update(2.0, &q, nullptr);
  EXPECT_EQ(nav.replans(), before + 1);
  for (const auto& pt : nav.path()) EXPECT_FALSE(std::abs(pt.x() - 1.8) < 0.05 && std::abs(pt.y() - 1.0) < 0.45);
}

}  // namespace
}  // namespace nav
}  // namespace sigma
