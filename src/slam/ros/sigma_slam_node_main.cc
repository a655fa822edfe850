// sigma_slam_node: the sigma_slam nodelet as a standalone node (rosrun sigma_robot sigma_slam_node).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "sigma_slam", "sigma_robot/SigmaSlamNodelet");
}
