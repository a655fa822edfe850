// Runs a nodelet class as a standalone node (`rosrun sigma_robot <name>_node`), so that
// every nodelet also works without a manager. Remappings and private params apply as usual.
// A class that cannot be found (plugin not exported, library not built) and a nodelet whose
// onInit fails (bad parameter: it logs a FATAL naming the problem, then throws) are told
// apart: only the first gets the "is nodelet_plugins.xml exported" hint. Either way the node
// exits with 1, so a required="true" node ends its roslaunch.
#pragma once
#include <string>

#include <nodelet/loader.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>

namespace sigma {

inline int runNodeletAsNode(int argc, char** argv, const std::string& node_name,
                            const std::string& nodelet_type) {
  ros::init(argc, argv, node_name);
  bool known = false;
  try {
    // Leaked on purpose: unloading plugin libraries at exit crashes class_loader.
    auto* classes = new pluginlib::ClassLoader<nodelet::Nodelet>("nodelet", "nodelet::Nodelet");
    known = classes->isClassAvailable(nodelet_type);
  } catch (const std::exception& e) {
    ROS_FATAL("could not list the nodelet plugins: %s", e.what());
  }
  if (!known) {
    ROS_FATAL("could not load nodelet %s: no such class (is nodelet_plugins.xml exported and "
              "the library built?)", nodelet_type.c_str());
    return 1;
  }
  nodelet::Loader loader;
  nodelet::M_string remappings(ros::names::getRemappings());
  nodelet::V_string my_argv(argv + 1, argv + argc);
  bool ok = false;
  try {
    ok = loader.load(ros::this_node::getName(), nodelet_type, remappings, my_argv);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
  }
  if (!ok) return 1;  // the nodelet's onInit logged why
  ros::spin();
  return 0;
}

}  // namespace sigma
