// Accumulates the uncertainty of a visual-odometry trajectory: T_k = T_{k-1} * delta_k with
// first-order propagation through the SE(3) adjoint (right perturbations), and expresses it
// in the parent frame in the (x, y, z, rot_x, rot_y, rot_z) order of geometry_msgs
// PoseWithCovariance (REP 103). Small-angle approximation: the covariance of a frame-to-frame
// delta's [roll, pitch, yaw] is taken as that of its rotation vector.
#pragma once
#include <Eigen/Geometry>

#include "common/pose.h"

namespace sigma {

class TrajectoryCovariance {
 public:
  void reset() { body_.setZero(); }
  // Adds a motion step with MotionEstimate::covariance ([roll, pitch, yaw, x, y, z]).
  void add(const Eigen::Isometry3d& delta, const Matrix6d& delta_cov_rpy_xyz);
  // Covariance of the current pose T (in the parent frame axes), (x, y, z, rx, ry, rz).
  Matrix6d inParent(const Eigen::Isometry3d& T) const;
  // Covariance in the body frame of the current pose, (x, y, z, rx, ry, rz).
  const Matrix6d& body() const { return body_; }

 private:
  Matrix6d body_ = Matrix6d::Zero();
};

// MotionEstimate covariance [roll, pitch, yaw, x, y, z] -> (x, y, z, roll, pitch, yaw).
Matrix6d xyzFirst(const Matrix6d& rpy_xyz);

}  // namespace sigma
