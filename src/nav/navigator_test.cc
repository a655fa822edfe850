#include "nav/navigator.h"

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "nav/drive_test_util.h"

namespace sigma {
namespace nav {
namespace {
using namespace testutil;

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

// 6 x 4 m room, 0.05 m cells, a 0.6 x 1.8 m counter against the west wall (as reception's home
// base); robot radius 0.25 + clearance 0.1, inflation 1 m (the navigator's defaults).
std::shared_ptr<Costmap> counterMap() {
  GridMap m(120, 80, 0.05);
  for (int i = 0; i < 120; ++i) m.at(i, 0) = m.at(i, 79) = 100;
  for (int j = 0; j < 80; ++j) m.at(0, j) = m.at(119, j) = 100;
  for (int i = 0; i < 12; ++i)
    for (int j = 22; j < 58; ++j) m.at(i, j) = 100;  // x < 0.6, 1.1 <= y < 2.9
  return std::make_shared<Costmap>(m, CostmapParams());
}

// Docking beside the counter, facing away from it (the base 0.75 m and, inside the inscribed
// radius, 0.33 m from its face), from the far side of the room facing the counter; both
// followers. The final segment starts at the pre-dock point in front of the base.
TEST_P(NavigatorFollowers, DocksBesideTheCounterThroughThePredockPoint) {
  for (const double base_x : {1.35, 0.93}) {
    NavigatorParams p;
    p.follower = GetParam();
    Navigator nav(p, PlannerParams(), pomdp());
    nav.setCostmap(counterMap());
    const Eigen::Vector3d goal(base_x, 2.0, 0.0);
    const DriveResult r = drive(nav, {4.5, 2.6, M_PI}, goal, 400);
    EXPECT_EQ(r.status, NavStatus::kSucceeded) << r.text << " base x " << base_x;
    EXPECT_LT((r.pose.head<2>() - goal.head<2>()).norm(), p.xy_goal_tolerance + 1e-9);
    EXPECT_LT(std::abs(std::remainder(r.pose.z() - goal.z(), 2 * M_PI)), p.yaw_goal_tolerance);
    // The disc (0.25 m) kept the footprint margin from the counter and the walls.
    EXPECT_GT(r.min_clearance - 0.025, 0.25 + p.footprint_margin - 1e-6) << "base x " << base_x;
    EXPECT_NEAR(nav.predock().x(), base_x + p.predock_distance, 0.1);
    EXPECT_NEAR(nav.predock().y(), 2.0, 0.25);
    std::printf("[ %s ] dock at x %.2f: %.1f s, min clearance %.2f m, %s\n", GetParam().c_str(), base_x, r.time,
                r.min_clearance, r.text.c_str());
  }
}

TEST(Navigator, PersonStandingOnTheGoalIsNotTheMapsObstacle) {
  // A goal only the local layer blocks (someone on the stop pose, seen by the stereo 20 m
  // away) is accepted, those cells forgotten; a goal the static map blocks is still refused.
  NavigatorParams p;
  p.follower = "pure_pursuit";
  Navigator nav(p, PlannerParams(), nullptr);
  auto cm = counterMap();
  CostmapParams cp = cm->params();
  cp.obstacle_hits = 1;
  cp.obstacle_static_margin = 0;
  cm->setParams(cp);
  nav.setCostmap(cm);
  std::vector<Eigen::Vector2d> person, far_away;
  for (double a = 0; a < 2 * M_PI; a += 0.2) {
    person.push_back(Eigen::Vector2d(3.1, 2.0) + 0.15 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    far_away.push_back(Eigen::Vector2d(4.4, 1.2) + 0.1 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  person.insert(person.end(), far_away.begin(), far_away.end());
  cm->updateObstacles(person, {}, 0.0);
  const int marked = cm->obstacleCells();
  ASSERT_GT(marked, 4);
  Eigen::Vector3d q(4.0, 2.5, M_PI);
  const NavCommand c = nav.setGoal({3.0, 2.0, 0}, 0.1, &q);
  ASSERT_EQ(c.status, NavStatus::kActive) << c.text;
  EXPECT_NE(c.text.find("not on the map at the goal forgotten"), std::string::npos) << c.text;
  EXPECT_GT(cm->obstacleCells(), 0);                 // the obstacle far from the goal stays
  EXPECT_LT(cm->obstacleCells(), marked);
  EXPECT_GT(cm->obstacleDistance(int(3.0 / 0.05), int(2.0 / 0.05)), 0.5);
  const NavCommand touch = nav.setGoal({0.8, 2.0, 0}, 0.2, &q);    // beside the counter
  EXPECT_EQ(touch.status, NavStatus::kAborted);
  EXPECT_NE(touch.text.find("goal in an obstacle"), std::string::npos) << touch.text;
}

TEST(Navigator, DockingGoalsAndTheFootprintCheck) {
  NavigatorParams p;
  p.follower = "pure_pursuit";
  Navigator nav(p, PlannerParams(), nullptr);
  auto cm = counterMap();
  nav.setCostmap(cm);
  Eigen::Vector3d q(4.0, 2.0, M_PI);
  // In the open: no docking; beside the counter: docking; the disc would touch it: refused.
  ASSERT_EQ(nav.setGoal({3.0, 2.0, 0}, 0, &q).status, NavStatus::kActive);
  EXPECT_FALSE(nav.docking());
  ASSERT_EQ(nav.setGoal({1.35, 2.0, 0}, 0, &q).status, NavStatus::kActive);
  EXPECT_TRUE(nav.docking());
  EXPECT_GT(cm->obstacleDistance(int(nav.predock().x() / 0.05), int(nav.predock().y() / 0.05)), 1.0);
  EXPECT_EQ(nav.path().back(), Eigen::Vector2d(1.35, 2.0));
  // In the open but facing the east wall 1.0 m ahead: docked too (from the west).
  ASSERT_EQ(nav.setGoal({4.6, 1.5, 0}, 0, &q).status, NavStatus::kActive);
  EXPECT_TRUE(nav.docking());
  EXPECT_LT(nav.predock().x(), 4.6 - 1.0);
  ASSERT_EQ(nav.setGoal({4.6, 1.5, M_PI}, 0, &q).status, NavStatus::kActive);  // facing the room
  EXPECT_FALSE(nav.docking());
  const NavCommand touch = nav.setGoal({0.8, 2.0, 0}, 0, &q);
  EXPECT_EQ(touch.status, NavStatus::kAborted);
  EXPECT_NE(touch.text.find("goal in an obstacle"), std::string::npos) << touch.text;
  p.dock_clearance = 0;  // disabled: the planner's own goal
  nav.setParams(p, PlannerParams());
  ASSERT_EQ(nav.setGoal({1.35, 2.0, 0}, 0, &q).status, NavStatus::kActive);
  EXPECT_FALSE(nav.docking());
  // Final approach: a person (local layer) on the segment 0.3 m ahead stops the robot.
  p.dock_clearance = 0.8;
  nav.setParams(p, PlannerParams());
  CostmapParams cp = cm->params();
  cp.obstacle_hits = 1;
  cp.obstacle_static_margin = 0;
  cm->setParams(cp);
  Eigen::Vector3d at(2.55, 2.0, M_PI);  // the pre-dock point, facing the base
  ASSERT_EQ(nav.setGoal({1.35, 2.0, 0}, 0, &at).status, NavStatus::kActive);
  NavCommand c = nav.update(0.2, &at, nullptr);
  EXPECT_GT(c.v, 0) << c.text;
  std::vector<Eigen::Vector2d> person;
  for (double a = 0; a < 2 * M_PI; a += 0.2) person.push_back(Eigen::Vector2d(2.0, 2.0) + 0.15 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  cm->updateObstacles(person, {}, 0.4);
  c = nav.update(0.4, &at, nullptr);
  EXPECT_EQ(c.v, 0);
  EXPECT_NE(c.text.find("waiting"), std::string::npos) << c.text;
  cm->clearObstacles();  // the person left
  c = nav.update(0.6, &at, nullptr);
  EXPECT_GT(c.v, 0) << c.text;
  // Beside the counter (static) the robot keeps waiting (a dock is precise; recoveries clear
  // the local layer); in the open, 0.25 m short of the goal, a person steps right beside it:
  // the robot waits 5 s, then accepts the position, turns to the goal heading, succeeds "short".
  {
    Eigen::Vector3d q2(1.6, 2.0, M_PI);
    ASSERT_EQ(nav.setGoal({1.35, 2.0, 0}, 1.0, &q2).status, NavStatus::kActive);
    EXPECT_GT(nav.update(1.1, &q2, nullptr).v, 0);
    std::vector<Eigen::Vector2d> p2;
    for (double a = 0; a < 2 * M_PI; a += 0.2) p2.push_back(Eigen::Vector2d(1.2, 2.35) + 0.1 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    cm->updateObstacles(p2, {}, 1.0);
    NavCommand w;
    for (double t2 = 1.2; t2 < 12; t2 += 0.2) w = nav.update(t2, &q2, nullptr);
    EXPECT_EQ(w.status, NavStatus::kActive) << w.text;
    EXPECT_NE(w.text.find("waiting"), std::string::npos) << w.text;
    cm->clearObstacles();
  }
  Eigen::Vector3d near(3.25, 2.0, M_PI);
  ASSERT_EQ(nav.setGoal({3.0, 2.0, 0}, 1.0, &near).status, NavStatus::kActive);
  EXPECT_GT(nav.update(1.1, &near, nullptr).v, 0);  // the final approach has started
  person.clear();
  for (double a = 0; a < 2 * M_PI; a += 0.2) person.push_back(Eigen::Vector2d(2.85, 2.35) + 0.1 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  cm->updateObstacles(person, {}, 1.0);
  double t = 1.2;
  for (; t < 4.0; t += 0.2) EXPECT_EQ(nav.update(t, &near, nullptr).v, 0);
  EXPECT_TRUE(nav.active());
  for (; t < 40 && c.status != NavStatus::kSucceeded; t += 0.2) {
    c = nav.update(t, &near, nullptr);
    EXPECT_EQ(c.v, 0);
    near.z() += c.w * 0.2;
  }
  EXPECT_EQ(c.status, NavStatus::kSucceeded);
  EXPECT_NE(c.text.find("25.0 cm short"), std::string::npos) << c.text;
  EXPECT_LT(std::abs(std::remainder(near.z(), 2 * M_PI)), p.yaw_goal_tolerance);
}

TEST(Navigator, PomdpTurnsToAWaypointBehindWithoutDithering) {
  NavigatorParams p;
  Navigator nav(p, PlannerParams(), pomdp());
  nav.setCostmap(counterMap());
  // Goal 3 m behind, to the right (bearing about -150 deg): rotate right, only.
  Eigen::Vector3d q(2.0, 2.0, 0.0);
  ASSERT_EQ(nav.setGoal({5.0, 1.5, 0.0}, 0, &q).status, NavStatus::kActive);
  q.z() = 2.45;
  const WindowOccupancy clear;
  int turns = 0;
  for (double t = 0.2; t < 30; t += 0.2) {
    const double bearing = std::remainder(std::atan2(1.5 - q.y(), 5.0 - q.x()) - q.z(), 2 * M_PI);
    const NavCommand c = nav.update(t, &q, &clear);
    if (std::abs(bearing) < M_PI / 2 - 0.1) break;
    EXPECT_LT(c.w, 0) << "t " << t << " bearing " << bearing << " " << c.text;
    EXPECT_EQ(c.v, 0);
    q.z() += c.w * 0.2;
    ++turns;
  }
  EXPECT_GT(turns, 20);  // ~75 deg at 10 deg/s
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

// A view older than view_timeout stops the robot (it would drive on what it saw a while ago:
// a person who stepped in since is not in it), without counting as blocked; fresh views let it
// go on; a camera silent for longer than blocked_time aborts with the reason. Both followers.
TEST(Navigator, StaleViewStopsTheRobot) {
  for (const std::string follower : {"pomdp", "pure_pursuit"}) {
    NavigatorParams p;
    p.follower = follower;
    Navigator nav(p, PlannerParams(), pomdp());
    nav.setCostmap(doorMap());
    const Eigen::Vector3d q(1.0, 1.0, 0.0);
    const WindowOccupancy clear;
    ASSERT_EQ(nav.setGoal({2.5, 1.0, 0}, 0, &q).status, NavStatus::kActive);
    const NavCommand fresh = nav.update(0.2, &q, &clear, 0.1);
    EXPECT_GT(std::abs(fresh.v) + std::abs(fresh.w), 0.0) << follower << ": " << fresh.text;
    const NavCommand stale = nav.update(0.4, &q, &clear, 0.6);
    EXPECT_EQ(stale.status, NavStatus::kActive);
    EXPECT_EQ(stale.v, 0.0) << follower;
    EXPECT_EQ(stale.w, 0.0) << follower;
    EXPECT_NE(stale.text.find("camera view"), std::string::npos) << stale.text;
    // 25 s of stale views (< blocked_time) and then fresh ones: no recovery was spent on them.
    double t = 0.4;
    for (; t < 25.4; t += 0.2) EXPECT_EQ(nav.update(t, &q, &clear, 0.6 + t - 0.4).v, 0.0);
    EXPECT_EQ(nav.update(t, &q, &clear, 0.1).status, NavStatus::kActive);
    EXPECT_EQ(nav.recoveries(), 0) << follower;
    // No view for longer than blocked_time: abort, naming the camera.
    const NavCommand gone = nav.update(t + 0.2, &q, &clear, p.blocked_time + 1);
    EXPECT_EQ(gone.status, NavStatus::kAborted);
    EXPECT_NE(gone.text.find("no camera view for"), std::string::npos) << gone.text;
    // view_timeout 0: the check is off (the thesis' navigator had none).
    p.view_timeout = 0;
    Navigator off(p, PlannerParams(), pomdp());
    off.setCostmap(doorMap());
    ASSERT_EQ(off.setGoal({2.5, 1.0, 0}, 0, &q).status, NavStatus::kActive);
    const NavCommand on_old = off.update(0.2, &q, &clear, 5.0);
    EXPECT_GT(std::abs(on_old.v) + std::abs(on_old.w), 0.0) << follower;
  }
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

// The office's true grid (worlds/office_grid.pgm: 0.15 m cells, origin (-0.1, -0.1)) with the
// navigator's default costmap (robot 0.25 m + clearance 0.1 m, inflation 1 m).
std::shared_ptr<Costmap> officeMap() {
  return pgmCostmap(std::string(SIGMA_SOURCE_DIR) + "/worlds/office_grid.pgm", 0.15, Eigen::Vector2d(-0.1, -0.1));
}

// The goals of `nav_eval` seed 1 that ended "blocked" before a door or in a room corner
// (docs/navigation.md, closed loop; 11 and 15: the two the simulator still failed after the
// fixes, with the stereo view), each from the previous goal's pose, driven kinematically
// on the office's true grid with the synthetic view: every one is reached within 0.1 m / 5 deg,
// the robot's disc (0.25 m) never touches a wall.
struct OfficeLeg {
  int goal;
  Eigen::Vector3d from, to;
};
const OfficeLeg kOfficeLegs[] = {
    {6, {16.62, 6.28, 64 * M_PI / 180}, {1.17, 7.78, 154 * M_PI / 180}},
    {7, {1.17, 7.78, 154 * M_PI / 180}, {0.72, 11.82, 122 * M_PI / 180}},
    {9, {16.92, 10.62, -4 * M_PI / 180}, {0.72, 1.48, -11 * M_PI / 180}},
    {10, {0.72, 1.48, -11 * M_PI / 180}, {14.52, 18.58, 125 * M_PI / 180}},
    {11, {14.52, 18.58, 125 * M_PI / 180}, {17.08, 9.12, -15 * M_PI / 180}},
    {12, {17.08, 9.12, -15 * M_PI / 180}, {14.38, 7.18, 57 * M_PI / 180}},
    {13, {14.38, 7.18, 57 * M_PI / 180}, {4.92, 16.47, 165 * M_PI / 180}},
    {15, {17.52, 10.92, 102 * M_PI / 180}, {8.68, 3.72, 7 * M_PI / 180}},
    {18, {16.32, 5.08, -56 * M_PI / 180}, {3.42, 2.38, -120 * M_PI / 180}},
    {19, {3.42, 2.38, -120 * M_PI / 180}, {11.08, 14.38, 163 * M_PI / 180}},
};

TEST_P(NavigatorFollowers, OfficeGoalsThroughTheDoors) {
  NavigatorParams p;
  p.follower = GetParam();
  for (const OfficeLeg& leg : kOfficeLegs) {
    Navigator nav(p, PlannerParams(), pomdp());
    nav.setCostmap(officeMap());
    const DriveResult r = drive(nav, leg.from, leg.to, 600);
    EXPECT_EQ(r.status, NavStatus::kSucceeded) << "goal " << leg.goal << ": " << r.text << " at "
                                               << r.pose.transpose();
    EXPECT_LT((r.pose.head<2>() - leg.to.head<2>()).norm(), p.xy_goal_tolerance + 1e-9) << leg.goal;
    EXPECT_GT(r.min_clearance, 0.25 + 0.075) << "goal " << leg.goal << ": the disc touched a wall";
    std::printf("[ %s ] office goal %d: %.1f s, min clearance %.2f m, %s\n", GetParam().c_str(), leg.goal,
                r.time, r.min_clearance, r.text.c_str());
  }
}

}  // namespace
}  // namespace nav
}  // namespace sigma
