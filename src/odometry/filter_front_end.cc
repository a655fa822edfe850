#include "odometry/filter_front_end.h"

#include <algorithm>
#include <cmath>

#include "odometry/trajectory_covariance.h"

namespace sigma {

MotionEstimate motionBetween(const VoSample& prev, const VoSample& cur) {
  MotionEstimate m;
  m.status = MotionEstimate::Status::kOk;
  m.delta = prev.pose.inverse() * cur.pose;
  const double dt = cur.stamp - prev.stamp;
  m.covariance = xyzFirst(cur.twist_covariance) * dt * dt;  // (x..rz)/dt^2 -> [r,p,y,x,y,z]
  m.reference_stamp = prev.stamp;
  m.source = cur.source.empty() ? "vo_odom" : cur.source;
  if (!(m.covariance.diagonal().minCoeff() > 0) || !m.covariance.allFinite()) {
    m.status = MotionEstimate::Status::kDiverged;
    m.message = "vo/odom without a positive step (twist) covariance";
  }
  return m;
}

FilterFrontEnd::FilterFrontEnd(const FilterFrontEndParams& params) { setParams(params); }

void FilterFrontEnd::setParams(const FilterFrontEndParams& p) {
  params_ = p;
  params_.source.fuse = false;     // vo/odom is already fused
  params_.source.gate_chi2 = 0;
  params_.source.vo_covariance_scale = 1.0;
  wheel_.setParams(params_.source);
}

void FilterFrontEnd::reset() {
  wheel_.reset();
  queue_.clear();
  vo_.clear();
  have_last_vo_ = false;
  last_processed_ = last_in_ = last_update_ = -1;
  diffs_.clear();
  period_ = 0;
  acc_empty_ = true;
}

void FilterFrontEnd::addVo(const VoSample& s) {
  vo_[s.stamp] = s;
  while (vo_.size() > 300) vo_.erase(vo_.begin());
}

bool FilterFrontEnd::addFrame(const StereoFrame& frame, const Eigen::Isometry3d* odom_base,
                              const Eigen::Isometry3d& base_to_cam) {
  ++frames_in_;
  Queued q;
  q.frame = frame;
  q.has_odom = odom_base != nullptr;
  q.odom_base = odom_base ? *odom_base : Eigen::Isometry3d::Identity();
  q.base_to_cam = base_to_cam;
  if (last_in_ >= 0) {
    const double d = frame.stamp - last_in_;
    if (!(d > 0)) {
      ++dropped_;
      return false;
    }
    if (period_ > 0 && d > 1.5 * period_) {
      q.dropped_before = std::max(0, static_cast<int>(std::lround(d / period_)) - 1);
      dropped_ += q.dropped_before;
    } else {
      diffs_.push_back(d);
      while (static_cast<int>(diffs_.size()) > std::max(1, params_.period_window)) diffs_.pop_front();
      std::vector<double> v(diffs_.begin(), diffs_.end());
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      period_ = v[v.size() / 2];
    }
  }
  last_in_ = frame.stamp;
  queue_.push_back(std::move(q));
  return true;
}

std::vector<FilterStep> FilterFrontEnd::poll(double now) {
  std::vector<FilterStep> out;
  while (!queue_.empty()) {
    Queued& q = queue_.front();
    const double t = q.frame.stamp;
    const bool ready = now < 0 || vo_.count(t) || (!vo_.empty() && vo_.rbegin()->first > t) ||
                       now - t >= params_.vo_wait;
    if (!ready) break;
    out.push_back(step(q));
    queue_.pop_front();
  }
  return out;
}

FilterStep FilterFrontEnd::step(Queued& q) {
  FilterStep s;
  const double t = q.frame.stamp;
  s.has_odom = q.has_odom;
  s.odom_base = q.odom_base;
  s.dropped_before = q.dropped_before;
  // This frame's motion: consecutive vo/odom, else wheels, else none.
  const auto it = vo_.find(t);
  MotionEstimate vo;
  const bool consecutive = it != vo_.end() && have_last_vo_ && last_vo_.stamp == last_processed_;
  if (consecutive) vo = motionBetween(last_vo_, it->second);
  wheel_.setBaseToCamera(q.base_to_cam);
  SourcedMotion m = wheel_.add(t, consecutive ? &vo : nullptr, q.has_odom ? &q.odom_base : nullptr);
  if (m.source == MotionSourceKind::kVisual) m.motion.source = vo.source;
  have_last_vo_ = it != vo_.end();
  if (have_last_vo_) last_vo_ = it->second;
  last_processed_ = t;
  // Drop samples older than this frame (kept: this one, for the next step).
  while (!vo_.empty() && vo_.begin()->first < t) vo_.erase(vo_.begin());
  ++sources_[m.motion.source];

  // Accumulate since the last update.
  if (m.source == MotionSourceKind::kFirst) {
    acc_ = m.motion;
    acc_empty_ = true;
    s.motion = m.motion;
    s.update = true;
    last_update_ = t;
  } else {
    if (acc_empty_) {
      acc_ = m.motion;
      acc_empty_ = false;
    } else {
      if (m.motion.ok()) {
        acc_.delta = acc_.delta * m.motion.delta;
        acc_.covariance += m.motion.covariance;  // first order
        if (acc_.source != m.motion.source) acc_.source = m.motion.source;
      } else {
        acc_.status = m.motion.status;
        acc_.message = m.motion.message;
        acc_.source = m.motion.source;
      }
    }
    const double d = acc_.delta.translation().norm();
    const double a = Eigen::AngleAxisd(acc_.delta.linear()).angle();
    const bool every = params_.update_min_d <= 0 && params_.update_min_a <= 0;
    s.update = every || always_update_ || !acc_.ok() ||
               (params_.update_min_d > 0 && d > params_.update_min_d) ||
               (params_.update_min_a > 0 && a > params_.update_min_a) ||
               (params_.update_period > 0 && t - last_update_ >= params_.update_period);
    s.motion = acc_;
    if (s.update) {
      acc_empty_ = true;
      last_update_ = t;
    }
  }
  s.frame = std::move(q.frame);
  return s;
}

}  // namespace sigma
