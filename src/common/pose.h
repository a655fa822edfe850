// Pose helpers: 6-DoF poses as Eigen::Isometry3d, parameterised as
// [roll, pitch, yaw, x, y, z] (the thesis' visual-odometry vector, ZYX Euler angles).
#pragma once
#include <Eigen/Geometry>

namespace sigma {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Isometry3d poseFromRpyXyz(const Vector6d& rpy_xyz);
Vector6d rpyXyzFromPose(const Eigen::Isometry3d& T);
// Planar pose (x, y, yaw) in a z-up frame.
Eigen::Isometry3d poseFromXYYaw(double x, double y, double yaw);
// Angle of the rotation between two poses [rad].
double rotationAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
// Rotation from base_link (x forward, y left, z up) to a camera optical frame
// (x right, y down, z forward), REP 103.
Eigen::Matrix3d baseToOptical();

}  // namespace sigma
