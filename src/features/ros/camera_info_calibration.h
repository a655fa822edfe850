// camera_info pair -> the stereo geometry of the sift_stereo nodelet: either a rectified
// StereoCamera (the images already are rectified) or a raw StereoCalibration (K1, D1, K2, D2,
// R, T of features/stereo_calibration.h) for sigma::SiftStereoMatcher::matchUnrectified.
//
// A camera_info pair as camera_calibration writes it for a raw (distorted) stereo camera:
//   K, D (distortion_model plumb_bob: 5 / rational_polynomial: 8 coefficients) of the raw
//   image, R = rectification rotation (x_rect = R x_raw), P = rectified projection shared by
//   both sides, right P[3] = -fx' * B. The relative pose of the raw cameras then is
//     x_r = R_lr x_l + T_lr,  R_lr = R2^T R1,  T_lr = -R2^T (B, 0, 0)^T
//   (x_rect_r = x_rect_l - (B, 0, 0)^T in the rectified frames, OpenCV stereoCalibrate
//   convention of StereoCalibration::R/T).
#pragma once
#include <string>

#include <Eigen/Core>
#include <sensor_msgs/CameraInfo.h>

#include "common/stereo_camera.h"
#include "common/stereo_frame.h"

namespace sigma {

struct StereoCalibration;  // features/stereo_calibration.h

// ~rectified parameter of the nodelet.
enum class RectifiedMode { kAuto, kRectified, kUnrectified };
// "auto", "true" (rectified), "false" (unrectified); throws std::invalid_argument otherwise.
RectifiedMode parseRectifiedMode(const std::string& text);

// Empty when the pair describes already rectified images: D empty or all zero, R identity,
// K equal to P's left 3x3 block, both P share fx, fy, cx, cy, left P[3] = P[7] = 0, right
// P[7] = 0 and right P[3] = -fx * B with B > 0. Otherwise the first reason it is not, e.g.
// "left camera_info D[0] = -0.28 is not zero".
std::string whyNotRectified(const sensor_msgs::CameraInfo& left,
                            const sensor_msgs::CameraInfo& right);
inline bool isRectifiedPair(const sensor_msgs::CameraInfo& left,
                            const sensor_msgs::CameraInfo& right) {
  return whyNotRectified(left, right).empty();
}

// The rectified camera of P alone (fx, fy, cx, cy, baseline), ignoring K, D and R: for images
// that are rectified whatever the camera_info's D says (e.g. image_rect with the raw info).
// Throws std::runtime_error (common/ros/conversions.h stereoCameraFromProjection).
StereoCamera rectifiedCameraFromInfo(const sensor_msgs::CameraInfo& left,
                                     const sensor_msgs::CameraInfo& right);

// The raw calibration of the pair (see the top of this file) into *out. Throws
// std::runtime_error naming the side, its frame and what is wrong: unsupported
// distortion_model (only plumb_bob / rational_polynomial, or none with zero D), wrong number
// of D coefficients, non-positive K focal lengths, R not a rotation, sizes differ, vertical
// (right P[7] != 0) or non-positive baseline.
void calibrationFromInfo(const sensor_msgs::CameraInfo& left,
                         const sensor_msgs::CameraInfo& right, StereoCalibration* out);

// The inverse, as camera_calibration writes it: K, D from K1/D1 and K2/D2, R1/R2 and P1/P2
// of cv::stereoRectify(CALIB_ZERO_DISPARITY, alpha). distortion_model plumb_bob for 5
// coefficients (or fewer, zero-padded), rational_polynomial for 8.
void cameraInfoFromCalibration(const StereoCalibration& calib, double alpha,
                               sensor_msgs::CameraInfo* left, sensor_msgs::CameraInfo* right);

// R1 of cv::stereoRectify for the calibration (as StereoRectification(calib, alpha) computes
// it): x_rect_left = R1 x_raw_left. Independent of alpha. The nodelets and runners use the
// camera_info's own R instead (features/ros/stereo_info_geometry.h).
Eigen::Matrix3d leftRectificationRotation(const StereoCalibration& calib);

// Expresses every point and covariance of `frame` (in the rectified left frame, as
// matchUnrectified returns them) in the raw left optical frame: P <- R1^T P,
// C <- R1^T C R1. Pixels stay in the rectified geometry.
void rectifiedToRawLeft(const Eigen::Matrix3d& R1, StereoFrame* frame);

// True when the two camera_infos describe the same calibration (size, model, D, K, R, P):
// the nodelet rebuilds its StereoRectification only when this changes.
bool sameCalibration(const sensor_msgs::CameraInfo& a, const sensor_msgs::CameraInfo& b);

}  // namespace sigma
