// Runs a nodelet class as a standalone node (`rosrun sigma_robot <name>_node`), so that
// every nodelet also works without a manager. Remappings and private params apply as usual.
// A class that cannot be created (plugin not exported, library missing) and a nodelet whose
// onInit fails (bad parameter: it logs a FATAL naming the problem) are told apart: only the
// first gets the "is nodelet_plugins.xml exported" hint. Either way the node exits with 1, so
// a required="true" node ends its roslaunch.
#pragma once
#include <string>

#include <boost/shared_ptr.hpp>
#include <nodelet/loader.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>

namespace sigma {

inline int runNodeletAsNode(int argc, char** argv, const std::string& node_name,
                            const std::string& nodelet_type) {
  ros::init(argc, argv, node_name);
  static pluginlib::ClassLoader<nodelet::Nodelet> classes("nodelet", "nodelet::Nodelet");
  bool created = false;
  std::string create_error;
  bool ok = false;
  std::string init_error;
  {
    nodelet::Loader loader([&](const std::string& type) -> boost::shared_ptr<nodelet::Nodelet> {
      try {
        boost::shared_ptr<nodelet::Nodelet> p(classes.createUnmanagedInstance(type));
        created = true;
        return p;
      } catch (const std::exception& e) {
        create_error = e.what();
        throw;
      }
    });
    nodelet::M_string remappings(ros::names::getRemappings());
    nodelet::V_string my_argv(argv + 1, argv + argc);
    try {
      ok = loader.load(ros::this_node::getName(), nodelet_type, remappings, my_argv);
    } catch (const std::exception& e) {
      init_error = e.what();
    }
    if (ok) {
      ros::spin();
      return 0;
    }
  }
  if (!created)
    ROS_FATAL("could not load nodelet %s: %s (is nodelet_plugins.xml exported and the library "
              "built?)", nodelet_type.c_str(),
              create_error.empty() ? "unknown class" : create_error.c_str());
  else if (!init_error.empty())
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), init_error.c_str());
  // else: the nodelet's onInit logged why it failed
  return 1;
}

}  // namespace sigma
