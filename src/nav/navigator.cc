#include "nav/navigator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sigma {
namespace nav {

namespace {
double wrap(double a) { return std::remainder(a, 2 * M_PI); }
constexpr double kAheadBand = 20 * M_PI / 180;  // the path POMDP's bearing bin val1
std::string fmt1(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", x);
  return b;
}
}  // namespace

Navigator::Navigator(const NavigatorParams& p, const PlannerParams& pp,
                     std::shared_ptr<PathFollowPomdp> pomdp)
    : pomdp_(std::move(pomdp)) {
  setParams(p, pp);
}

void Navigator::setParams(const NavigatorParams& p, const PlannerParams& pp) {
  if (p.follower != "pomdp" && p.follower != "pure_pursuit")
    throw std::invalid_argument("unknown follower '" + p.follower + "' (known: pomdp, pure_pursuit)");
  if (p.follower == "pomdp" && !pomdp_)
    throw std::invalid_argument("follower pomdp needs the path-following POMDP and its policy");
  planner_ = makePlanner(p.planner, pp);
  p_ = p;
  pp_ = pp;
}

PlanResult Navigator::makePlan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const {
  if (!cm_) {
    PlanResult r;
    r.error = "no map yet";
    return r;
  }
  return planner_->plan(*cm_, start, goal);
}

void Navigator::cancel() {
  status_ = NavStatus::kIdle;
  dock_ = false;
  path_.clear();
}

NavCommand Navigator::abort(const std::string& why) {
  status_ = NavStatus::kAborted;
  path_.clear();
  NavCommand c;
  c.status = status_;
  c.text = why;
  return c;
}

bool Navigator::replan(const Eigen::Vector2d& from, double now, std::string* why) {
  last_plan_ = now;
  // A docking goal whose final segment became blocked (a person on it): another pre-dock point.
  if (dock_ && !footprintClear(predock_, goal_.head<2>())) return choosePredock(from, why);
  // A goal that became a docking goal (people seen beside or in front of it since).
  if (!dock_ && !in_approach_ && choosePredock(from, why)) return true;
  return planTo(from, why);
}

bool Navigator::planTo(const Eigen::Vector2d& from, std::string* why) {
  PlanResult r = planner_->plan(*cm_, from, dock_ ? predock_ : Eigen::Vector2d(goal_.head<2>()));
  if (!r.ok) {
    *why = r.error;
    return false;
  }
  path_ = std::move(r.path);
  if (dock_) path_.push_back(goal_.head<2>());  // the final segment, driven by approach()
  wp_ = 0;
  ++replans_;
  return true;
}

NavCommand Navigator::setGoal(const Eigen::Vector3d& goal, double now, const Eigen::Vector3d* pose) {
  cancel();
  goal_ = goal;
  replans_ = recoveries_ = 0;
  in_approach_ = behind_turning_ = false;
  recovery_until_ = wait_since_ = short_by_ = -1;
  guard_phase_ = GuardPhase::kNone;
  goal_cleared_ = 0;
  best_dist_ = 1e9;
  progress_time_ = last_pose_time_ = now;
  if (pomdp_) pomdp_->reset();
  if (!cm_) return abort("no map: nothing received on the map topic yet");
  if (!pose) return abort("not localized: no pose of base_link in the map frame");
  std::string why;
  dock_ = false;
  last_plan_ = now;
  if (p_.dock_clearance > 0) {
    int gx, gy;
    const double need = cm_->params().robot_radius + p_.footprint_margin;
    if (cm_->cellOf(goal.head<2>(), &gx, &gy) &&
        cm_->staticObstacleDistance(gx, gy) - 0.5 * cm_->resolution() >= need &&
        clearanceAt(goal.head<2>()) < need)
      // Only the local layer blocks the goal (a person standing on the stop pose, a phantom):
      // forget it there, as move_base's clear-costmap recovery would; it is marked again
      // if it is still there when the robot sees the goal, and the approach waits for it.
      goal_cleared_ = cm_->clearObstaclesNear(goal.head<2>(), need + cm_->params().robot_radius);
    if (cm_->cellOf(goal.head<2>(), &gx, &gy) && cm_->cost(gx, gy) < Costmap::kLethal &&
        clearanceAt(goal.head<2>()) < need)
      return abort("goal in an obstacle (the robot's disc would come closer than " + fmt1(100 * need) +
                   " cm to one)");
  }
  if (!choosePredock(pose->head<2>(), &why) && !planTo(pose->head<2>(), &why)) return abort(why);
  status_ = NavStatus::kActive;
  NavCommand c;
  c.status = status_;
  c.text = dock_ ? "planned (docking through the pre-dock point)" : "planned";
  if (goal_cleared_)
    c.text += ", " + std::to_string(goal_cleared_) + " cells of obstacles not on the map at the goal forgotten";
  return c;
}

double Navigator::clearanceAt(const Eigen::Vector2d& p) const {
  int x, y;
  if (!cm_->cellOf(p, &x, &y)) return 0;
  // obstacleDistance is between cell centres; the obstacle cell reaches half a cell closer.
  return cm_->obstacleDistance(x, y) - 0.5 * cm_->resolution();
}

bool Navigator::footprintClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double need = cm_->params().robot_radius + p_.footprint_margin;
  const int n = std::max(1, static_cast<int>((b - a).norm() / (0.5 * cm_->resolution())));
  for (int k = 0; k <= n; ++k)
    if (clearanceAt(a + (b - a) * (double(k) / n)) < need) return false;
  return true;
}

bool Navigator::goalBesideStatic() const {
  int gx, gy;
  return cm_->cellOf(goal_.head<2>(), &gx, &gy) &&
         cm_->staticObstacleDistance(gx, gy) - 0.5 * cm_->resolution() < p_.dock_clearance;
}

bool Navigator::choosePredock(const Eigen::Vector2d& from, std::string* why) {
  if (!(p_.dock_clearance > 0)) return false;
  const Eigen::Vector2d g = goal_.head<2>();
  int gx, gy;
  if (!cm_->cellOf(g, &gx, &gy) || cm_->cost(gx, gy) >= Costmap::kLethal) return false;
  const double c0 = clearanceAt(g);
  if (c0 < cm_->params().robot_radius + p_.footprint_margin) return false;
  // Also a goal that faces an obstacle close ahead (a serving pose facing people): the robot
  // would have it in front of it all along its final metres, where the follower turns away.
  double facing = 1e9;
  const Eigen::Vector2d dir(std::cos(goal_.z()), std::sin(goal_.z()));
  for (double s = 0; s <= p_.dock_facing; s += 0.5 * cm_->resolution())
    if (clearanceAt(g + s * dir) < cm_->params().robot_radius + p_.footprint_margin) {
      facing = s;
      break;
    }
  if (c0 >= p_.dock_clearance && facing > p_.dock_facing) return false;
  // Candidates on a circle around the goal: clear of the inflation's inscribed zone, the
  // straight segment to the goal clear of the disc; most clearance first (up to the inflation
  // radius), then the closest to the goal's heading axis.
  struct Cand {
    double score;
    Eigen::Vector2d p;
  };
  std::vector<Cand> cands;
  const int n = 32;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    const Eigen::Vector2d q = g + p_.predock_distance * Eigen::Vector2d(std::cos(a), std::sin(a));
    int qx, qy;
    if (!cm_->cellOf(q, &qx, &qy) || !cm_->traversable(qx, qy) || !footprintClear(q, g)) continue;
    // Off the goal's heading axis (a dock is entered straight, along its axis).
    const double off = std::min(std::abs(wrap(a - goal_.z())), std::abs(wrap(a - goal_.z() - M_PI)));
    cands.push_back({std::min(clearanceAt(q), cm_->params().inflation_radius) - 0.5 * off / M_PI, q});
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) { return x.score > y.score; });
  for (size_t i = 0; i < cands.size() && i < 6; ++i) {
    dock_ = true;
    predock_ = cands[i].p;
    if (planTo(from, why)) return true;
  }
  dock_ = false;
  return false;
}

bool Navigator::pathBlocked(const Eigen::Vector2d& from) const {
  if (dock_ && !footprintClear(predock_, goal_.head<2>())) return true;
  double along = 0;
  for (size_t i = std::max<size_t>(wp_, 1); i < path_.size(); ++i) {
    along += (path_[i] - path_[i - 1]).norm();
    if (along > p_.blocked_lookahead) break;
    if ((path_[i] - from).norm() < 0.4 || i + 1 == path_.size()) continue;  // the robot's own cell, the goal
    int x, y;
    if (cm_->cellOf(path_[i], &x, &y) && !cm_->traversable(x, y)) return true;
  }
  return false;
}

Eigen::Vector2d Navigator::nextWaypoint(const Eigen::Vector2d& xy) {
  // Closest path point in a window ahead of the current one, then the first point beyond
  // the waypoint radius (the thesis switches waypoints within 1 m).
  size_t best = wp_;
  double bd = 1e18;
  for (size_t i = wp_; i < std::min(path_.size(), wp_ + 60); ++i) {
    const double d = (path_[i] - xy).squaredNorm();
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  wp_ = best;
  size_t target = path_.size() - 1;
  for (size_t i = best; i < path_.size(); ++i)
    if ((path_[i] - xy).norm() > p_.waypoint_radius) {
      target = i;
      break;
    }
  // Do not cut corners: back off to the farthest path point in line of sight (the straight
  // segment stays out of the inscribed radius), as the robot drives straight at it.
  while (target > best + 1 && !lineClear(xy, path_[target])) --target;
  return path_[target];
}

double Navigator::remaining(const Eigen::Vector2d& xy) const {
  if (path_.empty()) return (goal_.head<2>() - xy).norm();
  const size_t i = std::min(wp_, path_.size() - 1);
  double l = (path_[i] - xy).norm();
  for (size_t k = i + 1; k < path_.size(); ++k) l += (path_[k] - path_[k - 1]).norm();
  return l;
}

bool Navigator::lineClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double step = 0.5 * cm_->resolution();
  const int n = std::max(1, static_cast<int>((b - a).norm() / step));
  bool leaving = true;  // the robot may start inside the inscribed zone (it brushed a wall)
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector2d q = a + (b - a) * (double(k) / n);
    int x, y;
    if (!cm_->cellOf(q, &x, &y)) return false;
    const bool ok = cm_->traversable(x, y);
    if (ok) leaving = false;
    else if (!leaving) return false;
  }
  return true;
}

bool Navigator::guard(const Eigen::Vector3d& pose, double bearing, NavCommand* c) const {
  if (!p_.costmap_guard || c->v <= 0) return false;
  const double yaw = pose.z() + c->w * p_.guard_time;
  const Eigen::Vector2d ahead =
      pose.head<2>() + c->v * p_.guard_time * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  int x, y, x0, y0;
  if (!cm_->cellOf(ahead, &x, &y) || !cm_->cellOf(pose.head<2>(), &x0, &y0)) return false;
  // Moving deeper into the inscribed zone (or into it) is refused; moving out or along its
  // edge (the same distance: one cell of 0.15 m holds the robot's 0.7 s step) is allowed.
  if (cm_->traversable(x, y) || cm_->obstacleDistance(x, y) >= cm_->obstacleDistance(x0, y0)) return false;
  // Turn toward the side with more room 0.4 m ahead.
  auto room = [&](double da) {
    const Eigen::Vector2d q =
        pose.head<2>() + 0.4 * Eigen::Vector2d(std::cos(pose.z() + da), std::sin(pose.z() + da));
    int qx, qy;
    return cm_->cellOf(q, &qx, &qy) ? cm_->obstacleDistance(qx, qy) : 0.0;
  };
  const double l = room(0.6), r = room(-0.6);
  c->v = 0;
  c->w = (l > r || (l == r && bearing >= 0)) ? p_.max_rot : -p_.max_rot;
  c->text += " (costmap guard)";
  return true;
}

bool Navigator::guardTarget(const Eigen::Vector2d& from, Eigen::Vector2d* target) const {
  const double inscribed = cm_->params().robot_radius + cm_->params().clearance;
  const double floor_d = std::min(clearanceAt(from), inscribed);
  auto notDeeper = [&](const Eigen::Vector2d& b) {
    const int n = std::max(1, static_cast<int>((b - from).norm() / (0.5 * cm_->resolution())));
    for (int k = 1; k <= n; ++k)
      if (clearanceAt(from + (b - from) * (double(k) / n)) < floor_d - 1e-9) return false;
    return true;
  };
  bool found = false;
  for (size_t i = wp_; i < path_.size() && (path_[i] - from).norm() < 2.5; ++i)
    if ((path_[i] - from).norm() > 0.3 && notDeeper(path_[i])) {
      *target = path_[i];
      found = true;
    }
  return found;
}

bool Navigator::guardManeuver(const Eigen::Vector3d& pose, double now, NavCommand* c) {
  if (guard_phase_ == GuardPhase::kNone) return false;
  const Eigen::Vector2d xy = pose.head<2>();
  const bool done = guard_phase_ == GuardPhase::kDrive &&
                    (now > guard_drive_until_ || (guard_target_ - xy).norm() < 0.15);
  if (done || !guardTarget(xy, &guard_target_)) {
    guard_phase_ = GuardPhase::kNone;
    if (pomdp_) pomdp_->reset();  // the belief restarts from the new view
    return false;
  }
  const double bearing = wrap(std::atan2(guard_target_.y() - xy.y(), guard_target_.x() - xy.x()) - pose.z());
  if (guard_phase_ == GuardPhase::kTurn && std::abs(bearing) <= p_.guard_align) {
    guard_phase_ = GuardPhase::kDrive;
    guard_drive_until_ = now + p_.guard_drive_time;
  }
  if (guard_phase_ == GuardPhase::kTurn) {
    c->v = 0;
    c->w = std::copysign(std::min(p_.max_rot, std::max(0.05, std::abs(bearing))), bearing);
    c->text = "costmap guard: turn to a path point the robot can reach without going deeper into the inscribed zone";
    return true;
  }
  c->v = p_.max_vel;
  c->w = std::clamp(1.5 * bearing, -p_.max_rot, p_.max_rot);
  c->text = "costmap guard: drive to that path point";
  // The segment was checked (guardTarget, every cycle from the current position); the cell
  // test of guard() 0.7 s ahead would veto a step along the zone's edge one cell off.
  if (std::abs(bearing) > 2 * p_.guard_align) {
    guard_phase_ = GuardPhase::kTurn;  // drifted off the line
    c->v = 0;
  }
  return true;
}

NavCommand Navigator::follow(const Eigen::Vector3d& pose, const WindowOccupancy* view, double now) {
  NavCommand c;
  c.status = NavStatus::kActive;
  const Eigen::Vector2d xy = pose.head<2>();
  const Eigen::Vector2d wp = nextWaypoint(xy);
  last_wp_ = wp;
  const double bearing = wrap(std::atan2(wp.y() - xy.y(), wp.x() - xy.x()) - pose.z());
  const WindowOccupancy clear;
  const WindowOccupancy& w = view ? *view : clear;
  if (guardManeuver(pose, now, &c)) return c;
  // A vetoed forward step starts the guard maneuver toward a path point reachable without going
  // deeper into the inscribed zone.
  auto guarded = [&](NavCommand* cmd) {
    if (!guard(pose, bearing, cmd) || !(p_.guard_drive_time > 0) || !guardTarget(xy, &guard_target_)) return;
    guard_phase_ = GuardPhase::kTurn;
    guardManeuver(pose, now, cmd);
  };
  if (p_.follower == "pomdp") {
    // The POMDP's bearing observation "behind" (beyond +-90 deg) does not say which side the
    // waypoint is on: its belief is symmetric and the policy dithers left / right. Such a
    // waypoint is turned to in place first (toward its side); the belief restarts after.
    // The turn goes on until the waypoint is within the observation's "ahead" band (val1,
    // +-20 deg): stopping at behind_turn left a waypoint at +-90 deg with a door jamb in a
    // side window, the policy turned away from the jamb, the waypoint fell "behind" again and
    // the robot dithered in the doorway for ever (office goal 18).
    if (std::abs(bearing) > p_.behind_turn || (behind_turning_ && std::abs(bearing) > kAheadBand)) {
      behind_turning_ = true;
      c.w = bearing > 0 ? p_.max_rot : -p_.max_rot;
      c.text = "pomdp: waypoint behind, rotate toward it";
      pomdp_->reset();
      return c;
    }
    behind_turning_ = false;
    const int z = pathObservation(occupancyBin(w.left), occupancyBin(w.right), occupancyBin(w.centre),
                                  bearingBin(bearing));
    pomdp_action_ = pomdp_->step(z);
    c.text = std::string("pomdp ") + pathActionName(pomdp_action_);
    if (pomdp_action_ == kForward) c.v = p_.max_vel;
    else c.w = pomdp_action_ == kRotateLeft ? p_.max_rot : -p_.max_rot;
    guarded(&c);
    return c;
  }
  // Pure pursuit with the same obstacle stop (the centre window).
  if (w.centre > p_.obstacle_stop) {
    c.w = w.left < w.right ? p_.max_rot : -p_.max_rot;
    c.text = "pure_pursuit obstacle stop";
    return c;
  }
  if (std::abs(bearing) > M_PI / 4) {
    c.w = bearing > 0 ? p_.max_rot : -p_.max_rot;
    c.text = "pure_pursuit rotate";
    return c;
  }
  const double L = std::max(0.3, (wp - xy).norm());
  const double curvature = 2 * std::sin(bearing) / L;
  c.v = p_.max_vel;
  if (std::abs(curvature * c.v) > p_.max_rot) c.v = p_.max_rot / std::abs(curvature);
  c.w = curvature * c.v;
  c.text = "pure_pursuit";
  guarded(&c);
  return c;
}

NavCommand Navigator::approach(const Eigen::Vector3d& pose, double now) {
  NavCommand c;
  c.status = NavStatus::kActive;
  const Eigen::Vector2d dxy = goal_.head<2>() - pose.head<2>();
  const double d = dxy.norm();
  const bool static_dock = dock_ && goalBesideStatic();
  const double xy_tol = static_dock ? p_.dock_xy_goal_tolerance : p_.xy_goal_tolerance;
  const double yaw_tol = static_dock ? p_.dock_yaw_goal_tolerance : p_.yaw_goal_tolerance;
  if (short_by_ <= 0 && d > xy_tol * (reached_xy_ ? 2.0 : 1.0)) {
    reached_xy_ = false;
    const double bearing = wrap(std::atan2(dxy.y(), dxy.x()) - pose.z());
    if (std::abs(bearing) > 0.3) {
      c.w = std::copysign(p_.max_rot, bearing);
      c.text = "approach: turn to the goal";
      return c;
    }
    c.v = std::min(p_.approach_vel, std::max(0.03, 0.5 * d));
    c.w = std::clamp(1.5 * bearing, -p_.max_rot, p_.max_rot);
    c.text = dock_ ? "approach (dock)" : "approach";
    // Footprint check on the costmap (static + local layer): no step that brings the disc
    // closer than footprint_margin to an obstacle; turning in place is always allowed.
    const Eigen::Vector2d xy = pose.head<2>();
    const double step = std::min(d, 0.2);
    const Eigen::Vector2d ahead = xy + step * Eigen::Vector2d(std::cos(pose.z()), std::sin(pose.z()));
    const double need = cm_->params().robot_radius + p_.footprint_margin;
    const double here = clearanceAt(xy), there = clearanceAt(ahead);
    if (!(there < need && there < here)) {
      wait_since_ = -1;
      return c;
    }
    c.v = c.w = 0;
    c.text = "approach: waiting (an obstacle in the footprint: clearance " + fmt1(100 * there) +
             " cm ahead, " + fmt1(100 * here) + " cm here)";
    if (wait_since_ < 0) wait_since_ = now;
    // Within blocked_goal_tolerance of a goal something now stands at (a person stepped beside
    // the serving pose): after blocked_goal_wait the position is accepted, the robot turns to
    // the goal heading and the goal ends there (the text says so).
    // Not for a goal beside a static obstacle (a dock: precise, and what blocks it is most
    // likely the local layer's stereo phantoms, which the recoveries clear).
    if (goalBesideStatic() || !(d <= p_.blocked_goal_tolerance && now - wait_since_ >= p_.blocked_goal_wait)) return c;
    short_by_ = d;
  }
  reached_xy_ = true;
  const double err = wrap(goal_.z() - pose.z());
  if (std::abs(err) < yaw_tol) {
    status_ = NavStatus::kSucceeded;
    path_.clear();
    c.status = status_;
    c.text = short_by_ > 0 ? "goal reached " + fmt1(100 * short_by_) +
                                 " cm short (an obstacle at the goal)"
                           : "goal reached";
    return c;
  }
  c.w = std::copysign(std::min(p_.max_rot, std::max(0.05, std::abs(err))), err);
  c.text = "approach: turn to the goal yaw";
  return c;
}

NavCommand Navigator::update(double now, const Eigen::Vector3d* pose, const WindowOccupancy* view,
                             double view_age) {
  NavCommand c;
  c.status = status_;
  if (status_ != NavStatus::kActive) return c;
  if (!pose) {
    if (now - last_pose_time_ > p_.localization_timeout)
      return abort("not localized: no pose of base_link in the map frame for " +
                   fmt1(now - last_pose_time_) + " s");
    c.text = "waiting for localization";
    return c;
  }
  last_pose_time_ = now;
  // A stale view (a stalled camera, or views dropped because their pose came too late): the
  // robot would drive on what it saw a while ago. Stop and wait; that is not being blocked.
  if (p_.view_timeout > 0 && view_age > p_.view_timeout) {
    if (view_age > p_.blocked_time) return abort("no camera view for " + fmt1(view_age) + " s");
    progress_time_ = now;
    c.text = "waiting for a camera view (the last is " + fmt1(view_age) + " s old)";
    return c;
  }
  const Eigen::Vector2d xy = pose->head<2>();
  const double d = (goal_.head<2>() - xy).norm();
  // Progress = path length left (a detour through a door is progress, the straight-line
  // distance to the goal is not); a replan restarts the measure.
  if (!path_.empty()) nextWaypoint(xy);
  const double left = in_approach_ ? d : remaining(xy);
  if (replans_ != progress_replans_) {
    progress_replans_ = replans_;
    best_dist_ = left;
  }
  if (left < best_dist_ - 0.1) {
    best_dist_ = left;
    progress_time_ = now;
    // A recovery that got the robot going again (1 m of progress since) is forgotten, as
    // move_base's recovery index is reset once control succeeds.
    if (recoveries_ > 0 && best_dist_ < recovery_left_ - 1.0) recoveries_ = 0;
  }
  if (now - progress_time_ > p_.blocked_time && !(in_approach_ && reached_xy_)) {
    if (recoveries_ >= p_.max_recoveries)
      return abort("blocked for " + fmt1(now - progress_time_ + p_.blocked_time * recoveries_) +
                   " s (no progress after " + std::to_string(recoveries_) + " recoveries)");
    ++recoveries_;
    cm_->clearObstacles();
    std::string why;
    replan(xy, now, &why);
    recovery_until_ = now + p_.recovery_rotate_time;
    progress_time_ = now;
    best_dist_ = in_approach_ ? d : remaining(xy);
    recovery_left_ = best_dist_;
    progress_replans_ = replans_;
  }
  if (now < recovery_until_) {
    c.w = p_.max_rot;
    c.text = "recovery: rotate in place";
    return c;
  }
  if (dock_) {
    // Docking: the final segment starts at the pre-dock point, or anywhere as close once the
    // straight line to the goal is clear for the disc.
    if ((xy - predock_).norm() < p_.predock_tolerance ||
        (d < p_.predock_distance + p_.predock_tolerance && footprintClear(xy, goal_.head<2>())))
      in_approach_ = true;
    else if (d > p_.predock_distance + 0.5)
      in_approach_ = false;
  } else if (d < p_.approach_distance) {
    in_approach_ = true;
  } else if (d > 1.5 * p_.approach_distance) {
    in_approach_ = false;
  }
  if (in_approach_) return approach(*pose, now);
  const bool periodic = p_.replan_period > 0 && now - last_plan_ > p_.replan_period;
  if (periodic || (now - last_plan_ > 1.0 && pathBlocked(xy))) {
    std::string why;
    if (!replan(xy, now, &why)) {
      // Recovery: forget the local obstacles and try once more before giving up.
      cm_->clearObstacles();
      ++recoveries_;
      if (!replan(xy, now, &why)) return abort(why);
    }
  }
  return follow(*pose, view, now);
}

}  // namespace nav
}  // namespace sigma
