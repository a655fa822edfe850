#include "sim/waypoint_driver.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/diff_drive.h"

namespace sigma {
namespace sim {

WaypointDriver::WaypointDriver(const std::vector<Eigen::Vector2d>& waypoints,
                               const WaypointDriverParams& p)
    : wp_(waypoints), p_(p) {}

bool WaypointDriver::command(const Eigen::Vector3d& pose, double* v, double* w) {
  *v = *w = 0;
  while (next_ < wp_.size()) {
    const Eigen::Vector2d d = wp_[next_] - pose.head<2>();
    const double dist = d.norm();
    if (dist < p_.position_tolerance) {
      ++next_;
      turning_ = true;
      continue;
    }
    const double e = wrapAngle(std::atan2(d.y(), d.x()) - pose.z());
    if (turning_) {
      if (std::abs(e) < p_.heading_tolerance) {
        turning_ = false;
      } else {
        const double rate = std::min(p_.turn_rate, std::max(0.02, 2.0 * std::abs(e)));
        *w = e > 0 ? rate : -rate;
        return true;
      }
    }
    if (std::abs(e) > 0.5) {  // far off course (e.g. overshoot): turn again
      turning_ = true;
      continue;
    }
    *v = std::min(p_.speed, std::max(0.03, 0.8 * dist)) * std::cos(e);
    *w = std::max(-p_.turn_rate, std::min(p_.turn_rate, 2.0 * e));
    return true;
  }
  return false;
}

void checkPathClear(const World& world, const std::vector<Eigen::Vector2d>& wp, double radius,
                    const std::string& path_file) {
  for (size_t i = 0; i < wp.size(); ++i) {
    const Eigen::Vector2d a = wp[i], b = i + 1 < wp.size() ? wp[i + 1] : wp[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.02)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      if (world.collides(p.x(), p.y(), radius)) {
        std::ostringstream s;
        s << path_file << ": waypoint " << i + 1 << " (" << a.x() << "," << a.y() << ")";
        if (i + 1 < wp.size()) s << " -> " << i + 2 << " (" << b.x() << "," << b.y() << ")";
        s << ": the robot (radius " << radius << " m) would hit an obstacle or leave the floor"
          << " of world '" << world.name << "' at (" << p.x() << "," << p.y() << ")";
        throw std::runtime_error(s.str());
      }
    }
  }
}

}  // namespace sim
}  // namespace sigma
