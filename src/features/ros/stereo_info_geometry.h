// The stereo geometry of a camera_info pair, shared by every consumer of stereo images or
// features (sift_stereo, visual_odometry and sigma_slam nodelets; vo_offline, slam_offline,
// mcl_offline, mcl_build_truth_map): library sigma_features_info.
//
// Two kinds of pairs (features/ros/camera_info_calibration.h):
//   rectified  D zero, R identity, K = P: the images are rectified, pixels are P's pixels and
//              the left camera_info's frame is the rectified left optical frame.
//   raw        camera_calibration's raw pair (K, D raw, R = rectification rotation, P =
//              rectified projection): the images are distorted and unrectified. Rectified
//              pixels are P's pixels after R (image_geometry's convention, x_rect = R x_raw);
//              the left camera_info's frame (tf) is the *raw* left optical frame.
// In both cases StereoFeatures carry rectified pixels (u, v, disparity in P's geometry) and 3D
// points / covariances in the left camera_info's frame. Whoever projects points with the
// rectified camera (visual odometry) rotates them by R1 first (P_rect = R1 P) and expresses its
// motion back in the raw frame (T_raw = R1^T T_rect R1: VisualOdometry::setRectification);
// whoever uses rectified images (dense grid) rectifies the raw ones (rectifiedImages) and
// rotates what it triangulates from them into the raw frame (DenseMapper::setRectification).
#pragma once
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <sensor_msgs/CameraInfo.h>

#include "common/stereo_camera.h"
#include "common/stereo_frame.h"
#include "features/ros/camera_info_calibration.h"

namespace ros {
class NodeHandle;
}

namespace sigma {

class SiftStereoMatcher;     // features/sift_stereo_matcher.h
class StereoRectification;   // features/stereo_calibration.h
struct StereoMatchStats;     // features/sift_stereo_matcher.h

struct StereoInfoGeometry {
  bool rectified = true;  // false: raw images, rectify / matchUnrectified with `rectification`
  std::string why_raw;    // raw pairs: why the pair is not rectified (whyNotRectified)
  StereoCamera camera;    // rectified camera of P (both kinds): pixels of the features
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity();  // x_rect = R1 x_raw_left (left info's R)
  std::shared_ptr<const StereoRectification> rectification;  // raw pairs only (K, D, R, P)
};

// The geometry of a pair under ~rectified `mode`: kAuto decides by whyNotRectified; kRectified
// takes the images as rectified (P only: e.g. image_rect with the raw camera_info; R1 = I);
// kUnrectified always rectifies with K, D, R, P. Throws std::runtime_error with the reason
// (unusable raw calibration: calibrationFromInfo's message; inconsistent P:
// rectifiedCameraFromInfo's) -- there is no fallback from one kind to the other. A non-empty
// `where` (e.g. "bag x.bag, topics /l/camera_info and /r/camera_info") prefixes the message.
StereoInfoGeometry stereoGeometryFromInfo(const sensor_msgs::CameraInfo& left,
                                          const sensor_msgs::CameraInfo& right,
                                          RectifiedMode mode = RectifiedMode::kAuto,
                                          const std::string& where = "");

// Stereo features of one pair as sift_stereo publishes them: rectified pairs -> match();
// raw pairs -> matchUnrectified() with the geometry's rectification, points and covariances
// rotated into the raw left optical frame (rectifiedToRawLeft).
StereoFrame matchStereoPair(const SiftStereoMatcher& matcher, const StereoInfoGeometry& g,
                            const cv::Mat& left, const cv::Mat& right,
                            StereoMatchStats* stats = nullptr);

// Rectified images of a pair: the images themselves for rectified pairs (no copy), remapped
// with K, D, R, P for raw ones.
void rectifiedImages(const StereoInfoGeometry& g, const cv::Mat& left, const cv::Mat& right,
                     cv::Mat* left_rect, cv::Mat* right_rect);

// The ~rectified parameter of a nodelet ("auto" when unset; roslaunch's bool true/false and
// the strings "auto"/"true"/"false"). An invalid value: *error says why, kAuto is returned.
RectifiedMode rectifiedModeParam(const ros::NodeHandle& pnh, std::string* error);

}  // namespace sigma
