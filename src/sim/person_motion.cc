// The simulated people's scripted motion: ping-pong (or once) along a polyline, and the
// walker-yields rule (a walker waits rather than step into the robot).
#include <algorithm>
#include <cmath>

#include "sim/world.h"

namespace sigma {
namespace sim {

void Person::poseAt(double t, Eigen::Vector2d* xy, double* yaw_out) const {
  if (path.size() < 2 || speed <= 0) {
    *xy = path.empty() ? position : path[0];
    *yaw_out = yaw;
    return;
  }
  // Ping-pong along the polyline: total length L, position s in [0, 2L).
  double L = 0;
  for (size_t i = 1; i < path.size(); ++i) L += (path[i] - path[i - 1]).norm();
  if (L <= 1e-9) {
    *xy = path[0];
    *yaw_out = yaw;
    return;
  }
  const double walked = std::max(0.0, t - start_time - waited) * speed;
  double s = once ? std::min(walked, L) : std::fmod(walked, 2 * L);
  const bool back = s > L;
  if (back) s = 2 * L - s;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d d = path[i] - path[i - 1];
    const double len = d.norm();
    if (s <= len || i + 1 == path.size()) {
      const double f = len > 0 ? std::min(1.0, s / len) : 0;
      *xy = path[i - 1] + f * d;
      *yaw_out = std::atan2(back ? -d.y() : d.y(), back ? -d.x() : d.x());
      return;
    }
    s -= len;
  }
}

bool walkerYields(const Person& p, double t, double dt, const Eigen::Vector2d& robot,
                  double robot_radius, double safety) {
  Eigen::Vector2d a, b;
  double ya, yb;
  p.poseAt(t, &a, &ya);
  p.poseAt(t + dt, &b, &yb);
  if ((b - a).squaredNorm() < 1e-18) return false;
  const double db = (b - robot).norm();
  return db < robot_radius + Person::kRadius + safety && db < (a - robot).norm();
}

}  // namespace sim
}  // namespace sigma
