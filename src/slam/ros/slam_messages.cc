#include "slam/ros/slam_messages.h"

#include <sensor_msgs/point_cloud2_iterator.h>

namespace sigma {
namespace slam {

geometry_msgs::Pose poseMsg(const Eigen::Isometry3d& T) {
  geometry_msgs::Pose p;
  const Eigen::Quaterniond q(T.linear());
  p.position.x = T.translation().x();
  p.position.y = T.translation().y();
  p.position.z = T.translation().z();
  p.orientation.x = q.x();
  p.orientation.y = q.y();
  p.orientation.z = q.z();
  p.orientation.w = q.w();
  return p;
}

Eigen::Isometry3d poseFromMsg(const geometry_msgs::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y,
                                  p.orientation.z).normalized().toRotationMatrix();
  T.translation() << p.position.x, p.position.y, p.position.z;
  return T;
}

sensor_msgs::PointCloud2 landmarkCloud(const std::vector<Landmark>& lms, const std::string& frame,
                                       const ros::Time& stamp) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame;
  c.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1,
                           sensor_msgs::PointField::FLOAT32, "z", 1,
                           sensor_msgs::PointField::FLOAT32, "observations", 1,
                           sensor_msgs::PointField::FLOAT32);
  mod.resize(lms.size());
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z"), o(c, "observations");
  for (const auto& l : lms) {
    *x = l.P.x();
    *y = l.P.y();
    *z = l.P.z();
    *o = static_cast<float>(l.observations);
    ++x, ++y, ++z, ++o;
  }
  return c;
}

nav_msgs::OccupancyGrid gridMsg(const OccupancyGrid& g, const std::string& frame,
                                const ros::Time& stamp) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.info.map_load_time = stamp;
  m.info.resolution = g.resolution();
  m.info.width = g.width();
  m.info.height = g.height();
  m.info.origin.position.x = g.origin().x();
  m.info.origin.position.y = g.origin().y();
  m.info.origin.orientation.w = 1;
  m.data = g.toRos();
  return m;
}

geometry_msgs::PoseArray poseArray(const std::vector<Eigen::Isometry3d>& poses,
                                   const Eigen::Isometry3d& cam_to_base, const std::string& frame,
                                   const ros::Time& stamp) {
  geometry_msgs::PoseArray a;
  a.header.frame_id = frame;
  a.header.stamp = stamp;
  for (const auto& T : poses) a.poses.push_back(poseMsg(T * cam_to_base));
  return a;
}

nav_msgs::Path pathMsg(const std::vector<StampedPose>& traj, const Eigen::Isometry3d& cam_to_base,
                       const std::string& frame) {
  nav_msgs::Path p;
  p.header.frame_id = frame;
  if (!traj.empty()) p.header.stamp = ros::Time(traj.back().t);
  for (const auto& s : traj) {
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = frame;
    ps.header.stamp = ros::Time(s.t);
    ps.pose = poseMsg(s.pose * cam_to_base);
    p.poses.push_back(ps);
  }
  return p;
}

}  // namespace slam
}  // namespace sigma
