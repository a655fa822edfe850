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

nav_msgs::Odometry voOdomMsg(const VoSample& v, const std::string& odom_frame,
                             const std::string& child_frame) {
  const Eigen::Isometry3d& T = v.pose;
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(v.stamp);
  odom.header.frame_id = odom_frame;
  odom.child_frame_id = child_frame;
  const Eigen::Quaterniond q(T.linear());
  odom.pose.pose.position.x = T.translation().x();
  odom.pose.pose.position.y = T.translation().y();
  odom.pose.pose.position.z = T.translation().z();
  odom.pose.pose.orientation.x = q.x();
  odom.pose.pose.orientation.y = q.y();
  odom.pose.pose.orientation.z = q.z();
  odom.pose.pose.orientation.w = q.w();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) odom.pose.covariance[6 * r + c] = v.pose_covariance(r, c);
  if (!v.first && v.dt > 0) {
    const Eigen::AngleAxisd aa(v.step.linear());
    const Eigen::Vector3d w = aa.axis() * aa.angle() / v.dt, vel = v.step.translation() / v.dt;
    odom.twist.twist.linear.x = vel.x();
    odom.twist.twist.linear.y = vel.y();
    odom.twist.twist.linear.z = vel.z();
    odom.twist.twist.angular.x = w.x();
    odom.twist.twist.angular.y = w.y();
    odom.twist.twist.angular.z = w.z();
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) odom.twist.covariance[6 * r + c] = v.twist_covariance(r, c);
  }
  return odom;
}

VoSample asPublished(const VoSample& v) {
  VoSample s = voSampleFromMsg(voOdomMsg(v, "vo_odom", "camera"));
  s.stamp = v.stamp;  // the double the frame carries (ros::Time round trip is exact to 1 ns)
  s.source = v.source;
  return s;
}

}  // namespace sigma
