// The navigator in the simulator worlds' scenarios, driven kinematically with the synthetic view:
// docking at reception's home base (worlds/reception.yaml: (1.5, 6) facing the hall, the counter
// behind it) from seeded random starts 2-3.5 m away, on the world's true grid and on the shipped
// sigma-SLAM grid (maps/reception); a person standing beside the office corridor's path.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "nav/drive_test_util.h"

namespace sigma {
namespace nav {
namespace {
using namespace testutil;

struct Grid {
  const char* name;
  const char* pgm;
  Eigen::Vector2d origin;
};
const Grid kGrids[] = {{"true grid", "/worlds/reception_grid.pgm", {-0.1, -0.1}},
                       {"sigma-SLAM grid", "/maps/reception/grid.pgm", {-0.3, -0.45}}};

// The shipped sigma-SLAM office grid with a person (a disc of marks, radius r) in the local layer.
std::shared_ptr<Costmap> officeWithPerson(const Eigen::Vector2d& person, double r) {
  auto cm = pgmCostmap(std::string(SIGMA_SOURCE_DIR) + "/maps/office/grid.pgm", 0.15, {-0.6, -0.45});
  CostmapParams cp = cm->params();
  cp.obstacle_decay = 0;
  cm->setParams(cp);
  std::vector<Eigen::Vector2d> pts;
  for (double a = -M_PI; a < M_PI; a += 0.1) pts.push_back(person + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  cm->updateObstacles(pts, {}, 0.0);
  cm->updateObstacles(pts, {}, 0.1);
  return cm;
}

// Starts as nav_eval's dock_goals: free cells >= 0.6 m from obstacles, 2-3.5 m from the base,
// random heading.
std::vector<Eigen::Vector3d> starts(const Costmap& cm, const Eigen::Vector2d& base, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(base.x() - 3.5, base.x() + 3.5), uy(base.y() - 3.5, base.y() + 3.5),
      ua(-M_PI, M_PI);
  std::vector<Eigen::Vector3d> out;
  while (int(out.size()) < n) {
    const Eigen::Vector2d q(ux(rng), uy(rng));
    const double r = (q - base).norm();
    int x, y;
    if (r < 2.0 || r > 3.5 || !cm.cellOf(q, &x, &y) || cm.obstacleDistance(x, y) < 0.6 ||
        cm.cost(x, y) == Costmap::kUnknown)
      continue;
    out.emplace_back(q.x(), q.y(), ua(rng));
  }
  return out;
}

TEST(Docking, ReceptionHomeBaseFromRandomStarts) {
  const Eigen::Vector3d base(1.5, 6.0, 0.0);
  for (const Grid& g : kGrids)
    for (const char* follower : {"pomdp", "pure_pursuit"}) {
      NavigatorParams p;
      p.follower = follower;
      const auto cm0 = pgmCostmap(std::string(SIGMA_SOURCE_DIR) + g.pgm, 0.15, g.origin);
      int ok = 0;
      const auto st = starts(*cm0, base.head<2>(), 20, 7);
      for (size_t k = 0; k < st.size(); ++k) {
        Navigator nav(p, PlannerParams(), pomdp());
        nav.setCostmap(pgmCostmap(std::string(SIGMA_SOURCE_DIR) + g.pgm, 0.15, g.origin));
        const DriveResult r = drive(nav, st[k], base, 300);
        const double e = (r.pose.head<2>() - base.head<2>()).norm();
        const double ey = std::abs(std::remainder(r.pose.z() - base.z(), 2 * M_PI)) * 180 / M_PI;
        const bool good = r.status == NavStatus::kSucceeded && e <= p.dock_xy_goal_tolerance + 1e-9 &&
                          ey * M_PI / 180 <= p.dock_yaw_goal_tolerance;
        ok += good;
        EXPECT_TRUE(good) << g.name << " " << follower << " start " << st[k].transpose() << ": " << r.text
                          << " at " << r.pose.transpose() << " error " << e << " m " << ey << " deg";
        std::printf("[ %s %s ] start (%.2f, %.2f, %.0f): %.1f s, %.3f m, %.1f deg, min clearance %.2f, %s\n",
                    g.name, follower, st[k].x(), st[k].y(), st[k].z() * 180 / M_PI, r.time, e, ey,
                    r.min_clearance, r.text.c_str());
      }
      std::printf("[ %s %s ] %d / %zu docked\n", g.name, follower, ok, st.size());
    }
}

// The office corridor's walker (worlds/office.yaml: x = 17.85, 0.6 m/s) stops for the robot
// (the simulator's walkers_yield): the robot meets him standing beside its path. Kinematic
// drive on the office's true grid with him in the local layer (as the stereo marks him):
// north-to-south and south-to-north legs past him at seeded random places along the corridor.
TEST(Corridor, PassesAStandingPersonBesideThePath) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uy(5.5, 14.5), ux(17.6, 17.9);
  for (const char* follower : {"pomdp", "pure_pursuit"})
    for (int k = 0; k < 6; ++k) {
      NavigatorParams p;
      p.follower = follower;
      Navigator nav(p, PlannerParams(), pomdp());
      const Eigen::Vector2d person(ux(rng), uy(rng));
      nav.setCostmap(officeWithPerson(person, 0.3));
      const bool south = k % 2 == 0;
      const Eigen::Vector3d from(17.2, south ? 17.5 : 2.5, south ? -M_PI / 2 : M_PI / 2);
      const Eigen::Vector3d to(17.2, south ? 2.5 : 17.5, south ? -M_PI / 2 : M_PI / 2);
      const DriveResult r = drive(nav, from, to, 300);
      EXPECT_EQ(r.status, NavStatus::kSucceeded) << follower << " person at " << person.transpose() << ": "
                                                 << r.text << " at " << r.pose.transpose();
      std::printf("[ %s ] person (%.2f, %.2f), %s: %.1f s, %s at (%.2f, %.2f)\n", follower, person.x(), person.y(),
                  south ? "south" : "north", r.time, r.text.c_str(), r.pose.x(), r.pose.y());
    }
}

// The corridor encounter of the closed loop (out/nav_corridor_debug.log): the robot at
// (17.51, 14.24) heading -115 deg, the walker stopped for it 0.6 m ahead-left at (17.85, 13.7);
// the POMDP's "ahead" band (+-20 deg) said forward, the costmap guard refused the step into the
// walker's inscribed zone and turned, the POMDP turned back: 90 s on the spot, then "blocked".
TEST(Corridor, GuardedStepBesideAStandingPersonIsNotADeadlock) {
  for (const char* follower : {"pomdp", "pure_pursuit"})
    for (const double py : {13.6, 13.7, 13.8}) {
      NavigatorParams p;
      p.follower = follower;
      Navigator nav(p, PlannerParams(), pomdp());
      const auto cm = officeWithPerson({17.85, py}, 0.25);
      nav.setCostmap(cm);
      int sx, sy;
      ASSERT_TRUE(cm->cellOf({17.51, 14.24}, &sx, &sy));
      const double start_clearance = cm->obstacleDistance(sx, sy);
      const DriveResult r = drive(nav, {17.51, 14.24, -115 * M_PI / 180}, {17.2, 9.0, -M_PI / 2}, 120);
      EXPECT_EQ(r.status, NavStatus::kSucceeded) << follower << " person y " << py << ": " << r.text << " at "
                                                 << r.pose.transpose();
      EXPECT_LT(r.time, 45.0) << follower << " person y " << py << ": on the spot too long";
      // Never deeper into the person's inscribed zone than it started (one cell of slack).
      EXPECT_GE(r.min_clearance, start_clearance - 0.151) << follower << " person y " << py;
      std::printf("[ %s ] person (17.85, %.2f): %.1f s, %s at (%.2f, %.2f), clearance start %.2f min %.2f\n", follower,
                  py, r.time, r.text.c_str(), r.pose.x(), r.pose.y(), start_clearance, r.min_clearance);
    }
}

}  // namespace
}  // namespace nav
}  // namespace sigma
