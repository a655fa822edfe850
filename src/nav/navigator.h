// The navigator's decision loop (ROS-free; the NavigatorNodelet feeds it and applies its
// commands): global plan on the costmap (replanned every `replan_period` and at once when the
// path ahead becomes blocked), path following by the thesis' POMDP or a pure-pursuit baseline
// (`follower`), the waypoint switch at `waypoint_radius`, a precise final approach to the goal
// pose (xy / yaw tolerances, like move_base's), and recoveries (clear the local layer and
// replan, rotate in place) before aborting with a reason: no path, blocked for N s, not
// localized, goal in an obstacle.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nav/costmap.h"
#include "nav/obstacle_view.h"
#include "nav/path_follow_pomdp.h"
#include "nav/planner.h"

namespace sigma {
namespace nav {

struct NavigatorParams {
  std::string planner = "astar";     // bfs | astar | ompl
  std::string follower = "pomdp";    // pomdp | pure_pursuit
  double max_vel = 0.3;              // [m/s] forward speed (thesis: 30 cm/s)
  double max_rot = 10 * M_PI / 180;  // [rad/s] rotation speed (thesis: 10 deg/s)
  double waypoint_radius = 1.0;      // [m] next waypoint: first path point farther than this
  double approach_distance = 1.0;    // [m] final approach (the POMDP's stop radius) below this
  double approach_vel = 0.15;        // [m/s] final approach speed
  double xy_goal_tolerance = 0.1;    // [m]
  double yaw_goal_tolerance = 5 * M_PI / 180;  // [rad]
  double replan_period = 15.0;       // [s] (thesis: 15 s); <= 0: never
  double blocked_time = 30.0;        // [s] without 0.1 m of progress along the path -> recovery
  // [s] a camera view older than this stops the robot (0: off; costmap_2d's expected_update_rate,
  // move_base's "sensor data is out of date"); stale for longer than blocked_time -> abort.
  double view_timeout = 0.5;
  int max_recoveries = 2;            // recoveries before aborting (reset after 1 m of progress)
  double recovery_rotate_time = 6.0; // [s] rotation in place during a recovery
  double localization_timeout = 2.0; // [s] without a pose -> abort "not localized"
  double obstacle_stop = 0.5;        // pure pursuit: stop when the centre window is this full
  double blocked_lookahead = 3.0;    // [m] of path checked for new obstacles
  // Costmap guard (both followers; our addition against the thesis' forgotten obstacles): a
  // forward command whose position `guard_time` s ahead lies within the inscribed radius of a
  // static or remembered obstacle becomes a rotation toward the waypoint. false: the thesis.
  bool costmap_guard = true;
  // POMDP follower: a waypoint farther than this off the heading (the observation's "behind",
  // which has no side) is turned to in place, toward its side, before the policy resumes.
  double behind_turn = M_PI / 2;     // [rad]; >= pi: never (the thesis)
  double guard_time = 0.7;           // [s]
  // When the guard refuses a forward step and the straight line to the waypoint is clear of
  // the inscribed zone, the robot turns onto that line (within guard_align) and drives it for
  // guard_drive_time before the follower resumes: the follower's coarse "ahead" (the POMDP's
  // +-20 deg band) and the guard's veto otherwise alternate on the spot (a person standing
  // beside the path in the office corridor: 90 s, then "blocked"). <= 0: the old turn only.
  double guard_drive_time = 2.0;     // [s]
  double guard_align = 5 * M_PI / 180;  // [rad]
  // Docking (goals beside an obstacle, e.g. a home base against a counter): a goal closer than
  // `dock_clearance` to an obstacle, or whose heading faces one within `dock_facing` (a serving
  // pose facing people), is reached through a pre-dock point `predock_distance` from
  // it, outside the inflation, in the direction with the most clearance whose straight
  // segment to the goal keeps the robot's disc clear; the follower drives toward the pre-dock
  // point until it is within `predock_tolerance` of it, or as close to the goal with a clear
  // straight line, and the final approach drives that segment. dock_clearance <= 0: never.
  double dock_clearance = 0.8;       // [m]
  double dock_facing = 1.5;          // [m] ... or facing an obstacle this close ahead (<= 0: not)
  double predock_distance = 1.2;     // [m]
  double predock_tolerance = 0.3;    // [m]
  // A docking goal beside a static obstacle (closer than dock_clearance to the map's: a home
  // base) ends within these, tighter than the goal tolerances: the judged dock is 10 cm and 5
  // deg (José, thesis §2.3), and the robot stops as soon as it is inside its own tolerance,
  // with localization error on top.
  double dock_xy_goal_tolerance = 0.05;             // [m]
  double dock_yaw_goal_tolerance = 2.5 * M_PI / 180;  // [rad]
  // Final approach (both kinds): a forward step that would bring the robot's disc closer than
  // this to an obstacle (static or local layer) is not taken; the robot waits (recoveries).
  double footprint_margin = 0.05;    // [m]
  // A final approach blocked that close to the goal for blocked_goal_wait ends there (turned to
  // the goal heading; "goal reached N cm short"); 0: never.
  double blocked_goal_tolerance = 0.3;  // [m]
  double blocked_goal_wait = 5.0;       // [s]
};

enum class NavStatus { kIdle, kActive, kSucceeded, kAborted };

struct NavCommand {
  double v = 0, w = 0;
  NavStatus status = NavStatus::kIdle;
  std::string text;  // abort reason or the current phase
};

class Navigator {
 public:
  // `pomdp` may be null when the follower is pure_pursuit.
  Navigator(const NavigatorParams& p, const PlannerParams& pp, std::shared_ptr<PathFollowPomdp> pomdp);

  void setParams(const NavigatorParams& p, const PlannerParams& pp);
  const NavigatorParams& params() const { return p_; }
  void setCostmap(std::shared_ptr<Costmap> cm) { cm_ = std::move(cm); }
  Costmap* costmap() { return cm_.get(); }

  // New goal (map frame): plans at once; the status tells if it was refused (with a reason).
  NavCommand setGoal(const Eigen::Vector3d& goal, double now, const Eigen::Vector3d* pose);
  void cancel();
  bool active() const { return status_ == NavStatus::kActive; }

  // One control step. `pose` null = no localization this tick. `view` = the latest floor-mask
  // window occupancy (null: none yet, treated as clear for the POMDP's o1..o3); `view_age` [s]
  // how old it is (< 0: unknown, not checked).
  NavCommand update(double now, const Eigen::Vector3d* pose, const WindowOccupancy* view,
                    double view_age = -1);

  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  // Docking goal: the pre-dock point (valid while docking() is true).
  bool docking() const { return dock_; }
  const Eigen::Vector2d& predock() const { return predock_; }
  int replans() const { return replans_; }
  // The waypoint the follower last steered to (debug output).
  const Eigen::Vector2d& waypoint() const { return last_wp_; }
  int recoveries() const { return recoveries_; }
  // Plans from `start` to `goal` without changing the active goal (make_plan).
  PlanResult makePlan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const;

 private:
  NavCommand abort(const std::string& why);
  bool replan(const Eigen::Vector2d& from, double now, std::string* why);
  bool planTo(const Eigen::Vector2d& from, std::string* why);  // to the goal or the pre-dock point
  bool pathBlocked(const Eigen::Vector2d& from) const;
  Eigen::Vector2d nextWaypoint(const Eigen::Vector2d& xy);
  bool lineClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  double remaining(const Eigen::Vector2d& xy) const;  // path length left from the robot
  NavCommand follow(const Eigen::Vector3d& pose, const WindowOccupancy* view, double now);
  NavCommand approach(const Eigen::Vector3d& pose, double now);
  // Vetoes a forward step into the inscribed zone: true if it replaced the command.
  bool guard(const Eigen::Vector3d& pose, double bearing, NavCommand* c) const;
  // The guard maneuver (turn onto the clear line to the waypoint, drive it); false when the
  // follower has the command.
  bool guardManeuver(const Eigen::Vector3d& pose, double now, NavCommand* c);
  // The farthest path point within 2.5 m whose straight segment from `from` never comes closer
  // to an obstacle than min(clearance at `from`, inscribed radius) (never deeper into the
  // inscribed zone); false if there is none.
  bool guardTarget(const Eigen::Vector2d& from, Eigen::Vector2d* target) const;
  // Clearance [m] of the robot centre at p (large off obstacles, 0 off the map).
  double clearanceAt(const Eigen::Vector2d& p) const;
  // The disc of robot_radius + footprint_margin stays clear along the segment.
  bool footprintClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // Picks the pre-dock point for goal_ (dock_, predock_); false if it is not a docking goal.
  bool choosePredock(const Eigen::Vector2d& from, std::string* why);
  // The goal lies within dock_clearance of the static map's obstacles (a home base).
  bool goalBesideStatic() const;

  NavigatorParams p_;
  PlannerParams pp_;
  std::unique_ptr<Planner> planner_;
  std::shared_ptr<PathFollowPomdp> pomdp_;
  std::shared_ptr<Costmap> cm_;
  int goal_cleared_ = 0;  // local-layer cells at the goal forgotten by the last setGoal

  NavStatus status_ = NavStatus::kIdle;
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2d> path_;
  size_t wp_ = 0;
  double last_plan_ = 0, last_pose_time_ = 0, progress_time_ = 0, best_dist_ = 1e9;
  double recovery_until_ = -1, recovery_left_ = 0, wait_since_ = -1, short_by_ = -1;
  enum class GuardPhase { kNone, kTurn, kDrive } guard_phase_ = GuardPhase::kNone;
  double guard_drive_until_ = -1;
  Eigen::Vector2d guard_target_ = Eigen::Vector2d::Zero();
  bool in_approach_ = false, reached_xy_ = false, dock_ = false, behind_turning_ = false;
  Eigen::Vector2d predock_ = Eigen::Vector2d::Zero(), last_wp_ = Eigen::Vector2d::Zero();
  int replans_ = 0, recoveries_ = 0, pomdp_action_ = kForward, progress_replans_ = -1;
};

}  // namespace nav
}  // namespace sigma
