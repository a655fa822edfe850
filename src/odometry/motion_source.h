// The one place where visual and wheel odometry meet (ROS-free). Per frame it takes the
// visual-odometry result (VisualOdometry::process, possibly failed, possibly relative to an
// older keyframe after a gap) and the wheel odometry odom -> base_link at the frame (if the
// robot has it), and returns the camera motion since the previous frame with its covariance
// and the source it came from:
//   visual  VO alone (no wheel odometry, or VO re-matched the keyframe after a gap: that step
//           also removes the drift the wheels accumulated during the gap)
//   fused   both, information-weighted (VO rejected by the chi-square gate -> wheel)
//   wheel   VO failed or disagreed with the wheels: the wheel step, covariance from the
//           odometry model below
//   none    neither: no motion information (a robot without wheel odometry keeps the
//           previous behaviour: a gap in the trajectory, reported)
// Used by the visual_odometry nodelet and vo_offline (what vo/odom publishes), and by the
// σSLAM / σMCL front ends (odometry/filter_front_end.h) when a frame has no vo/odom.
//
// Wheel odometry model (amcl's odom_alpha1..4, per frame step, plus floors): with the base's
// rotation rot [rad] and planar translation trans [m] in one step,
//   rot variance   = alpha1 rot^2 + alpha2 trans^2 + min_rot_sigma^2   (roll, pitch, yaw)
//   trans variance = alpha3 trans^2 + alpha4 rot^2 + min_trans_sigma^2 (x, y, z)
// isotropic per block, hence the same in the camera's axes.
#pragma once
#include <deque>
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "common/stereo_frame.h"

namespace sigma {

struct WheelOdometryModel {
  double alpha1 = 0.2;   // rotation variance per rotation^2
  double alpha2 = 0.05;  // rotation variance per translation^2 [rad^2/m^2]
  double alpha3 = 0.2;   // translation variance per translation^2
  double alpha4 = 0.01;  // translation variance per rotation^2 [m^2/rad^2]
  double min_rot_sigma = 0.002;    // [rad] per step
  double min_trans_sigma = 0.002;  // [m] per step
};

// The camera motion and its covariance from one wheel-odometry step: odom_delta = base_link
// at t in base_link at t-1; base_to_cam = the left optical frame in base_link.
MotionEstimate wheelMotion(const Eigen::Isometry3d& odom_delta, const Eigen::Isometry3d& base_to_cam,
                           const WheelOdometryModel& model);

enum class MotionSourceKind { kFirst, kVisual, kFused, kWheel, kNone };
const char* motionSourceName(MotionSourceKind k);

struct MotionSourceParams {
  bool use_wheel = true;  // false: VO only (as a robot without wheel odometry)
  bool fuse = true;       // both valid: fuse; false: VO when it is valid, else the wheels
  // VO disagreeing with the wheel step by more than this squared Mahalanobis distance (over
  // both covariances, 6 dof) is rejected as an outlier (repetitive texture, a moving object);
  // 0 = never. 35 ~ chi2(6) at 1e-5.
  double gate_chi2 = 35.0;
  double vo_covariance_scale = 1.0;  // on Cov(VO) before fusing ((J^T J)^-1 is optimistic)
  size_t history = 256;              // frames whose poses are kept for keyframe re-matches
  WheelOdometryModel wheel;
};

struct SourcedMotion {
  MotionSourceKind source = MotionSourceKind::kNone;
  MotionEstimate motion;  // delta = camera now in the camera of the previous add(); ok() unless
                          // kNone / kFirst; motion.source = motionSourceName(source)
  std::string note;       // why VO was not used as is (empty when it was)
  bool ok() const { return motion.ok(); }
};

class MotionSource {
 public:
  explicit MotionSource(const MotionSourceParams& params = {},
                        const Eigen::Isometry3d& base_to_cam = Eigen::Isometry3d::Identity());
  const MotionSourceParams& params() const { return params_; }
  void setParams(const MotionSourceParams& p) { params_ = p; }
  void setBaseToCamera(const Eigen::Isometry3d& base_to_cam) { base_to_cam_ = base_to_cam; }
  const Eigen::Isometry3d& baseToCamera() const { return base_to_cam_; }

  // One frame. vo: the visual-odometry result for this frame (nullptr: none, e.g. no vo/odom
  // arrived); odom_base: odom -> base_link at the frame (nullptr: no wheel odometry).
  SourcedMotion add(double stamp, const MotionEstimate* vo, const Eigen::Isometry3d* odom_base);
  // Camera pose at the last add() in the camera frame of the first one (all sources chained).
  const Eigen::Isometry3d& pose() const { return pose_; }
  // Frames per source so far (motionSourceName -> count).
  const std::map<std::string, int>& counts() const { return counts_; }
  bool wheelSeen() const { return wheel_seen_; }
  void reset();

 private:
  MotionSourceParams params_;
  Eigen::Isometry3d base_to_cam_;
  bool started_ = false, have_odom_ = false, wheel_seen_ = false;
  Eigen::Isometry3d odom_prev_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  std::deque<std::pair<double, Eigen::Isometry3d>> history_;  // stamp -> pose
  std::map<std::string, int> counts_;
};

// Fuses two estimates of the same motion (information-weighted on [roll, pitch, yaw, x, y, z]);
// returns the squared Mahalanobis distance between them over Ca + Cb.
double fuseMotions(const Eigen::Isometry3d& a, const Matrix6d& Ca, const Eigen::Isometry3d& b,
                   const Matrix6d& Cb, Eigen::Isometry3d* fused, Matrix6d* fused_cov);

}  // namespace sigma
