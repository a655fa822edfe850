// sigma_mcl_node: the SigmaMclNodelet as a standalone node (same topics and parameters).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "sigma_mcl", "sigma_robot/SigmaMclNodelet");
}
