#include "common/pose.h"

#include <cmath>

namespace sigma {

Eigen::Isometry3d poseFromRpyXyz(const Vector6d& v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = v.tail<3>();
  return T;
}

Vector6d rpyXyzFromPose(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  Vector6d v;
  v[1] = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  v[0] = std::atan2(R(2, 1), R(2, 2));
  v[2] = std::atan2(R(1, 0), R(0, 0));
  v.tail<3>() = T.translation();
  return v;
}

Eigen::Isometry3d poseFromXYYaw(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << x, y, 0.0;
  return T;
}

double rotationAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

Eigen::Matrix3d baseToOptical() {
  Eigen::Matrix3d R;  // columns: optical x, y, z expressed in base_link
  R << 0, 0, 1,
      -1, 0, 0,
       0, -1, 0;
  return R;
}

}  // namespace sigma
