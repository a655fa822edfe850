// Rectification of a calibrated raw stereo pair given as two camera_info-style calibrations
// (K, D, R, P per camera, as camera_calibration / camera_info_manager YAMLs hold them), so that
// the capture nodelet can publish rectified images with a rectified camera_info (ROS-free).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sigma {

struct CameraCalibration {
  int width = 0, height = 0;
  cv::Matx33d K = cv::Matx33d::eye();
  std::vector<double> D;                // plumb_bob: k1 k2 p1 p2 k3 (empty = none)
  cv::Matx33d R = cv::Matx33d::eye();   // rectification rotation
  cv::Matx34d P;                        // rectified projection (right: P(0,3) = -fx * baseline)

  // True when images in this calibration are already rectified (no distortion, R = I,
  // K equals the left 3x3 of P).
  bool isRectified() const;
  // The calibration of the rectified images: D = 0, R = I, K = P's left 3x3, P unchanged.
  CameraCalibration rectified() const;
};

class StereoRectifier {
 public:
  // Builds the remap tables. Throws std::runtime_error when a size or focal length is zero.
  StereoRectifier(const CameraCalibration& left, const CameraCalibration& right);
  ~StereoRectifier();

  // Raw -> rectified (bilinear). Throws std::runtime_error when an input has the wrong size.
  void rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat* left_out,
               cv::Mat* right_out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigma
