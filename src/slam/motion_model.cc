#include "slam/motion_model.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace sigma {
namespace slam {

Gaussian6::Gaussian6(const Vector6d& mean, const Matrix6d& cov) : mean_(mean) {
  cov_ = 0.5 * (cov + cov.transpose());
  if (!cov_.allFinite()) throw std::invalid_argument("Gaussian6: non-finite covariance");
  Eigen::LLT<Matrix6d> llt(cov_);
  if (llt.info() != Eigen::Success) {
    cov_ += Matrix6d::Identity() * (1e-12 + 1e-9 * cov_.diagonal().cwiseAbs().maxCoeff());
    llt.compute(cov_);
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument("Gaussian6: covariance is not positive definite");
  }
  L_ = llt.matrixL();
  L_inv_ = L_.inverse();
  double log_det = 0;
  for (int i = 0; i < 6; ++i) log_det += 2.0 * std::log(L_(i, i));
  log_norm_ = -0.5 * (6.0 * std::log(2.0 * M_PI) + log_det);
}

Vector6d Gaussian6::sample(std::mt19937_64& rng) const {
  std::normal_distribution<double> n01;
  Vector6d e;
  for (int i = 0; i < 6; ++i) e[i] = n01(rng);
  return mean_ + L_ * e;
}

double Gaussian6::logDensity(const Vector6d& x) const {
  const Vector6d y = L_inv_ * (x - mean_);
  return log_norm_ - 0.5 * y.squaredNorm();
}

Vector6d wrapAngles(Vector6d v) {
  for (int i = 0; i < 3; ++i) v[i] = std::remainder(v[i], 2.0 * M_PI);
  return v;
}

MotionEstimate motionFromWheelOdometry(const Eigen::Isometry3d& odom_delta,
                                       const Eigen::Isometry3d& base_to_cam,
                                       const WheelOdometryNoise& n) {
  MotionEstimate m;
  m.status = MotionEstimate::Status::kOk;
  m.message = "wheel odometry";
  m.delta = base_to_cam.inverse() * odom_delta * base_to_cam;
  const double trans = odom_delta.translation().head<2>().norm();
  const double rot = Eigen::AngleAxisd(odom_delta.linear()).angle();
  const double sr = n.min_rot + n.rot_per_rot * rot + n.rot_per_trans * trans;
  const double st = n.min_trans + n.trans_per_trans * trans + n.trans_per_rot * rot;
  // Noise is isotropic per block, so it is the same in the base and the camera axes.
  m.covariance.setZero();
  m.covariance.diagonal() << sr * sr, sr * sr, sr * sr, st * st, st * st, st * st;
  return m;
}

MotionModel::MotionModel(const Eigen::Isometry3d& delta, const Matrix6d& cov)
    : delta_(delta), delta_vec_(rpyXyzFromPose(delta)), noise_(Vector6d::Zero(), cov) {}

Eigen::Isometry3d MotionModel::sample(const Eigen::Isometry3d& s, std::mt19937_64& rng) const {
  return s * poseFromRpyXyz(delta_vec_ + noise_.sample(rng));
}

double MotionModel::logDensity(const Eigen::Isometry3d& s, const Eigen::Isometry3d& s_new) const {
  const Vector6d v = rpyXyzFromPose(s.inverse() * s_new);
  return noise_.logDensity(wrapAngles(v - delta_vec_));
}

}  // namespace slam
}  // namespace sigma
