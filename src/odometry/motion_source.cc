#include "odometry/motion_source.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace sigma {
namespace {

Vector6d wrap(Vector6d v) {
  for (int i = 0; i < 3; ++i) v[i] = std::remainder(v[i], 2.0 * M_PI);
  return v;
}

bool usableCovariance(const Matrix6d& C) {
  return C.allFinite() && C.diagonal().minCoeff() > 0 && C.diagonal().maxCoeff() < 1e5;
}

}  // namespace

MotionEstimate wheelMotion(const Eigen::Isometry3d& odom_delta, const Eigen::Isometry3d& base_to_cam,
                           const WheelOdometryModel& w) {
  MotionEstimate m;
  m.status = MotionEstimate::Status::kOk;
  m.message = "wheel odometry";
  m.source = "wheel";
  m.delta = base_to_cam.inverse() * odom_delta * base_to_cam;
  const double trans = odom_delta.translation().head<2>().norm();
  const double rot = Eigen::AngleAxisd(odom_delta.linear()).angle();
  const double vr = w.alpha1 * rot * rot + w.alpha2 * trans * trans + w.min_rot_sigma * w.min_rot_sigma;
  const double vt = w.alpha3 * trans * trans + w.alpha4 * rot * rot + w.min_trans_sigma * w.min_trans_sigma;
  m.covariance.setZero();
  m.covariance.diagonal() << vr, vr, vr, vt, vt, vt;
  return m;
}

const char* motionSourceName(MotionSourceKind k) {
  switch (k) {
    case MotionSourceKind::kFirst: return "first";
    case MotionSourceKind::kVisual: return "visual";
    case MotionSourceKind::kFused: return "fused";
    case MotionSourceKind::kWheel: return "wheel";
    case MotionSourceKind::kNone: return "none";
  }
  return "unknown";
}

double fuseMotions(const Eigen::Isometry3d& a, const Matrix6d& Ca, const Eigen::Isometry3d& b,
                   const Matrix6d& Cb, Eigen::Isometry3d* fused, Matrix6d* fused_cov) {
  const Vector6d xa = rpyXyzFromPose(a), xb = rpyXyzFromPose(b);
  const Vector6d d = wrap(xa - xb);
  const Matrix6d S = Ca + Cb;
  const Eigen::LDLT<Matrix6d> S_ldlt(S);
  const double m2 = d.dot(S_ldlt.solve(d));
  // Information form, centred on b: x = xb + Cb (Ca + Cb)^-1 (xa - xb), C = Ca (Ca + Cb)^-1 Cb.
  const Matrix6d K = Cb * S_ldlt.solve(Matrix6d::Identity());
  *fused = poseFromRpyXyz(xb + K * d);
  const Matrix6d C = (Matrix6d::Identity() - K) * Cb;
  *fused_cov = 0.5 * (C + C.transpose());
  return m2;
}

MotionSource::MotionSource(const MotionSourceParams& params, const Eigen::Isometry3d& base_to_cam)
    : params_(params), base_to_cam_(base_to_cam) {}

void MotionSource::reset() {
  started_ = have_odom_ = false;
  pose_ = Eigen::Isometry3d::Identity();
  history_.clear();
  counts_.clear();
}

SourcedMotion MotionSource::add(double stamp, const MotionEstimate* vo,
                                const Eigen::Isometry3d* odom_base) {
  SourcedMotion out;
  const bool wheel_now = params_.use_wheel && odom_base != nullptr;
  if (wheel_now) wheel_seen_ = true;
  if (!started_) {
    started_ = true;
    out.source = MotionSourceKind::kFirst;
    out.motion.status = MotionEstimate::Status::kNoPrevious;
    out.motion.message = "first frame";
  } else {
    // Wheel step since the previous frame.
    MotionEstimate wheel;
    const bool wheel_ok = wheel_now && have_odom_;
    if (wheel_ok) wheel = wheelMotion(odom_prev_.inverse() * *odom_base, base_to_cam_, params_.wheel);
    // VO step since the previous frame: re-based when VO measured against an older keyframe.
    bool vo_ok = vo && vo->ok() && usableCovariance(vo->covariance);
    bool rematched = false;
    MotionEstimate visual;
    if (vo_ok) {
      visual = *vo;
      visual.covariance *= params_.vo_covariance_scale;
      const double prev_stamp = history_.empty() ? -1 : history_.back().first;
      if (!history_.empty() && vo->reference_stamp != 0 && vo->reference_stamp != prev_stamp) {
        const Eigen::Isometry3d* ref = nullptr;
        for (auto it = history_.rbegin(); it != history_.rend(); ++it)
          if (it->first == vo->reference_stamp) {
            ref = &it->second;
            break;
          }
        if (ref) {
          visual.delta = history_.back().second.inverse() * *ref * vo->delta;
          rematched = true;
        } else {
          vo_ok = false;
          out.note = "VO reference frame of t=" + std::to_string(vo->reference_stamp) +
                     " is not in the last " + std::to_string(history_.size()) + " frames";
        }
      }
    } else if (vo) {
      out.note = std::string("VO failed: ") + vo->message;
    } else {
      out.note = "no VO for this frame";
    }
    if (vo_ok && wheel_ok && !rematched) {
      Eigen::Isometry3d f;
      Matrix6d C;
      const double m2 = fuseMotions(visual.delta, visual.covariance, wheel.delta, wheel.covariance, &f, &C);
      if (params_.gate_chi2 > 0 && m2 > params_.gate_chi2) {
        vo_ok = false;
        out.note = "VO rejected: disagrees with wheel odometry (d^2 = " + std::to_string(m2) + ")";
      } else if (params_.fuse) {
        out.source = MotionSourceKind::kFused;
        out.motion = visual;
        out.motion.delta = f;
        out.motion.covariance = C;
      } else {
        out.source = MotionSourceKind::kVisual;
        out.motion = visual;
      }
    } else if (vo_ok) {
      out.source = MotionSourceKind::kVisual;
      out.motion = visual;
      if (rematched)
        out.note = "VO re-matched the keyframe of t=" + std::to_string(vo->reference_stamp);
    }
    if (!vo_ok) {
      if (wheel_ok) {
        out.source = MotionSourceKind::kWheel;
        out.motion = wheel;
      } else {
        out.source = MotionSourceKind::kNone;
        out.motion.status = vo ? vo->status : MotionEstimate::Status::kTooFewMatches;
        out.motion.message = out.note.empty() ? "no motion information" : out.note;
        if (params_.use_wheel && !wheel_seen_) out.note += " (and no wheel odometry)";
      }
    }
    if (out.motion.ok()) out.motion.reference_stamp = history_.empty() ? 0 : history_.back().first;
  }
  out.motion.source = motionSourceName(out.source);
  if (out.motion.ok()) pose_ = pose_ * out.motion.delta;
  ++counts_[out.motion.source];
  if (wheel_now) {
    odom_prev_ = *odom_base;
    have_odom_ = true;
  } else {
    have_odom_ = false;
  }
  history_.emplace_back(stamp, pose_);
  while (history_.size() > std::max<size_t>(2, params_.history)) history_.pop_front();
  return out;
}

}  // namespace sigma
