// Global planners on the costmap (ROS-free), selected by name (`~planner`):
//   bfs    the thesis' planner (§B.1): breadth-first search, 4-connected, over the cells the
//          robot centre may occupy (the costmap's inscribed radius = robot radius + clearance,
//          a fixed clearance); fewest cells.
//   astar  8-connected A* (default): step cost = length * (1 + cost_weight * cost / 252), no
//          corner cutting past untraversable cells; heuristic: the octile distance plus the
//          cheapest crossing of every column and row between the cell and the goal (admissible
//          and consistent: see planner.cc), so the result is optimal.
//   ompl   OMPL's RRT* or PRM* in SE(2) (src/nav/ompl_planner.h), the costmap as validity
//          checker, a time budget, path simplification.
// A start inside the inscribed radius (the robot brushed a wall) is moved to the nearest
// traversable cell within `start_snap`; a goal there is moved within `goal_snap` (a dock next
// to a wall); a goal on a lethal / unknown cell or off the map is refused with a reason.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nav/costmap.h"
#include "nav/grid_buffer.h"

namespace sigma {
namespace nav {

struct Cell {
  int x = 0, y = 0;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
};

struct PlannerParams {
  double cost_weight = 3.0;   // astar: weight of the inflation cost
  double start_snap = 0.5;    // [m]
  double goal_snap = 0.3;     // [m]
  // ompl
  std::string ompl_planner = "rrtstar";  // rrtstar | prmstar
  double ompl_time = 1.0;                // [s] budget
  bool ompl_first_solution = false;      // stop at the first solution (bench)
  unsigned long ompl_seed = 1;
};

struct PlanResult {
  bool ok = false;
  std::string error;                  // why not (no path, goal in an obstacle, ...)
  std::vector<Cell> cells;            // grid planners: start .. goal
  std::vector<Eigen::Vector2d> path;  // world points, start .. goal (the exact goal last)
  double cost = 0;                    // planner's own metric (cells / weighted length)
  double length = 0;                  // [m] along `path`
  long expanded = 0;                  // search nodes expanded / states sampled
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  PlanResult plan(const Costmap& cm, const Eigen::Vector2d& start, const Eigen::Vector2d& goal);

 protected:
  // Cell search between traversable cells; fills ok/cells/cost/expanded/error.
  virtual PlanResult search(const Costmap& cm, Cell start, Cell goal,
                            const Eigen::Vector2d& start_xy, const Eigen::Vector2d& goal_xy) = 0;
  PlannerParams p_;

 public:
  explicit Planner(const PlannerParams& p) : p_(p) {}
};

// "bfs" | "astar" | "ompl"; throws std::invalid_argument naming the known planners otherwise.
std::unique_ptr<Planner> makePlanner(const std::string& name, const PlannerParams& p = {});

// The grid planners keep their per-search buffers between calls (a planner object runs one
// search at a time): the costmap copied into a grid padded by one untraversable cell on every
// side (no bounds checks in the inner loops), and the search state, reset lazily.
class BfsPlanner : public Planner {
 public:
  using Planner::Planner;
  std::string name() const override { return "bfs"; }

 protected:
  PlanResult search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d&,
                    const Eigen::Vector2d&) override;

 private:
  GridBuffer<uint8_t> from_;     // per padded cell: the move that reached it, unseen, blocked
  std::vector<uint32_t> queue_;  // padded indices
};

class AStarPlanner : public Planner {
 public:
  using Planner::Planner;
  std::string name() const override { return "astar"; }
  // The step cost the search minimises (exposed for the brute-force test).
  static double stepCost(const Costmap& cm, Cell to, bool diagonal, double cost_weight);
  static double stepCost(uint8_t cost, bool diagonal, double cost_weight);
  // Whether the 8-connected move a -> b is allowed (both traversable, no corner cutting).
  static bool moveAllowed(const Costmap& cm, Cell a, Cell b);
  // The search's heuristic toward `goal` for every cell (row-major, width x height); exposed
  // for the test of admissibility and consistency.
  static std::vector<double> heuristicField(const Costmap& cm, Cell goal, double cost_weight);
  // Width of the open list's f buckets [cells of length]. Within a bucket the order is LIFO;
  // a cell reached again at a lower cost is re-opened, and the search stops only when no open
  // cell has f below the goal's cost, so the result stays optimal for any width (a narrower
  // one re-opens fewer cells; a wider one touches fewer buckets).
  static constexpr double kBucketWidth = 0.0625;

 protected:
  PlanResult search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d&,
                    const Eigen::Vector2d&) override;

 private:
  GridBuffer<uint8_t> pad_;     // padded costs
  GridBuffer<double> g_;        // cost from the start; +inf between searches (reset by rows)
  GridBuffer<uint8_t> state_;   // move that reached the cell (bits 0-2) | closed (bit 3); 0
  std::vector<std::vector<uint64_t>> buckets_;  // ring of f buckets; entries x | y << 32
  bool clean_ = false;  // g_ and state_ hold their reset values (false: refill them)
};

// Nearest traversable cell to c within `radius` cells (c itself if traversable); false if none.
bool nearestTraversable(const Costmap& cm, Cell c, int radius, Cell* out);
double pathLength(const std::vector<Eigen::Vector2d>& path);

}  // namespace nav
}  // namespace sigma
