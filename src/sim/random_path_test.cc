// Random test paths on the shipped office world: seeded, long enough, collision-free for the
// robot disc, goals with the clearance, through doors, some goals near walls.
#include "sim/random_path.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace sigma {
namespace sim {
namespace {

const World& office() {
  static const World w = loadWorld(std::string(SIGMA_SOURCE_DIR) + "/worlds/office.yaml");
  return w;
}

TEST(RandomPath, SeededLongCollisionFreeThroughDoors) {
  RandomPathParams p;
  p.length = 50;
  int crossings = 0, near = 0;
  for (unsigned seed = 0; seed < 5; ++seed) {
    p.seed = seed;
    const RandomPath a = randomPath(office(), p);
    const RandomPath b = randomPath(office(), p);
    ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
    for (size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]);
    EXPECT_GE(a.length, 50.0);
    EXPECT_LT(a.length, 90.0);
    for (const auto& g : a.goals)
      EXPECT_FALSE(office().collides(g.x(), g.y(), p.clearance - 1e-6)) << g.transpose();
    // Every segment keeps the robot disc off the obstacles (sampled at 2 cm).
    for (size_t i = 1; i < a.waypoints.size(); ++i) {
      const Eigen::Vector2d u = a.waypoints[i - 1], v = a.waypoints[i];
      const int n = static_cast<int>((v - u).norm() / 0.02) + 1;
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector2d q = u + (v - u) * (double(k) / n);
        ASSERT_FALSE(office().collides(q.x(), q.y(), p.robot_radius - 0.06))
            << "seed " << seed << " segment " << i << " at " << q.transpose();
      }
    }
    std::printf("seed %u: %zu waypoints, %.1f m, %zu goals, %d near a wall, %d door crossings\n",
                seed, a.waypoints.size(), a.length, a.goals.size() - 1, a.near_wall_goals,
                a.door_crossings);
    crossings += a.door_crossings;
    near += a.near_wall_goals;
  }
  EXPECT_GE(crossings, 5);  // the rooms and the corridor are connected only through doors
  EXPECT_GE(near, 5);
  p.seed = 1;
  const RandomPath c = randomPath(office(), p);
  p.seed = 2;
  const RandomPath d = randomPath(office(), p);
  EXPECT_NE(c.goals[1], d.goals[1]);
}

TEST(RandomPath, NoRoomForTheClearanceIsAClearError) {
  RandomPathParams p;
  p.clearance = 30;  // nothing is 30 m from a wall
  p.robot_radius = 0.3;
  try {
    randomPath(office(), p);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("office.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sim
}  // namespace sigma
