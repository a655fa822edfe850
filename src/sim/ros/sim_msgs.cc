#include "sim/ros/sim_msgs.h"

#include <cmath>
#include <cstring>

#include <sensor_msgs/image_encodings.h>

namespace sigma {
namespace sim {

sensor_msgs::Image imageMsg(const cv::Mat& img, const ros::Time& stamp, const std::string& frame) {
  sensor_msgs::Image m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.height = img.rows;
  m.width = img.cols;
  m.encoding = img.type() == CV_32FC1 ? sensor_msgs::image_encodings::TYPE_32FC1
               : img.type() == CV_8UC3 ? sensor_msgs::image_encodings::BGR8
                                       : sensor_msgs::image_encodings::MONO8;
  m.is_bigendian = 0;
  m.step = img.cols * img.elemSize();
  m.data.resize(static_cast<size_t>(m.step) * img.rows);
  for (int y = 0; y < img.rows; ++y)
    std::memcpy(&m.data[static_cast<size_t>(y) * m.step], img.ptr(y), m.step);
  return m;
}

sensor_msgs::CameraInfo cameraInfoMsg(const StereoCamera& cam, bool right, const ros::Time& stamp,
                                      const std::string& frame) {
  sensor_msgs::CameraInfo ci;
  ci.header.stamp = stamp;
  ci.header.frame_id = frame;
  ci.width = cam.width;
  ci.height = cam.height;
  ci.distortion_model = "plumb_bob";
  ci.D.assign(5, 0.0);
  ci.K = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
  ci.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ci.P = {cam.fx, 0, cam.cx, right ? -cam.fx * cam.baseline : 0.0, 0, cam.fy, cam.cy, 0, 0, 0, 1, 0};
  return ci;
}

geometry_msgs::TransformStamped transformMsg(const Eigen::Isometry3d& T, const ros::Time& stamp,
                                             const std::string& parent, const std::string& child) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation.x = T.translation().x();
  m.transform.translation.y = T.translation().y();
  m.transform.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  m.transform.rotation.w = q.w();
  return m;
}

nav_msgs::Odometry odometryMsg(const Eigen::Vector3d& pose, double v, double w,
                               const ros::Time& stamp, const std::string& frame,
                               const std::string& child, const Eigen::Vector3d& var) {
  nav_msgs::Odometry o;
  o.header.stamp = stamp;
  o.header.frame_id = frame;
  o.child_frame_id = child;
  o.pose.pose.position.x = pose.x();
  o.pose.pose.position.y = pose.y();
  o.pose.pose.orientation.z = std::sin(0.5 * pose.z());
  o.pose.pose.orientation.w = std::cos(0.5 * pose.z());
  o.pose.covariance.fill(0);
  o.pose.covariance[0] = var.x();
  o.pose.covariance[7] = var.y();
  o.pose.covariance[14] = o.pose.covariance[21] = o.pose.covariance[28] = 1e-6;
  o.pose.covariance[35] = var.z();
  o.twist.twist.linear.x = v;
  o.twist.twist.angular.z = w;
  o.twist.covariance.fill(0);
  o.twist.covariance[0] = 1e-4;
  o.twist.covariance[7] = o.twist.covariance[14] = o.twist.covariance[21] = 1e-6;
  o.twist.covariance[28] = 1e-6;
  o.twist.covariance[35] = 1e-4;
  return o;
}

}  // namespace sim
}  // namespace sigma
