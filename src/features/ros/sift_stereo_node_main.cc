// sift_stereo_node: the SiftStereoNodelet as a standalone node (same topics and parameters).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "sift_stereo", "sigma_robot/SiftStereoNodelet");
}
