// Runs a nodelet class as a standalone node (`rosrun sigma_robot <name>_node`), so that
// every nodelet also works without a manager. Remappings and private params apply as usual.
#pragma once
#include <string>

#include <nodelet/loader.h>
#include <ros/ros.h>

namespace sigma {

inline int runNodeletAsNode(int argc, char** argv, const std::string& node_name,
                            const std::string& nodelet_type) {
  ros::init(argc, argv, node_name);
  nodelet::Loader loader;
  nodelet::M_string remappings(ros::names::getRemappings());
  nodelet::V_string my_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), nodelet_type, remappings, my_argv)) {
    ROS_FATAL("could not load nodelet %s (is nodelet_plugins.xml exported and the library "
              "built?)", nodelet_type.c_str());
    return 1;
  }
  ros::spin();
  return 0;
}

}  // namespace sigma
