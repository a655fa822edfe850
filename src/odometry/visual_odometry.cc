#include "odometry/visual_odometry.h"

#include <cmath>
#include <string>

#include "common/descriptor_index.h"

namespace sigma {
namespace {

MotionEstimate failure(MotionEstimate m, MotionEstimate::Status s, const std::string& why) {
  m.status = s;
  m.message = why;
  m.delta = Eigen::Isometry3d::Identity();
  m.covariance = Matrix6d::Identity() * 1e6;
  return m;
}

// Depth along the rectified optical axis (R1 P).z().
std::vector<int> usable(const StereoFrame& f, double max_depth, const Eigen::Matrix3d& R1) {
  std::vector<int> idx;
  for (size_t i = 0; i < f.features.size(); ++i) {
    const StereoFeature& s = f.features[i];
    const double z = R1.row(2).dot(s.P);
    if (!(z > 0) || !s.P.allFinite()) continue;
    if (max_depth > 0 && z > max_depth) continue;
    idx.push_back(static_cast<int>(i));
  }
  return idx;
}

}  // namespace

void motionInOtherFrame(const Eigen::Matrix3d& R, Eigen::Isometry3d* delta, Matrix6d* covariance) {
  Eigen::Isometry3d Rt = Eigen::Isometry3d::Identity();
  Rt.linear() = R;  // x_A = R x_B
  auto f = [&](const Vector6d& v) { return rpyXyzFromPose(Rt.inverse() * poseFromRpyXyz(v) * Rt); };
  const Vector6d v0 = rpyXyzFromPose(*delta);
  Matrix6d J;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d a = v0, b = v0;
    a(k) += h;
    b(k) -= h;
    J.col(k) = (f(a) - f(b)) / (2 * h);
  }
  *delta = Rt.inverse() * *delta * Rt;
  const Matrix6d C = J * *covariance * J.transpose();
  *covariance = 0.5 * (C + C.transpose());
}

void plausibleMotionLimits(const VisualOdometryParams& p, double t_prev, double t_cur,
                           double* max_translation, double* max_rotation) {
  double dt = t_cur - t_prev;
  if (!(dt > 0) || !std::isfinite(dt)) dt = p.frame_rate > 0 ? 1.0 / p.frame_rate : 1.0 / 15;
  *max_translation = p.max_translation > 0 ? p.max_translation : p.max_speed * dt;
  *max_rotation = p.max_rotation > 0 ? p.max_rotation : p.max_angular_speed * dt;
}

const char* statusName(MotionEstimate::Status s) {
  switch (s) {
    case MotionEstimate::Status::kOk: return "ok";
    case MotionEstimate::Status::kTooFewMatches: return "too_few_matches";
    case MotionEstimate::Status::kTooFewInliers: return "too_few_inliers";
    case MotionEstimate::Status::kDiverged: return "diverged";
    case MotionEstimate::Status::kNoPrevious: return "no_previous";
  }
  return "unknown";
}

VisualOdometry::VisualOdometry(const StereoCamera& cam, const VisualOdometryParams& params)
    : cam_(cam), params_(params) {}

MotionEstimate VisualOdometry::estimate(const StereoFrame& prev, const StereoFrame& cur) const {
  const VisualOdometryParams& p = params_;
  MotionEstimate m;
  m.reference_stamp = prev.stamp;
  const std::vector<int> ip = usable(prev, p.max_depth, R1_), ic = usable(cur, p.max_depth, R1_);
  if (static_cast<int>(ip.size()) < p.min_matches || static_cast<int>(ic.size()) < p.min_matches)
    return failure(m, MotionEstimate::Status::kTooFewMatches,
                   "too few stereo features: " + std::to_string(ip.size()) + " previous, " +
                       std::to_string(ic.size()) + " current (need " +
                       std::to_string(p.min_matches) + ")");

  // Frame-to-frame correspondences: current (query) -> previous (train) through the kd-tree.
  StageTimer match_timer(times_, "frame_match");
  std::vector<Descriptor> dp(ip.size()), dc(ic.size());
  for (size_t i = 0; i < ip.size(); ++i) dp[i] = prev.features[ip[i]].descriptor;
  for (size_t i = 0; i < ic.size(); ++i) dc[i] = cur.features[ic[i]].descriptor;
  DescriptorIndex index_prev;
  index_prev.build(dp);
  std::vector<DescriptorMatch> matches =
      index_prev.match(dc, p.match_ratio, p.max_descriptor_distance);
  if (p.mutual) {
    DescriptorIndex index_cur;
    index_cur.build(dc);
    matches = mutualBest(matches, index_cur, dp);
  }
  m.matches = static_cast<int>(matches.size());
  match_timer.stop();
  StageTimer solve_timer(times_, "vo_solve");
  if (m.matches < p.min_matches)
    return failure(m, MotionEstimate::Status::kTooFewMatches,
                   "only " + std::to_string(m.matches) + " frame-to-frame descriptor matches "
                   "(need " + std::to_string(p.min_matches) + ")");

  std::vector<StereoCorrespondence> corr(matches.size());
  std::vector<Eigen::Vector2d> xp(matches.size()), xc(matches.size());
  for (size_t k = 0; k < matches.size(); ++k) {
    const StereoFeature& a = prev.features[ip[matches[k].train]];
    const StereoFeature& b = cur.features[ic[matches[k].query]];
    corr[k].P_prev = R1_ * a.P;  // rectified left frame of the pixels
    corr[k].P_cur = R1_ * b.P;
    corr[k].uvd_prev = Eigen::Vector3d(a.u_left, a.v_left, a.u_left - a.u_right);
    corr[k].uvd_cur = Eigen::Vector3d(b.u_left, b.v_left, b.u_left - b.u_right);
    xp[k] = Eigen::Vector2d((a.u_left - cam_.cx) / cam_.fx, (a.v_left - cam_.cy) / cam_.fy);
    xc[k] = Eigen::Vector2d((b.u_left - cam_.cx) / cam_.fx, (b.v_left - cam_.cy) / cam_.fy);
  }

  // Linear step: E in RANSAC -> inliers and rotation guess (T~ = 0). Without parallax (robot
  // standing, pure rotation) E is not determined; the zero-motion start on all matches (the
  // sigma-SLAM variant) is always tried too, and the hypothesis explaining more matches wins.
  struct Hypothesis {
    std::vector<StereoCorrespondence> seed;
    Eigen::Isometry3d init = Eigen::Isometry3d::Identity();
  };
  std::vector<Hypothesis> hyps;
  int essential_inliers = -1;
  if (p.essential_init) {
    EssentialRansacParams ep = p.essential;
    ep.focal_px = cam_.fx;
    const EssentialResult e = estimateEssentialRansac(xp, xc, ep);
    essential_inliers = e.num_inliers;
    if (e.ok && e.num_inliers >= p.min_inliers) {
      Hypothesis h;
      for (size_t k = 0; k < corr.size(); ++k)
        if (e.inliers[k]) h.seed.push_back(corr[k]);
      h.init.linear() = e.R.transpose();  // x_cur = R x_prev  ->  T_prev_cur rotation R^T
      hyps.push_back(h);
    }
  }
  hyps.push_back({corr, Eigen::Isometry3d::Identity()});

  // Nonlinear step from each hypothesis; keep the one with most reprojection inliers.
  auto inliersOf = [&](const Eigen::Isometry3d& T, std::vector<StereoCorrespondence>* in) {
    const std::vector<double> err = reprojectionErrors(cam_, corr, T, p.refiner);
    in->clear();
    for (size_t k = 0; k < corr.size(); ++k)
      if (err[k] < p.inlier_px) in->push_back(corr[k]);
    return static_cast<int>(in->size());
  };
  PoseRefinement best;
  std::vector<StereoCorrespondence> best_in;
  int best_count = -1;
  for (const Hypothesis& h : hyps) {
    PoseRefinement r = refinePose(cam_, h.seed, h.init, p.refiner);
    if (!r.converged) continue;
    std::vector<StereoCorrespondence> in;
    const int c = inliersOf(r.delta, &in);
    if (c > best_count || (c == best_count && r.cost < best.cost)) {
      best = r;
      best_in.swap(in);
      best_count = c;
    }
  }
  if (best_count < 0)
    return failure(m, MotionEstimate::Status::kDiverged, "Levenberg-Marquardt did not converge");

  // Refine on the inliers among all matches (twice: the inlier set can grow).
  for (int round = 0; round < 2; ++round) {
    m.inliers = static_cast<int>(best_in.size());
    if (m.inliers < p.min_inliers) {
      std::string why = "only " + std::to_string(m.inliers) + " of " +
                        std::to_string(m.matches) + " matches reproject within " +
                        std::to_string(p.inlier_px) + " px (need " +
                        std::to_string(p.min_inliers) + ")";
      if (essential_inliers >= 0)
        why += "; essential-matrix RANSAC kept " + std::to_string(essential_inliers);
      return failure(m, MotionEstimate::Status::kTooFewInliers, why);
    }
    PoseRefinement r = refinePose(cam_, best_in, best.delta, p.refiner);
    if (!r.converged)
      return failure(m, MotionEstimate::Status::kDiverged,
                     "Levenberg-Marquardt did not converge on the inliers");
    best = r;
    if (round == 0) inliersOf(best.delta, &best_in);
  }
  if (!best.covariance_ok)
    return failure(m, MotionEstimate::Status::kDiverged,
                   "motion covariance is singular (degenerate point configuration)");
  const double dt = best.delta.translation().norm();
  const double da = Eigen::AngleAxisd(best.delta.linear()).angle();
  double max_t = 0, max_a = 0;
  plausibleMotionLimits(p, prev.stamp, cur.stamp, &max_t, &max_a);
  if (dt > max_t || da > max_a)
    return failure(m, MotionEstimate::Status::kDiverged,
                   "implausible motion: " + std::to_string(dt) + " m, " +
                       std::to_string(da * 180.0 / M_PI) + " deg in one frame (limits " +
                       std::to_string(max_t) + " m, " + std::to_string(max_a * 180.0 / M_PI) +
                       " deg from max_speed " + std::to_string(p.max_speed) +
                       " m/s, max_angular_speed " + std::to_string(p.max_angular_speed) +
                       " rad/s over " + std::to_string(cur.stamp - prev.stamp) + " s)");
  m.status = MotionEstimate::Status::kOk;
  m.delta = best.delta;
  m.covariance = best.covariance;
  if (!R1_.isIdentity(0)) motionInOtherFrame(R1_, &m.delta, &m.covariance);  // -> raw frame
  return m;
}

MotionEstimate VisualOdometry::process(const StereoFrame& frame) {
  if (!has_prev_) {
    prev_ = frame;
    has_prev_ = true;
    MotionEstimate m;
    m.status = MotionEstimate::Status::kNoPrevious;
    m.message = "first frame";
    m.reference_stamp = frame.stamp;
    return m;
  }
  MotionEstimate m = estimate(prev_, frame);
  if (!m.ok() && has_recent_) {  // gap: the keyframe does not match; try the latest frame
    MotionEstimate r = estimate(recent_, frame);
    if (r.ok()) {
      m = r;
      m.message = "chain restarted at the frame of t=" + std::to_string(recent_.stamp) +
                  " (the keyframe of t=" + std::to_string(prev_.stamp) + " no longer matches)";
    }
  }
  const bool enough = static_cast<int>(frame.features.size()) >= params_.min_matches;
  if (m.ok()) {
    pose_ = pose_ * m.delta;  // a restart loses the gap's motion here (no wheels in this class)
    last_delta_ = m.delta;
    prev_ = frame;
    has_recent_ = false;
    gap_ = 0;
  } else {
    ++gap_;
    if (enough) {
      recent_ = frame;
      has_recent_ = true;
    }
    if (gap_ > params_.max_gap_frames && has_recent_) {  // give the keyframe up
      prev_ = recent_;
      has_recent_ = false;
    }
  }
  return m;
}

void VisualOdometry::reset() {
  has_prev_ = has_recent_ = false;
  gap_ = 0;
  prev_ = StereoFrame();
  recent_ = StereoFrame();
  pose_ = Eigen::Isometry3d::Identity();
  last_delta_ = Eigen::Isometry3d::Identity();
}

}  // namespace sigma
