// The simulated people's scripted motion: ping-pong (or once) along a polyline, walks given
// at run time (out, wait, back home), and the walker-yields rule (a walker waits rather than
// step into the robot).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/world.h"

namespace sigma {
namespace sim {

namespace {

double polylineLength(const std::vector<Eigen::Vector2d>& pts) {
  double L = 0;
  for (size_t i = 1; i < pts.size(); ++i) L += (pts[i] - pts[i - 1]).norm();
  return L;
}

// Point at arc length s along pts (>= 2 points, no zero-length segments) and the heading of
// its segment.
void alongPolyline(const std::vector<Eigen::Vector2d>& pts, double s, Eigen::Vector2d* xy,
                   double* yaw) {
  for (size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector2d d = pts[i] - pts[i - 1];
    const double len = d.norm();
    if (s <= len || i + 1 == pts.size()) {
      *xy = pts[i - 1] + std::min(1.0, std::max(0.0, s / len)) * d;
      *yaw = std::atan2(d.y(), d.x());
      return;
    }
    s -= len;
  }
}

// Appends p unless it repeats the last point.
void pushDistinct(std::vector<Eigen::Vector2d>* pts, const Eigen::Vector2d& p) {
  if (pts->empty() || (pts->back() - p).norm() > 1e-6) pts->push_back(p);
}

}  // namespace

std::string Person::walkRefusal(const std::vector<Eigen::Vector2d>& points, double spd) const {
  if (!path.empty()) return "a scripted walker (it has a path): only standing people can be sent on a walk";
  if (points.empty()) return "empty path: give at least one point to walk to";
  if (!(spd > 0) || !std::isfinite(spd)) return "speed must be > 0 m/s, got " + std::to_string(spd);
  return "";
}

void Person::startWalk(double t, const std::vector<Eigen::Vector2d>& points, double spd,
                       double wait) {
  const std::string why = walkRefusal(points, spd);
  if (!why.empty()) throw std::invalid_argument(why);
  Eigen::Vector2d cur;
  double cur_yaw;
  poseAt(t, &cur, &cur_yaw);
  Walk w;
  w.start = t;
  w.speed = spd;
  w.wait = std::isfinite(wait) ? wait : 0;
  w.yaw0 = cur_yaw;
  pushDistinct(&w.out, cur);
  for (const Eigen::Vector2d& p : points) pushDistinct(&w.out, p);
  for (auto it = w.out.rbegin(); it != w.out.rend(); ++it) pushDistinct(&w.back, *it);
  pushDistinct(&w.back, position);
  walk = w;
  waited = 0;
}

bool Person::walking(double t) const {
  if (walk.out.empty()) return false;
  if (walk.wait <= 0) return true;
  const double tau = t - walk.start - waited;
  return tau * walk.speed <
         polylineLength(walk.out) + walk.wait * walk.speed + polylineLength(walk.back);
}

void Person::poseAt(double t, Eigen::Vector2d* xy, double* yaw_out) const {
  if (!walk.out.empty()) {
    const double tau = std::max(0.0, t - walk.start - waited);
    const double Lo = polylineLength(walk.out), Lb = polylineLength(walk.back);
    // Heading while standing at the end: that of the last step out (or the original one).
    double end_yaw = walk.yaw0;
    if (walk.out.size() >= 2) alongPolyline(walk.out, Lo, xy, &end_yaw);
    const double t_out = Lo / walk.speed;
    if (tau < t_out) {
      alongPolyline(walk.out, tau * walk.speed, xy, yaw_out);
    } else if (walk.wait <= 0 || tau < t_out + walk.wait) {
      *xy = walk.out.back();
      *yaw_out = end_yaw;
    } else if ((tau - t_out - walk.wait) * walk.speed < Lb && walk.back.size() >= 2) {
      alongPolyline(walk.back, (tau - t_out - walk.wait) * walk.speed, xy, yaw_out);
    } else {
      *xy = position;
      *yaw_out = yaw;
    }
    return;
  }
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
