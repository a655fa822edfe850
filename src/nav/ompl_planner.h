// OMPL planner in SE(2) on the costmap (OMPL headers stay in the .cc): RRT* (default) or PRM*,
// the state valid when the robot centre's cell is traversable (cost < inscribed), motions
// checked every 0.1 cell, a time budget (`ompl_time`), then OMPL's path simplification
// (shortcutting + smoothing) and interpolation to about one point per cell. Seeded: OMPL's
// global RNG takes `ompl_seed` once per process (before its first use), so one process' runs
// are repeatable in order.
#pragma once
#include "nav/planner.h"

namespace sigma {
namespace nav {

class OmplPlanner : public Planner {
 public:
  using Planner::Planner;
  std::string name() const override { return "ompl"; }
  double lastFirstSolutionSeconds() const { return first_solution_s_; }

 protected:
  PlanResult search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d& start_xy,
                    const Eigen::Vector2d& goal_xy) override;

 private:
  double first_solution_s_ = 0;
};

}  // namespace nav
}  // namespace sigma
