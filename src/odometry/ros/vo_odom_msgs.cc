#include "odometry/ros/vo_odom_msgs.h"

namespace sigma {

VoSample voSampleFromMsg(const nav_msgs::Odometry& msg) {
  VoSample s;
  s.stamp = msg.header.stamp.toSec();
  s.published = true;
  const auto& p = msg.pose.pose;
  s.pose = Eigen::Isometry3d::Identity();
  s.pose.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y,
                                       p.orientation.z).normalized().toRotationMatrix();
  s.pose.translation() << p.position.x, p.position.y, p.position.z;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      s.pose_covariance(r, c) = msg.pose.covariance[6 * r + c];
      s.twist_covariance(r, c) = msg.twist.covariance[6 * r + c];
    }
  return s;
}

}  // namespace sigma
