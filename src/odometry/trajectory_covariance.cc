#include "odometry/trajectory_covariance.h"

namespace sigma {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Adjoint of T for xi = (rho, phi): T exp(xi) T^-1 = exp(Ad_T xi).
Matrix6d adjoint(const Eigen::Isometry3d& T) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = T.linear();
  A.block<3, 3>(0, 0) = R;
  A.block<3, 3>(0, 3) = skew(T.translation()) * R;
  A.block<3, 3>(3, 3) = R;
  return A;
}

}  // namespace

Matrix6d xyzFirst(const Matrix6d& c) {
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    P(i, 3 + i) = 1;  // x, y, z <- entries 3..5
    P(3 + i, i) = 1;  // roll, pitch, yaw <- entries 0..2
  }
  return P * c * P.transpose();
}

void TrajectoryCovariance::add(const Eigen::Isometry3d& delta, const Matrix6d& delta_cov) {
  // T_prev exp(a) delta exp(b) = T_prev delta exp(Ad_{delta^-1} a) exp(b)
  const Matrix6d A = adjoint(delta.inverse());
  // The delta's translation is expressed in the previous frame; the right perturbation
  // wants it in the current one: rotate it.
  Matrix6d Rb = Matrix6d::Identity();
  Rb.block<3, 3>(0, 0) = delta.linear().transpose();
  body_ = A * body_ * A.transpose() + Rb * xyzFirst(delta_cov) * Rb.transpose();
}

Matrix6d TrajectoryCovariance::inParent(const Eigen::Isometry3d& T) const {
  Matrix6d R = Matrix6d::Zero();
  R.block<3, 3>(0, 0) = T.linear();
  R.block<3, 3>(3, 3) = T.linear();
  return R * body_ * R.transpose();
}

}  // namespace sigma
