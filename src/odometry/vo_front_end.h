// The visual-odometry front end shared by the visual_odometry nodelet and the offline tools
// (vo_offline, slam_offline, mcl_offline): VisualOdometry (keyframe re-match after gaps) +
// MotionSource (wheel-odometry bridge / fusion) + the trajectory covariance. ROS-free; a bag
// replayed through the nodelet and through the offline tools gives the same vo/odom.
#pragma once
#include <string>

#include "odometry/motion_source.h"
#include "odometry/trajectory_covariance.h"
#include "odometry/visual_odometry.h"

namespace sigma {

// What vo/odom carries for one frame.
struct VoSample {
  double stamp = 0;
  bool published = false;  // false: no motion at all for this frame (source none), or first
  bool first = false;      // the first frame (pose = identity, published)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // camera in the first camera frame
  Matrix6d pose_covariance = Matrix6d::Zero();  // (x, y, z, rx, ry, rz), parent axes
  // Covariance of the step since the previous frame / dt^2, (x, y, z, rx, ry, rz) order: the
  // twist covariance of vo/odom (the consumers multiply by dt^2 again, motionBetween()).
  Matrix6d twist_covariance = Matrix6d::Zero();
  double dt = 0;                                // since the previous frame [s]
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  std::string source;  // motionSourceName
};

struct VoFrameResult {
  MotionEstimate vo;    // VisualOdometry::process's result
  SourcedMotion motion; // what was used
  VoSample sample;
};

class VoFrontEnd {
 public:
  VoFrontEnd(const StereoCamera& cam, const VisualOdometryParams& vo = {},
             const MotionSourceParams& source = {});
  VisualOdometry& visualOdometry() { return vo_; }
  const VisualOdometry& visualOdometry() const { return vo_; }
  MotionSource& motionSource() { return source_; }
  const MotionSource& motionSource() const { return source_; }
  // One frame; odom_base = odom -> base_link at the frame (nullptr: none), base_to_cam = the
  // frame's camera in base_link (used with the wheels).
  VoFrameResult process(const StereoFrame& frame, const Eigen::Isometry3d* odom_base,
                        const Eigen::Isometry3d& base_to_cam = Eigen::Isometry3d::Identity());
  void reset();

 private:
  VisualOdometry vo_;
  MotionSource source_;
  TrajectoryCovariance cov_;
  double last_stamp_ = 0;
};

}  // namespace sigma
