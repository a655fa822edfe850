// people_map_node: the PeopleMapNodelet as a standalone node (same topics/params).
#include "common/ros/nodelet_main.h"

int main(int argc, char** argv) {
  return sigma::runNodeletAsNode(argc, argv, "people_map", "sigma_robot/PeopleMapNodelet");
}
