// Docking at reception's home base (worlds/reception.yaml: (1.5, 6) facing the hall, the counter
// behind it) from seeded random starts 2-3.5 m away, driven kinematically with the synthetic
// view on the world's true grid and on the shipped sigma-SLAM grid (maps/reception).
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

}  // namespace
}  // namespace nav
}  // namespace sigma
