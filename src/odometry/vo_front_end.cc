#include "odometry/vo_front_end.h"

namespace sigma {

VoFrontEnd::VoFrontEnd(const StereoCamera& cam, const VisualOdometryParams& vo,
                       const MotionSourceParams& source)
    : vo_(cam, vo), source_(source) {}

void VoFrontEnd::reset() {
  vo_.reset();
  source_.reset();
  cov_.reset();
  last_stamp_ = 0;
}

VoFrameResult VoFrontEnd::process(const StereoFrame& frame, const Eigen::Isometry3d* odom_base,
                                  const Eigen::Isometry3d& base_to_cam) {
  VoFrameResult r;
  r.vo = vo_.process(frame);
  source_.setBaseToCamera(base_to_cam);
  r.motion = source_.add(frame.stamp, &r.vo, odom_base);
  VoSample& s = r.sample;
  s.stamp = frame.stamp;
  s.source = r.motion.motion.source;
  s.first = r.motion.source == MotionSourceKind::kFirst;
  if (r.motion.ok()) {
    cov_.add(r.motion.motion.delta, r.motion.motion.covariance);
    s.step = r.motion.motion.delta;
    s.dt = frame.stamp - last_stamp_;
    if (s.dt > 0) s.twist_covariance = xyzFirst(r.motion.motion.covariance) / (s.dt * s.dt);
  }
  s.published = s.first || r.motion.ok();
  s.pose = source_.pose();
  s.pose_covariance = cov_.inParent(s.pose);
  last_stamp_ = frame.stamp;
  return r;
}

}  // namespace sigma
