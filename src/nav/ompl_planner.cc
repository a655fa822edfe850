#include "nav/ompl_planner.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace sigma {
namespace nav {

namespace ob = ompl::base;
namespace og = ompl::geometric;

PlanResult OmplPlanner::search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d& start_xy,
                               const Eigen::Vector2d& goal_xy) {
  static std::once_flag seeded;
  std::call_once(seeded, [this] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(p_.ompl_seed);
  });
  PlanResult r;
  auto space = std::make_shared<ob::SE2StateSpace>();
  const Eigen::Vector2d lo = cm.centre(0, 0) - 0.5 * cm.resolution() * Eigen::Vector2d::Ones();
  const Eigen::Vector2d hi = lo + cm.resolution() * Eigen::Vector2d(cm.width(), cm.height());
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, lo.x());
  bounds.setLow(1, lo.y());
  bounds.setHigh(0, hi.x());
  bounds.setHigh(1, hi.y());
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  long checks = 0;
  ss.setStateValidityChecker([&cm, &checks](const ob::State* st) {
    ++checks;
    const auto* se2 = st->as<ob::SE2StateSpace::StateType>();
    int x, y;
    return cm.cellOf(Eigen::Vector2d(se2->getX(), se2->getY()), &x, &y) && cm.traversable(x, y);
  });
  // Motion resolution is a fraction of the space's extent: 0.1 cell.
  const double extent = space->getMaximumExtent();
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.1 * cm.resolution() / extent);
  // Plan between the (traversable) snapped cell centres; the exact endpoints are restored.
  const Eigen::Vector2d a = cm.centre(s.x, s.y), b = cm.centre(g.x, g.y);
  ob::ScopedState<ob::SE2StateSpace> st(space), gl(space);
  st->setXY(a.x(), a.y());
  st->setYaw(std::atan2(b.y() - a.y(), b.x() - a.x()));
  gl->setXY(b.x(), b.y());
  gl->setYaw(st->getYaw());
  ss.setStartAndGoalStates(st, gl, cm.resolution());
  auto si = ss.getSpaceInformation();
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  // First-solution mode: any path satisfies the objective, so RRT*/PRM* return at once.
  if (p_.ompl_first_solution)
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  ss.getProblemDefinition()->setOptimizationObjective(objective);
  if (p_.ompl_planner == "prmstar") ss.setPlanner(std::make_shared<og::PRMstar>(si));
  else if (p_.ompl_planner == "rrtstar") ss.setPlanner(std::make_shared<og::RRTstar>(si));
  else {
    r.error = "unknown ompl_planner '" + p_.ompl_planner + "' (known: rrtstar, prmstar)";
    return r;
  }
  ss.setup();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = ss.solve(p_.ompl_time);
  first_solution_s_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.expanded = checks;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    r.error = "no path (ompl " + p_.ompl_planner + ": no solution in " +
              std::to_string(p_.ompl_time) + " s)";
    return r;
  }
  ss.simplifySolution(std::min(0.2, p_.ompl_time));
  og::PathGeometric& path = ss.getSolutionPath();
  path.interpolate(std::max<unsigned>(2, static_cast<unsigned>(path.length() / cm.resolution())));
  r.path.push_back(start_xy);
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* se2 = path.getState(i)->as<ob::SE2StateSpace::StateType>();
    r.path.emplace_back(se2->getX(), se2->getY());
  }
  r.path.push_back(goal_xy);
  for (const auto& p : r.path) {
    Cell c;
    if (cm.cellOf(p, &c.x, &c.y) && (r.cells.empty() || !(r.cells.back() == c))) r.cells.push_back(c);
  }
  r.cost = path.length();
  r.ok = true;
  return r;
}

}  // namespace nav
}  // namespace sigma
