// face_detector_node: the FaceDetectorNodelet as a standalone node (same topics/params).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "face_detector", "sigma_robot/FaceDetectorNodelet");
}
