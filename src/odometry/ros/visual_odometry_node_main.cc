// visual_odometry_node: the VisualOdometryNodelet as a standalone node (same topics/params).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "visual_odometry", "sigma_robot/VisualOdometryNodelet");
}
