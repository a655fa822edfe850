// Test helpers shared by the navigator's gtests: a kinematic drive loop (unicycle, 5 Hz) with a
// synthetic floor view computed from the costmap, and the shipped path-following POMDP.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "nav/navigator.h"
#include "pomdp/pomdp_reader.h"

namespace sigma {
namespace nav {
namespace testutil {

// What the floor detector would see: share of obstacle cells in three sectors ahead.
inline WindowOccupancy synthView(const Costmap& cm, const Eigen::Vector3d& q) {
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

inline DriveResult drive(Navigator& nav, Eigen::Vector3d q, const Eigen::Vector3d& goal, double t_max) {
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

inline std::shared_ptr<PathFollowPomdp> pomdp() {
  pomdp::Model m = pomdp::parsePomdp(pathFollowPomdp(PathFollowNoise()), "path_follow");
  const auto v = pomdp::ValueFunction::read(std::string(SIGMA_SOURCE_DIR) + "/models/path_follow.alpha", 32, 3);
  return std::make_shared<PathFollowPomdp>(m, v);
}

// A map_server trinary PGM with the navigator's default costmap (robot 0.25 m + clearance
// 0.1 m, inflation 1 m).
inline std::shared_ptr<Costmap> pgmCostmap(const std::string& path, double resolution,
                                           const Eigen::Vector2d& origin) {
  return std::make_shared<Costmap>(GridMap::fromTrinaryPgm(path, resolution, origin), CostmapParams());
}

}  // namespace testutil
}  // namespace nav
}  // namespace sigma
