// Seeded random test paths (issue #10): random goals between free cells with `clearance` to
// every obstacle, each reached by A* on the world's true free space (8-connected grid, cells
// where a disc of robot_radius fits, with a cost for passing closer than `clearance`), so the
// paths go through doors and along corridors; a share of the goals is chosen close to a wall
// (clearance .. near_wall), where the waypoint driver then turns in place facing it. The A*
// cell chains are shortened by line-of-sight (free for the robot disc) into waypoints.
// ROS-free; the same world, parameters and seed give the same path.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/world.h"

namespace sigma {
namespace sim {

struct RandomPathParams {
  double length = 50.0;       // [m] stop after the first goal beyond this path length
  double clearance = 0.6;     // [m] goals: at least this far from every obstacle
  double robot_radius = 0.3;  // [m] path cells: the robot disc fits (doors 1.2 m: 0.3 m each side)
  double near_wall = 0.9;     // [m] "near-wall" goals have clearance in [clearance, near_wall)
  double near_wall_share = 0.4;  // share of the goals chosen near a wall
  double min_goal_distance = 2.0;  // [m] straight-line distance between consecutive goals
  double resolution = 0.1;    // [m] planning grid
  unsigned seed = 0;
  // Start: the world's start pose (x, y) when free with `clearance`, else a random goal cell.
};

struct RandomPath {
  std::vector<Eigen::Vector2d> waypoints;  // first = start
  std::vector<Eigen::Vector2d> goals;      // the random goals (a subset of the waypoints)
  double length = 0;                       // [m] along the waypoints
  int near_wall_goals = 0;
  int door_crossings = 0;                  // segments passing a door gap of a wall
};

// Throws std::runtime_error when the world has no free cell with the clearance or a goal
// cannot be reached (names the world file).
RandomPath randomPath(const World& world, const RandomPathParams& params);

// Writes the path in the waypoint format of worlds/paths/ (comment header, "x,y" lines),
// atomically. Throws std::runtime_error naming the file.
void writePathCsv(const RandomPath& path, const std::string& header, const std::string& file);

}  // namespace sim
}  // namespace sigma
