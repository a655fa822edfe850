// The navigator's view chain on the simulator's rendered stereo (for tools and tests that link
// sigma_sim): one step of the simulated robot, its rendered pair, the disparity and the floor
// mask as the nodelet computes them (floorView, median 5); the pair itself when asked.
#pragma once
#include <opencv2/core.hpp>

#include "nav/floor_model.h"
#include "nav/obstacle_view.h"
#include "sim/sim_robot.h"

namespace sigma {
namespace nav {

inline void stepAndView(sim::SimRobot* robot, double dt, const DisparityParams& dp, const FloorModel& floor,
                        cv::Mat* disparity, cv::Mat* floor_mask, cv::Mat* left = nullptr,
                        cv::Mat* right = nullptr) {
  robot->step(dt);
  cv::Mat l, r;
  robot->render(&l, &r);
  if (left) *left = l;
  if (right) *right = r;
  floorView(l, r, dp, floor, robot->tilt(), 5, disparity, floor_mask);
}

}  // namespace nav
}  // namespace sigma
