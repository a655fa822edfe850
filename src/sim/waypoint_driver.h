// Drives through a list of waypoints the way the thesis' robot was driven for its mapping
// runs: turn in place toward the next waypoint, then drive to it (with a small heading
// correction), stop, repeat. Pure controller on the true pose, ROS-free.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/world.h"

namespace sigma {
namespace sim {

struct WaypointDriverParams {
  double speed = 0.3;                   // cruise speed [m/s]
  double turn_rate = 20 * M_PI / 180;   // turn-in-place rate [rad/s]
  double heading_tolerance = 0.004;     // end of a turn [rad]
  double position_tolerance = 0.03;     // waypoint reached [m]
};

class WaypointDriver {
 public:
  WaypointDriver(const std::vector<Eigen::Vector2d>& waypoints, const WaypointDriverParams& p);
  // Velocity command (v, w) for the current true pose (x, y, yaw); advances through the
  // waypoints. Returns false (and zero command) when the last waypoint has been reached.
  bool command(const Eigen::Vector3d& pose, double* v, double* w);
  size_t target() const { return next_; }  // index of the waypoint being approached
  bool turning() const { return turning_; }

 private:
  std::vector<Eigen::Vector2d> wp_;
  WaypointDriverParams p_;
  size_t next_ = 1;
  bool turning_ = true;
};

// Throws std::runtime_error("<path_file>: ...") if a straight segment between consecutive
// waypoints brings a disc of `radius` into an obstacle or off the floor of `world`.
void checkPathClear(const World& world, const std::vector<Eigen::Vector2d>& waypoints,
                    double radius, const std::string& path_file);

}  // namespace sim
}  // namespace sigma
