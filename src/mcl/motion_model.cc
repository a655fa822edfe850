#include "mcl/motion_model.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "mcl/observation_model.h"
#include "mcl/resampling.h"

namespace sigma {
namespace mcl {

MotionInput motionFromVo(const MotionEstimate& vo) {
  MotionInput u;
  if (!vo.ok()) return u;
  u.source = MotionInput::Source::kVisual;
  u.delta = vo.delta;
  u.covariance = vo.covariance;
  return u;
}

MotionInput motionFromWheel(const Eigen::Isometry3d& odom_prev, const Eigen::Isometry3d& odom_cur,
                            const Eigen::Isometry3d& T_base_cam, const MotionParams& p) {
  MotionInput u;
  u.source = MotionInput::Source::kWheel;
  const Eigen::Isometry3d d_base = odom_prev.inverse() * odom_cur;
  u.delta = T_base_cam.inverse() * d_base * T_base_cam;
  const double trans = d_base.translation().norm();
  const double rot = Eigen::AngleAxisd(d_base.linear()).angle();
  const double vr = p.alpha1 * rot * rot + p.alpha2 * trans * trans;
  const double vt = p.alpha3 * trans * trans + p.alpha4 * rot * rot;
  u.covariance.setZero();
  u.covariance.diagonal() << vr, vr, vr, vt, vt, vt;
  return u;
}

MotionInput unknownMotion(const MotionParams& p) {
  MotionInput u;
  u.source = MotionInput::Source::kNone;
  u.covariance.setZero();
  const double r = p.unknown_rot_sigma * p.unknown_rot_sigma;
  const double t = p.unknown_trans_sigma * p.unknown_trans_sigma;
  u.covariance.diagonal() << r, r, r, t, t, t;
  return u;
}

Matrix6d MotionModel::noiseCovariance(const MotionInput& u) const {
  Matrix6d S = u.covariance;
  if (u.source != MotionInput::Source::kNone) S *= params_.vo_covariance_scale;
  if (!S.allFinite()) S = unknownMotion(params_).covariance;
  S = 0.5 * (S + S.transpose());
  const double r = params_.min_rot_sigma * params_.min_rot_sigma;
  const double t = params_.min_trans_sigma * params_.min_trans_sigma;
  S.diagonal() += (Vector6d() << r, r, r, t, t, t).finished();
  return S;
}

Eigen::Isometry3d MotionModel::sample(const Eigen::Isometry3d& s_prev, const MotionInput& u,
                                      const Matrix6d& L, std::mt19937_64& rng) {
  std::normal_distribution<double> N01;
  Vector6d z;
  for (int k = 0; k < 6; ++k) z[k] = N01(rng);
  const Vector6d v = rpyXyzFromPose(u.delta) + L * z;
  return s_prev * poseFromRpyXyz(v);
}

PropagatedBelief::PropagatedBelief(const std::vector<Eigen::Isometry3d>& particles,
                                   const std::vector<double>& weights, const MotionInput& u,
                                   const Matrix6d& motion_cov, const Vector6d& bw,
                                   int max_centers, std::mt19937_64& rng) {
  std::vector<int> idx;
  if (static_cast<int>(particles.size()) <= max_centers) {
    for (size_t i = 0; i < particles.size(); ++i) idx.push_back(static_cast<int>(i));
  } else {
    idx = lowVarianceResample(weights, max_centers, rng);
  }
  for (int i : idx) centers_inv_.push_back((particles[i] * u.delta).inverse());
  Matrix6d K = motion_cov;
  K.diagonal() += bw.cwiseProduct(bw);
  Eigen::LDLT<Matrix6d> ldlt(K);
  info_ = ldlt.solve(Matrix6d::Identity());
  const double logdet = ldlt.vectorD().array().log().sum();
  log_norm_ = -0.5 * (6 * std::log(2 * M_PI) + logdet) - std::log(double(centers_inv_.size()));
}

namespace {
// [roll, pitch, yaw, x, y, z] of a relative pose for small angles without trigonometry:
// the rotation part is vee((R - R^T) / 2) = sin(angle) * axis (equal to roll/pitch/yaw to
// first order; kernels are a few degrees wide, so farther poses contribute ~0 either way).
inline Vector6d smallLog(const Eigen::Isometry3d& ci, const Eigen::Isometry3d& s) {
  const Eigen::Matrix3d R = ci.linear() * s.linear();
  Vector6d v;
  v << 0.5 * (R(2, 1) - R(1, 2)), 0.5 * (R(0, 2) - R(2, 0)), 0.5 * (R(1, 0) - R(0, 1)),
      (ci.linear() * s.translation() + ci.translation());
  if (R.trace() < 1.0) v.head<3>() *= 1e3;  // beyond 90 deg: far away
  return v;
}
}  // namespace

double PropagatedBelief::logDensity(const Eigen::Isometry3d& s) const {
  std::vector<double> terms;
  terms.reserve(centers_inv_.size());
  for (const auto& ci : centers_inv_) {
    const Vector6d v = smallLog(ci, s);
    terms.push_back(-0.5 * v.dot(info_ * v));
  }
  return log_norm_ + logSumExp(terms);
}

double PropagatedBelief::minMahalanobis2(const Eigen::Isometry3d& s) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& ci : centers_inv_) {
    const Vector6d v = smallLog(ci, s);
    best = std::min(best, v.dot(info_ * v));
  }
  return best;
}

}  // namespace mcl
}  // namespace sigma
