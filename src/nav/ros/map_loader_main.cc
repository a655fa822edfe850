// map_loader: a map_server-compatible loader (Debian ships no map_server), independent of
// σMCL/σSLAM. Reads a map_server YAML + PGM (trinary, thresholds from the YAML), publishes
//   map (nav_msgs/OccupancyGrid, latched), map_metadata (nav_msgs/MapMetaData, latched)
// and serves static_map (nav_msgs/GetMap).
//   rosrun sigma_robot map_loader MAP.yaml        or   _map:=MAP.yaml
// Parameters: ~map (the YAML; the first argument wins), ~frame_id (map).
// A missing or bad file is a fatal error naming the file and what is wrong.
#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "slam/occupancy_grid.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "map_loader");
  ros::NodeHandle nh, pnh("~");
  std::string path, frame;
  pnh.param<std::string>("map", path, "");
  pnh.param<std::string>("frame_id", frame, "map");
  if (argc > 1) path = argv[1];
  if (path.empty()) {
    ROS_FATAL("map_loader: give the map YAML (map_loader MAP.yaml or _map:=MAP.yaml)");
    return 1;
  }
  nav_msgs::GetMap::Response map;
  try {
    const sigma::slam::OccupancyGrid g = sigma::slam::OccupancyGrid::readMapServer(path);
    map.map.info.width = g.width();
    map.map.info.height = g.height();
    map.map.info.resolution = static_cast<float>(g.resolution());
    map.map.info.origin.position.x = g.origin().x();
    map.map.info.origin.position.y = g.origin().y();
    map.map.info.origin.orientation.w = 1;
    map.map.data = g.toRos();
  } catch (const std::exception& e) {
    ROS_FATAL("map_loader: %s", e.what());
    return 1;
  }
  map.map.header.frame_id = frame;
  map.map.header.stamp = ros::Time::now();
  map.map.info.map_load_time = map.map.header.stamp;
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  ros::Publisher meta_pub = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  map_pub.publish(map.map);
  meta_pub.publish(map.map.info);
  ros::ServiceServer srv = nh.advertiseService<nav_msgs::GetMap::Request, nav_msgs::GetMap::Response>(
      "static_map", [&map](nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
        res = map;
        return true;
      });
  ROS_INFO("map_loader: %s: %ux%u cells of %.3f m", path.c_str(), map.map.info.width,
           map.map.info.height, map.map.info.resolution);
  ros::spin();
  return 0;
}
