// Message builders shared by SimNodelet and sim_record (topic layout in docs/sim.md).
#pragma once
#include <string>

#include <Eigen/Geometry>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <opencv2/core/mat.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "common/stereo_camera.h"

namespace sigma {
namespace sim {

struct SimFrames {
  std::string world = "world", odom = "odom", base = "base_link", camera = "camera_link",
              left = "camera_left_optical_frame", right = "camera_right_optical_frame";
};

// mono8 (CV_8UC1), bgr8 (CV_8UC3) or 32FC1 (CV_32FC1) image message.
sensor_msgs::Image imageMsg(const cv::Mat& img, const ros::Time& stamp, const std::string& frame);
// Rectified camera_info; the right one has P[3] = -fx * baseline.
sensor_msgs::CameraInfo cameraInfoMsg(const StereoCamera& cam, bool right, const ros::Time& stamp,
                                      const std::string& frame);
geometry_msgs::TransformStamped transformMsg(const Eigen::Isometry3d& T, const ros::Time& stamp,
                                             const std::string& parent, const std::string& child);
// Planar odometry (x, y, yaw) with body-frame velocities; covariance diag from `var`
// (x, y, yaw variances; z/roll/pitch get 1e-6).
nav_msgs::Odometry odometryMsg(const Eigen::Vector3d& pose, double v, double w,
                               const ros::Time& stamp, const std::string& frame,
                               const std::string& child, const Eigen::Vector3d& var);

}  // namespace sim
}  // namespace sigma
