// navigator_node: the NavigatorNodelet as a standalone node (rosrun sigma_robot navigator_node).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "navigator", "sigma_robot/NavigatorNodelet");
}
