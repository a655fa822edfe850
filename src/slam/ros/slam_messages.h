// Core -> ROS message conversions for the sigma_slam nodelet (nothing algorithmic).
#pragma once
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/PointCloud2.h>

#include "common/landmark.h"
#include "common/stereo_frame.h"
#include "common/tum_io.h"
#include "slam/occupancy_grid.h"

namespace sigma {
namespace slam {

geometry_msgs::Pose poseMsg(const Eigen::Isometry3d& T);
Eigen::Isometry3d poseFromMsg(const geometry_msgs::Pose& p);
sensor_msgs::PointCloud2 landmarkCloud(const std::vector<Landmark>& lms, const std::string& frame,
                                       const ros::Time& stamp);
nav_msgs::OccupancyGrid gridMsg(const OccupancyGrid& g, const std::string& frame,
                                const ros::Time& stamp);
// Poses (camera optical frame in the map) as base_link poses: T * cam_to_base.
geometry_msgs::PoseArray poseArray(const std::vector<Eigen::Isometry3d>& poses,
                                   const Eigen::Isometry3d& cam_to_base, const std::string& frame,
                                   const ros::Time& stamp);
nav_msgs::Path pathMsg(const std::vector<StampedPose>& traj, const Eigen::Isometry3d& cam_to_base,
                       const std::string& frame);
// (vo/odom -> motion: odometry/ros/vo_odom_msgs.h + odometry/filter_front_end.h, one place.)

}  // namespace slam
}  // namespace sigma
