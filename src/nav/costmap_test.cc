#include "nav/costmap.h"

#include <cmath>

#include <gtest/gtest.h>

namespace sigma {
namespace nav {
namespace {

CostmapParams handParams() {
  CostmapParams p;
  p.robot_radius = 0.2;
  p.clearance = 0.1;  // inscribed 0.3 m
  p.inflation_radius = 0.6;
  p.cost_scaling_factor = 3.0;
  p.obstacle_hits = 1;
  return p;
}

// One obstacle cell at (5, 5) of an 11 x 11 grid of 0.1 m cells; every value computed by hand
// from 252 * exp(-3 * (d - 0.3)).
TEST(Costmap, InflationMatchesHandComputedCells) {
  GridMap m(11, 11, 0.1);
  m.at(5, 5) = 100;
  Costmap cm(m, handParams());
  EXPECT_EQ(cm.cost(5, 5), Costmap::kLethal);
  EXPECT_EQ(cm.cost(6, 5), Costmap::kInscribed);  // d 0.1
  EXPECT_EQ(cm.cost(7, 5), Costmap::kInscribed);  // d 0.2
  EXPECT_EQ(cm.cost(7, 7), Costmap::kInscribed);  // d 0.283
  EXPECT_EQ(cm.cost(8, 5), Costmap::kInscribed);  // d 0.3 (the boundary belongs inside)
  EXPECT_EQ(cm.cost(9, 5), 187);   // d 0.4: 252 e^-0.3 = 186.7
  EXPECT_EQ(cm.cost(10, 5), 138);  // d 0.5: 252 e^-0.6 = 138.3
  EXPECT_EQ(cm.cost(8, 7), 210);   // d 0.3606: 252 e^-0.1817 = 210.2
  EXPECT_EQ(cm.cost(5, 0), 138);   // d 0.5 along y
  EXPECT_EQ(cm.cost(9, 8), 138);   // d = sqrt(0.16 + 0.09) = 0.5
  EXPECT_EQ(cm.cost(0, 0), 0);     // d 0.707 > inflation radius
  EXPECT_NEAR(cm.obstacleDistance(9, 5), 0.4, 1e-6);
  EXPECT_FALSE(cm.traversable(8, 5));
  EXPECT_TRUE(cm.traversable(9, 5));
}

TEST(Costmap, InflationCostFunction) {
  const CostmapParams p = handParams();
  EXPECT_EQ(inflationCost(0.0, p), Costmap::kLethal);
  EXPECT_EQ(inflationCost(0.25, p), Costmap::kInscribed);
  EXPECT_EQ(inflationCost(0.45, p), static_cast<uint8_t>(std::lround(252 * std::exp(-0.45))));
  EXPECT_EQ(inflationCost(0.61, p), 0);
}

TEST(Costmap, UnknownCellsConfigurable) {
  GridMap m(5, 5, 0.1);
  m.at(0, 0) = -1;
  CostmapParams p = handParams();
  p.unknown_is_obstacle = true;
  EXPECT_EQ(Costmap(m, p).cost(0, 0), Costmap::kUnknown);
  EXPECT_FALSE(Costmap(m, p).traversable(0, 0));
  p.unknown_is_obstacle = false;
  EXPECT_EQ(Costmap(m, p).cost(0, 0), 0);
  EXPECT_TRUE(Costmap(m, p).traversable(0, 0));
}

TEST(Costmap, OccupiedThreshold) {
  GridMap m(5, 5, 0.1);
  m.at(0, 0) = 64;
  m.at(4, 4) = 65;
  Costmap cm(m, handParams());
  EXPECT_NE(cm.cost(0, 0), Costmap::kLethal);
  EXPECT_EQ(cm.cost(4, 4), Costmap::kLethal);
}

TEST(Costmap, LocalLayerNeedsHitsAndDecays) {
  GridMap m(20, 20, 0.1);
  CostmapParams p = handParams();
  p.obstacle_hits = 2;
  p.obstacle_decay = 5.0;
  Costmap cm(m, p);
  const std::vector<Eigen::Vector2d> obs = {{1.05, 1.05}};
  cm.updateObstacles(obs, {}, 0.0);
  EXPECT_EQ(cm.cost(10, 10), 0) << "one view is not enough";
  cm.updateObstacles(obs, {}, 1.0);
  EXPECT_EQ(cm.cost(10, 10), Costmap::kLethal);
  EXPECT_EQ(cm.cost(12, 10), Costmap::kInscribed);
  EXPECT_EQ(cm.obstacleCells(), 1);
  // Out of view (no points there) it is remembered until the decay time...
  cm.updateObstacles({}, {}, 4.0);
  EXPECT_EQ(cm.cost(10, 10), Costmap::kLethal);
  cm.decay(6.5);
  EXPECT_EQ(cm.cost(10, 10), 0);
  // ... and free floor seen over it clears it at once.
  cm.updateObstacles(obs, {}, 7.0);
  cm.updateObstacles(obs, {}, 7.1);
  EXPECT_EQ(cm.cost(10, 10), Costmap::kLethal);
  cm.updateObstacles({}, {{1.02, 1.08}}, 7.2);
  EXPECT_EQ(cm.cost(10, 10), 0);
  cm.updateObstacles(obs, {}, 8.0);
  cm.updateObstacles(obs, {}, 8.1);
  cm.clearObstacles();
  EXPECT_EQ(cm.obstacleCells(), 0);
}

TEST(Costmap, LocalObstaclesBesideStaticOnesAreNotMarked) {
  GridMap m(20, 20, 0.1);
  m.at(10, 10) = 100;
  CostmapParams p = handParams();
  p.obstacle_static_margin = 0.25;
  Costmap cm(m, p);
  cm.updateObstacles({{1.25, 1.05}, {1.45, 1.05}}, {}, 0.0);  // 0.2 m and 0.4 m from the wall cell
  EXPECT_EQ(cm.obstacleCells(), 1);
  EXPECT_EQ(cm.cost(14, 10), Costmap::kLethal);
  EXPECT_NE(cm.cost(12, 10), Costmap::kLethal);
}

// The door case (office goals 6-19 "blocked" before doors, docs/navigation.md): 0.15 m cells
// as the office's grid, the navigator's defaults (robot 0.25 + 0.1 m), a wall at x 3.9-4.2 m
// with a 1.2 m door at y 2.4-3.6 m. SGBM's errors seen from the corridor (x > 4.2) put
// obstacle points behind the wall and in front of it, 0.45-0.9 m off it at 2-3 m range,
// outside obstacle_static_margin (0.3 m): they used to be marked and narrowed or shut the door.
TEST(Costmap, StereoErrorsNearWallsAndDoorsAreExplainedByTheStaticMap) {
  GridMap m(54, 40, 0.15);
  for (int j = 0; j < 40; ++j)
    if (j < 16 || j >= 24) m.at(26, j) = m.at(27, j) = 100;
  const Eigen::Vector2d behind(3.0, 3.9), front(4.65, 1.0), door(4.05, 3.0);
  const Eigen::Vector2d eye_b(5.0, 4.5), eye_far(6.6, 1.0), eye_near(5.4, 1.0), eye_d(5.4, 3.0);
  {  // Without the camera position: the old rule (static margin only) marks all of them.
    Costmap cm(m, CostmapParams());
    int x, y;
    ASSERT_TRUE(cm.cellOf(front, &x, &y));
    EXPECT_NEAR(cm.staticObstacleDistance(x, y), 0.6, 1e-6);  // > the 0.3 m margin
    for (int k = 0; k < 2; ++k) cm.updateObstacles({behind, front}, {}, k);
    EXPECT_EQ(cm.obstacleCells(), 2);
  }
  Costmap cm(m, CostmapParams());
  // Seen through the wall: the ray from (5, 4.5) crosses the wall at y 4.2-4.3 (above the door).
  EXPECT_TRUE(cm.explainedByStatic(eye_b, behind));
  // 0.45 m in front of the wall face at 1.95 m range: tolerance 0.3 + 0.07 * 1.95^2 = 0.57 m.
  EXPECT_TRUE(cm.explainedByStatic(eye_far, front));
  // The same point at 0.75 m range: tolerance 0.34 m < 0.45 m: a real obstacle, marked.
  EXPECT_FALSE(cm.explainedByStatic(eye_near, front));
  // In the doorway, seen straight through it (1.35 m, the room behind is free): marked.
  EXPECT_FALSE(cm.explainedByStatic(eye_d, door));
  for (int k = 0; k < 2; ++k) {
    cm.updateObstacles({behind}, {}, k, &eye_b);
    cm.updateObstacles({front}, {}, k, &eye_far);
  }
  EXPECT_EQ(cm.obstacleCells(), 0) << "phantoms behind / in front of the wall not marked";
  int dx, dy;
  ASSERT_TRUE(cm.cellOf(Eigen::Vector2d(4.05, 3.0), &dx, &dy));
  EXPECT_TRUE(cm.traversable(dx, dy)) << "the door stays open";
  EXPECT_NEAR(cm.obstacleDistance(dx, dy), 0.6, 1e-6);  // 4 cells to the jamb
  for (int k = 0; k < 2; ++k) cm.updateObstacles({front}, {}, 2 + k, &eye_near);
  EXPECT_EQ(cm.obstacleCells(), 1) << "close to the camera the same point is an obstacle";
  for (int k = 0; k < 2; ++k) cm.updateObstacles({door}, {}, 4 + k, &eye_d);
  EXPECT_EQ(cm.obstacleCells(), 2);
  EXPECT_FALSE(cm.traversable(dx, dy)) << "someone standing in the doorway closes it";
  // obstacle_range_error < 0: the test is off, as without the camera position.
  CostmapParams off;
  off.obstacle_range_error = -1;
  Costmap cm2(m, off);
  for (int k = 0; k < 2; ++k) cm2.updateObstacles({behind}, {}, k, &eye_b);
  EXPECT_EQ(cm2.obstacleCells(), 1);
}

// obstacle_hits counts views, not points: one frame's stereo mismatch puts dozens of points
// into a cell (office goal 5 in nav_eval: a burst of 20 phantom cells in the doorway at once,
// the door closed, the plan went the long way round). Before: one view marked them.
TEST(Costmap, ObstacleHitsCountViewsNotPoints) {
  GridMap m(20, 20, 0.1);
  CostmapParams p = handParams();
  p.obstacle_hits = 2;
  Costmap cm(m, p);
  const std::vector<Eigen::Vector2d> burst(25, Eigen::Vector2d(1.05, 1.05));
  cm.updateObstacles(burst, {}, 0.0);
  EXPECT_EQ(cm.obstacleCells(), 0) << "one view";
  cm.updateObstacles({{1.05, 1.05}}, {}, 0.1);
  EXPECT_EQ(cm.obstacleCells(), 1) << "the second view marks it";
  cm.updateObstacles({}, {{1.05, 1.05}}, 0.2);
  EXPECT_EQ(cm.obstacleCells(), 0) << "floor seen there clears it";
}

TEST(Costmap, WithoutMemoryObstaclesLeaveWithTheView) {
  GridMap m(20, 20, 0.1);
  CostmapParams p = handParams();
  p.obstacle_memory = false;
  p.obstacle_hits = 1;
  Costmap cm(m, p);
  cm.updateObstacles({{1.05, 1.05}}, {}, 0.0);
  EXPECT_EQ(cm.cost(10, 10), Costmap::kLethal);
  cm.updateObstacles({{0.35, 0.35}}, {}, 0.1);  // the view moved on
  EXPECT_EQ(cm.cost(10, 10), 0);
  EXPECT_EQ(cm.cost(3, 3), Costmap::kLethal);
}

TEST(Costmap, BadMapsAreRefusedByName) {
  GridMap m(3, 3, 0.1);
  m.cells.pop_back();
  try {
    Costmap cm(m, handParams());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("8 cells for a 3 x 3 grid"), std::string::npos) << e.what();
  }
  GridMap z(3, 3, 0.0);
  EXPECT_THROW(Costmap(z, handParams()), std::invalid_argument);
  EXPECT_THROW(Costmap(GridMap(), handParams()), std::invalid_argument);
}

TEST(Costmap, OccupancyExportForRviz) {
  GridMap m(11, 11, 0.1);
  m.at(5, 5) = 100;
  m.at(0, 10) = -1;
  Costmap cm(m, handParams());
  const auto occ = cm.toOccupancy();
  EXPECT_EQ(occ[5 * 11 + 5], 100);
  EXPECT_EQ(occ[5 * 11 + 6], 99);
  EXPECT_EQ(occ[10 * 11 + 0], -1);
  EXPECT_EQ(occ[0], 0);
}

}  // namespace
}  // namespace nav
}  // namespace sigma
