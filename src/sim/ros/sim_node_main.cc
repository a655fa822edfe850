// sim_node: SimNodelet as a standalone node (`rosrun sigma_robot sim_node _world:=office`).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "sim", "sigma_robot/SimNodelet");
}
