// Motion model p(s_t | s_{t-1}, u_t) (thesis §5.4/§5.5): u_t is the visual-odometry motion of
// the camera (MotionEstimate: delta = camera(t) in camera(t-1), covariance (J^T J)^-1 over
// [roll, pitch, yaw, x, y, z] of delta). A motion sample is s_{t-1} * (delta (+) n),
// n ~ N(0, Sigma_u + floor), where (+) adds n to delta's [roll,pitch,yaw,x,y,z] vector. When
// VO failed, the wheel odometry delta of base_link is moved into the camera frame, with
// amcl-style alpha noise; with neither, the pose stays put with a wide "unknown motion" noise.
// PropagatedBelief evaluates p(s~ | u_t, Bel(s_{t-1})) for the dual samples' importance
// weights: a Gaussian kernel density over (a subset of) the particles moved by the mean motion,
// with kernel covariance Sigma_u + bandwidth^2.
#pragma once
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "common/stereo_frame.h"

namespace sigma {
namespace mcl {

struct MotionInput {
  enum class Source { kVisual, kWheel, kNone };
  Source source = Source::kNone;
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();  // camera(t) in camera(t-1)
  Matrix6d covariance = Matrix6d::Zero();  // of delta's [roll, pitch, yaw, x, y, z]
};

struct MotionParams {
  double min_rot_sigma = 0.004;    // per-update floor added to the VO rotation noise [rad]
  double min_trans_sigma = 0.004;  // per-update floor added to the VO translation noise [m]
  double vo_covariance_scale = 1.0;  // multiplies the VO covariance (it is often optimistic)
  // Wheel odometry (amcl's odom_alpha1..4): rot var = a1 rot^2 + a2 trans^2,
  // trans var = a3 trans^2 + a4 rot^2, plus the floors above.
  double alpha1 = 0.2, alpha2 = 0.2, alpha3 = 0.2, alpha4 = 0.2;
  double unknown_rot_sigma = 0.05;    // no motion information at all [rad]
  double unknown_trans_sigma = 0.10;  // [m]
};

MotionInput motionFromVo(const MotionEstimate& vo);
// odom_prev / odom_cur: odom -> base_link at the previous and current frame;
// T_base_cam: base_link -> left optical frame.
MotionInput motionFromWheel(const Eigen::Isometry3d& odom_prev, const Eigen::Isometry3d& odom_cur,
                            const Eigen::Isometry3d& T_base_cam, const MotionParams& params);
MotionInput unknownMotion(const MotionParams& params);

class MotionModel {
 public:
  explicit MotionModel(const MotionParams& params = {}) : params_(params) {}
  const MotionParams& params() const { return params_; }
  // Covariance actually used for sampling (scaled VO/wheel covariance + floors).
  Matrix6d noiseCovariance(const MotionInput& u) const;
  // Applies delta (+) n with n = L z (L = Cholesky factor of noiseCovariance, z ~ N(0, I)).
  static Eigen::Isometry3d sample(const Eigen::Isometry3d& s_prev, const MotionInput& u,
                                  const Matrix6d& L, std::mt19937_64& rng);

 private:
  MotionParams params_;
};

class PropagatedBelief {
 public:
  // particles/weights: Bel(s_{t-1}) (weights need not be normalised); the kernel centres are
  // at most `max_centers` particles drawn by weight (systematic), moved by u's mean delta.
  PropagatedBelief(const std::vector<Eigen::Isometry3d>& particles,
                   const std::vector<double>& weights, const MotionInput& u,
                   const Matrix6d& motion_cov, const Vector6d& bandwidth_sigma, int max_centers,
                   std::mt19937_64& rng);
  // log p(s | u, Bel) (a proper density over [roll,pitch,yaw,x,y,z] locally).
  double logDensity(const Eigen::Isometry3d& s) const;
  // Smallest squared Mahalanobis distance of s to a kernel centre.
  double minMahalanobis2(const Eigen::Isometry3d& s) const;

 private:
  std::vector<Eigen::Isometry3d> centers_inv_;
  Matrix6d info_;
  double log_norm_ = 0;
};

}  // namespace mcl
}  // namespace sigma
