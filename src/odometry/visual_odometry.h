// Stereo SIFT visual odometry (thesis §5.4, DIGEST §6.4): frame-to-frame descriptor matches
// through a kd-tree (common/descriptor_index.h), the normalised 8-point essential matrix in
// RANSAC for outlier removal and a rotation guess (translation guess T~ = 0, as the thesis),
// then Levenberg-Marquardt on the reprojection error of the 3D points (Ceres, Huber loss) and
// the 6x6 covariance of the result. ROS-free; deterministic for a given seed.
#pragma once
#include <vector>

#include "common/stereo_camera.h"
#include "common/stage_timer.h"
#include "common/stereo_frame.h"
#include "odometry/essential_ransac.h"
#include "odometry/pose_refiner.h"

namespace sigma {

struct VisualOdometryParams {
  // --- frame-to-frame correspondences ---
  float match_ratio = 0.8f;            // Lowe ratio of the kd-tree matches
  float max_descriptor_distance = 0;   // absolute L2 cap (0 = off)
  bool mutual = true;                  // mutual best matches only
  double max_depth = 0;                // ignore features farther than this [m] (0 = off)
  // --- linear step ---
  bool essential_init = true;  // thesis σMCL: E-RANSAC outliers + rotation guess;
                               // false = σSLAM: LM from zero motion, no E step
  EssentialRansacParams essential{};   // threshold_px, iterations, seed (focal set from cam)
  // --- nonlinear step ---
  PoseRefinerParams refiner{};
  double inlier_px = 2.0;      // after LM, a correspondence is an inlier if every
                               // reprojection error is below this [px]; LM is re-run on them
  // --- acceptance ---
  int min_matches = 12;        // fewer descriptor matches -> kTooFewMatches
  int min_inliers = 10;        // fewer final inliers -> kTooFewInliers
  // Plausibility from the platform: a motion is implausible (kDiverged) when it is faster
  // than the platform can move over the frames' interval dt (stamps; 1 / frame_rate when the
  // stamps do not increase): |t| > max_speed * dt or rotation > max_angular_speed * dt.
  // Defaults keep the historical 1 m / 0.6 rad per frame at 15 Hz; platform files set real
  // values (params/visual_odometry.yaml, params/kitti.yaml).
  double frame_rate = 15.0;        // nominal camera rate [Hz]
  double max_speed = 15.0;         // fastest the camera moves [m/s]
  double max_angular_speed = 9.0;  // fastest the camera turns [rad/s]
  double max_translation = 0;      // > 0: fixed per-frame limit instead [m]
  double max_rotation = 0;         // > 0: fixed per-frame limit instead [rad]
  // --- gaps (process()) ---
  // After a failure the last good frame stays the keyframe for up to this many failed frames:
  // each new frame is matched against it first (a short gap costs no drift), then against the
  // latest frame with features (the chain restarts there). 0 = the previous behaviour (the
  // keyframe is replaced by the first failed frame with enough features).
  int max_gap_frames = 30;
};

// The per-frame translation [m] and rotation [rad] limits between frames stamped t_prev, t_cur.
void plausibleMotionLimits(const VisualOdometryParams& p, double t_prev, double t_cur,
                           double* max_translation, double* max_rotation);

class VisualOdometry {
 public:
  explicit VisualOdometry(const StereoCamera& cam, const VisualOdometryParams& params = {});

  const VisualOdometryParams& params() const { return params_; }
  void setParams(const VisualOdometryParams& params) { params_ = params; }
  const StereoCamera& camera() const { return cam_; }
  void setCamera(const StereoCamera& cam) { cam_ = cam; }
  // Raw cameras (features/ros/stereo_info_geometry.h): the features' pixels are rectified
  // pixels of camera() but their 3D points are in the raw left optical frame, x_rect = R1 x_raw.
  // estimate() then rotates the points into the rectified frame (P_rect = R1 P) for the
  // reprojection and returns delta, its covariance and (process) pose() in the raw left frame:
  // T_raw = R1^T T_rect R1 (motionInOtherFrame). Identity (default): rectified cameras.
  void setRectification(const Eigen::Matrix3d& R1) { R1_ = R1; }
  const Eigen::Matrix3d& rectification() const { return R1_; }

  // Motion of `cur` relative to `prev` (delta = current camera pose in the previous camera
  // frame). Stateless.
  MotionEstimate estimate(const StereoFrame& prev, const StereoFrame& cur) const;

  // Stateful use: the motion since the reference frame (MotionEstimate::reference_stamp): the
  // last accepted frame (keyframe) or, when that no longer matches during a gap, the latest
  // failed frame with >= min_matches features (the chain restarts; pose() then loses the
  // motion of the gap, which odometry/motion_source.h bridges with wheel odometry). The first
  // call returns kNoPrevious. After max_gap_frames failures the keyframe is given up.
  MotionEstimate process(const StereoFrame& frame);
  // Failed frames since the last accepted one.
  int gapFrames() const { return gap_; }
  // Accumulated pose of the current camera in the first camera's frame.
  const Eigen::Isometry3d& pose() const { return pose_; }
  void reset();
  // Benches: wall time of the stages of estimate() ("frame_match": descriptor index and
  // mutual matching; "vo_solve": essential RANSAC, LM refinement, checks) added to *times
  // (nullptr = off, the default). The caller keeps *times alive.
  void setStageTimes(StageTimes* times) { times_ = times; }

 private:
  StageTimes* times_ = nullptr;
  StereoCamera cam_;
  Eigen::Matrix3d R1_ = Eigen::Matrix3d::Identity();
  VisualOdometryParams params_;
  bool has_prev_ = false, has_recent_ = false;
  StereoFrame prev_;    // keyframe: the last accepted frame
  StereoFrame recent_;  // during a gap: the latest failed frame with enough features
  int gap_ = 0;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_delta_ = Eigen::Isometry3d::Identity();
};

const char* statusName(MotionEstimate::Status s);

// A motion in frame A expressed in frame B, x_A = R x_B: delta_B = R^T delta_A R, and the
// covariance of its [roll, pitch, yaw, x, y, z] through the first-order Jacobian of that map.
void motionInOtherFrame(const Eigen::Matrix3d& R, Eigen::Isometry3d* delta, Matrix6d* covariance);

}  // namespace sigma
