// Navigation costmap (ROS-free): a static layer from the map's occupancy grid, a rolling local
// obstacle layer (obstacles seen by the floor detector, remembered with decay), and their
// inflation by robot radius + clearance with an exponential cost decay outside it, as in
// costmap_2d's inflation layer:
//   d <= inscribed (robot_radius + clearance):  253 (kInscribed; the robot centre may not go)
//   inscribed < d <= inflation_radius:          252 * exp(-cost_scaling_factor * (d - inscribed))
//   obstacle cell itself:                        254 (kLethal); unknown: 255 or free (param)
// d is the Euclidean distance between cell centres [m].
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sigma {
namespace nav {

// An occupancy grid in nav_msgs/OccupancyGrid convention: row-major from cell (0, 0) at the
// lower-left corner `origin`; values -1 unknown, 0..100 occupancy probability [%].
struct GridMap {
  int width = 0, height = 0;
  double resolution = 0.15;  // [m / cell]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  std::vector<int8_t> cells;

  GridMap() = default;
  GridMap(int w, int h, double res, const Eigen::Vector2d& o = Eigen::Vector2d::Zero(),
          int8_t fill = 0)
      : width(w), height(h), resolution(res), origin(o), cells(size_t(w) * h, fill) {}
  int8_t& at(int x, int y) { return cells[size_t(y) * width + x]; }
  int8_t at(int x, int y) const { return cells[size_t(y) * width + x]; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  // Cell containing the world point; false if it is off the grid.
  bool cellOf(const Eigen::Vector2d& p, int* cx, int* cy) const;
  Eigen::Vector2d centre(int cx, int cy) const {
    return origin + resolution * Eigen::Vector2d(cx + 0.5, cy + 0.5);
  }
  // Throws std::invalid_argument naming `what` if sizes/resolution are inconsistent.
  void validate(const std::string& what) const;
  // A map_server trinary PGM (< 50 occupied, 205 unknown, else free; row 0 at the top);
  // throws std::runtime_error naming the file if it cannot be read.
  static GridMap fromTrinaryPgm(const std::string& path, double resolution, const Eigen::Vector2d& origin);
};

struct CostmapParams {
  double robot_radius = 0.25;        // [m] footprint disc
  double clearance = 0.10;           // [m] extra safety margin added to the radius
  double inflation_radius = 1.0;     // [m] costs decay to 0 at this distance
  double cost_scaling_factor = 3.0;  // [1/m] exponential decay rate (costmap_2d's name)
  int occupied_threshold = 65;       // map cells >= this are obstacles (map_server 0.65)
  bool unknown_is_obstacle = true;   // unknown map cells: 255 (no information, untraversable)
                                     // or free (cost 0)
  // Local obstacle layer.
  bool obstacle_memory = true;       // false: only the latest view (the thesis' behaviour)
  double obstacle_decay = 30.0;      // [s] a marked cell is forgotten after this (<=0: never)
  int obstacle_hits = 2;             // views needed to mark a cell (stereo noise)
  // Obstacle points closer than this to a static obstacle are not marked: the static layer
  // has them already, and stereo errors at wall and door edges would narrow doors.
  double obstacle_static_margin = 0.3;  // [m]
  // Stereo depth error grows with the range r: an obstacle point whose line of sight from the
  // camera meets a static obstacle before it (seen "through" a wall: an SGBM mismatch) or
  // within obstacle_static_margin + obstacle_range_error * r^2 beyond it (the wall itself, its
  // disparity overestimated) is explained by the static map and not marked. Only when the
  // camera position is given to updateObstacles. 0.07 / m = 2 px of disparity for the
  // simulator camera (f 246 px, baseline 0.12 m: dz = z^2 dd / (f b)); < 0: off.
  double obstacle_range_error = 0.07;  // [1/m]
};

class Costmap {
 public:
  static constexpr uint8_t kFree = 0, kInscribed = 253, kLethal = 254, kUnknown = 255;

  Costmap() = default;
  Costmap(const GridMap& map, const CostmapParams& p);

  const CostmapParams& params() const { return p_; }
  void setParams(const CostmapParams& p);  // re-inflates
  int width() const { return map_.width; }
  int height() const { return map_.height; }
  double resolution() const { return map_.resolution; }
  const GridMap& staticMap() const { return map_; }
  bool cellOf(const Eigen::Vector2d& p, int* cx, int* cy) const { return map_.cellOf(p, cx, cy); }
  Eigen::Vector2d centre(int cx, int cy) const { return map_.centre(cx, cy); }

  uint8_t cost(int x, int y) const { return cost_[size_t(y) * map_.width + x]; }
  // Cost at a world point; kUnknown off the map.
  uint8_t costAt(const Eigen::Vector2d& p) const;
  // A cell the robot centre may occupy (cost < kInscribed).
  bool traversable(int x, int y) const { return map_.inside(x, y) && cost(x, y) < kInscribed; }
  const std::vector<uint8_t>& costs() const { return cost_; }
  // Distance [m] from the cell centre to the nearest obstacle (static or local); large if none.
  double obstacleDistance(int x, int y) const { return dist_[size_t(y) * map_.width + x]; }
  // The same to the nearest static obstacle only.
  double staticObstacleDistance(int x, int y) const { return static_dist_[size_t(y) * map_.width + x]; }

  // Local obstacle layer. One view at time `now` [s]: `obstacles` are floor projections of
  // obstacle pixels, `free_points` of floor pixels, both in the map frame; cells under free
  // points lose their marks (ray clearing by the floor detector's free pixels). Re-inflates.
  // `eye` (optional): the camera's floor position, for the line-of-sight test above.
  void updateObstacles(const std::vector<Eigen::Vector2d>& obstacles,
                       const std::vector<Eigen::Vector2d>& free_points, double now,
                       const Eigen::Vector2d* eye = nullptr);
  // The line-of-sight test: true if the static map explains an obstacle point at q seen
  // from `eye` (a static obstacle on the ray before it or within the range tolerance after).
  bool explainedByStatic(const Eigen::Vector2d& eye, const Eigen::Vector2d& q) const;
  // Forgets marks older than obstacle_decay at `now`; re-inflates if anything changed.
  void decay(double now);
  void clearObstacles();  // the local layer only (the `~clear_costmaps` service)
  // The local layer's cells within `radius` [m] of p (a person standing on a goal pose);
  // returns how many marked cells were cleared.
  int clearObstaclesNear(const Eigen::Vector2d& p, double radius);
  int obstacleCells() const;  // cells marked in the local layer
  std::vector<Eigen::Vector2d> obstacleCellCentres() const;  // their centres (debug output)

  // nav_msgs/OccupancyGrid data for rviz: 0..100 from the cost (254/253 -> 100/99, 255 -> -1).
  std::vector<int8_t> toOccupancy() const;

 private:
  void inflate();

  CostmapParams p_;
  GridMap map_;
  std::vector<uint8_t> static_obstacle_, static_unknown_;
  std::vector<float> static_dist_;  // [m] to the nearest static obstacle
  std::vector<uint8_t> hits_;      // local layer: view count
  std::vector<double> seen_;       // local layer: last time marked
  std::vector<uint8_t> cost_;
  std::vector<float> dist_;
};

// The cost a cell at distance d [m] from the nearest obstacle gets (see the file comment).
uint8_t inflationCost(double d, const CostmapParams& p);

}  // namespace nav
}  // namespace sigma
