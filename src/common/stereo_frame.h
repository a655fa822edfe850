// ROS-free types that flow between the front end (features/, odometry/) and the filters
// (slam/, mcl/). The ROS messages StereoFeatures / nav_msgs/Odometry mirror them
// (conversions in common/ros/conversions.h).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/pose.h"

namespace sigma {

// One stereo-matched, triangulated SIFT feature; the left image is the reference.
struct StereoFeature {
  float u_left = 0, v_left = 0, u_right = 0, v_right = 0;  // rectified pixels
  Eigen::Vector3d P = Eigen::Vector3d::Zero();             // left optical frame [m]
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();         // covariance of P [m^2]
  float scale = 0;                                         // SIFT size [px]
  float orientation = 0;                                   // SIFT angle [rad]
  std::array<uint8_t, 128> descriptor{};                   // SIFT descriptor 0..255
};

struct StereoFrame {
  double stamp = 0;  // [s]
  int left_keypoints = 0, right_keypoints = 0;
  std::vector<StereoFeature> features;
};

// Camera motion between two frames from visual odometry (thesis §5.4).
struct MotionEstimate {
  enum class Status { kOk, kTooFewMatches, kTooFewInliers, kDiverged, kNoPrevious };
  Status status = Status::kNoPrevious;
  std::string message;  // human-readable reason when status != kOk
  // Pose of the current camera (left optical frame) expressed in the previous camera frame.
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  // Covariance of delta's [roll, pitch, yaw, x, y, z] (see common/pose.h), (J^T J)^-1 scaled.
  Matrix6d covariance = Matrix6d::Identity();
  int matches = 0, inliers = 0;
  // Stamp of the frame `delta` is relative to: the previous frame, or (VisualOdometry::process
  // after a gap) the last good keyframe; odometry/motion_source.h turns it into a per-frame step.
  double reference_stamp = 0;
  // Which motion this is once odometry/motion_source.h chose: "visual", "wheel", "fused",
  // "none" (empty: straight from visual odometry).
  std::string source;
  bool ok() const { return status == Status::kOk; }
};

}  // namespace sigma
