// σSLAM motion model (thesis §6.2.3): the camera motion u_t from visual odometry with its
// covariance (J^T J)^-1, and a fallback to wheel odometry with its own noise when VO fails.
//
// A motion u is the pose of the current camera (left optical frame) in the previous camera
// frame, with a 6x6 covariance Σ over its [roll, pitch, yaw, x, y, z] vector (common/pose.h).
// Sampling: s' = s * poseFromRpyXyz(rpyXyz(u) + ε), ε ~ N(0, Σ). The density of s' given s is
// that Gaussian evaluated at rpyXyz(s^-1 s') - rpyXyz(u) (angles wrapped).
#pragma once
#include <random>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "common/stereo_frame.h"

namespace sigma {
namespace slam {

// Gaussian in a 6-vector with a precomputed Cholesky factor, for sampling and log-density.
class Gaussian6 {
 public:
  Gaussian6() = default;
  // Throws std::invalid_argument if cov is not symmetric positive definite (after a tiny
  // diagonal regularisation).
  Gaussian6(const Vector6d& mean, const Matrix6d& cov);
  const Vector6d& mean() const { return mean_; }
  const Matrix6d& cov() const { return cov_; }
  Vector6d sample(std::mt19937_64& rng) const;
  double logDensity(const Vector6d& x) const;

 private:
  Vector6d mean_ = Vector6d::Zero();
  Matrix6d cov_ = Matrix6d::Identity();
  Matrix6d L_ = Matrix6d::Identity();      // cov = L L^T
  Matrix6d L_inv_ = Matrix6d::Identity();
  double log_norm_ = 0;                    // -0.5 log((2π)^6 |cov|)
};

// Wraps the three angles of a [roll, pitch, yaw, x, y, z] difference into (-π, π].
Vector6d wrapAngles(Vector6d v);

// Noise of the wheel-odometry fallback, per metre / radian of motion (like amcl's alpha1..4),
// with floors so that a stationary robot still gets some spread.
struct WheelOdometryNoise {
  double rot_per_rot = 0.2;    // rad of rotation noise per rad turned
  double rot_per_trans = 0.05; // rad per m driven
  double trans_per_trans = 0.1;// m per m driven
  double trans_per_rot = 0.02; // m per rad turned
  double min_rot = 0.005;      // rad
  double min_trans = 0.005;    // m
};

// The camera motion and its covariance from wheel odometry: `odom_delta` is base_link at t in
// base_link at t-1; `base_to_cam` is the left optical frame in base_link.
MotionEstimate motionFromWheelOdometry(const Eigen::Isometry3d& odom_delta,
                                       const Eigen::Isometry3d& base_to_cam,
                                       const WheelOdometryNoise& noise);

// The motion model p(s' | s, u) for one motion u.
class MotionModel {
 public:
  explicit MotionModel(const Eigen::Isometry3d& delta, const Matrix6d& cov);
  const Eigen::Isometry3d& delta() const { return delta_; }
  Eigen::Isometry3d sample(const Eigen::Isometry3d& s, std::mt19937_64& rng) const;
  double logDensity(const Eigen::Isometry3d& s, const Eigen::Isometry3d& s_new) const;

 private:
  Eigen::Isometry3d delta_;
  Vector6d delta_vec_;
  Gaussian6 noise_;
};

}  // namespace slam
}  // namespace sigma
