// tray_monitor_node: the TrayMonitorNodelet as a standalone node (same topics/params).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "tray_monitor", "sigma_robot/TrayMonitorNodelet");
}
