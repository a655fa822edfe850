// stereo_capture_node: sigma_robot/StereoCaptureNodelet as a standalone node.
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "stereo_capture", "sigma_robot/StereoCaptureNodelet");
}
