// Stereo calibration files, chessboard calibration and rectification (OpenCV calib3d).
//
// Calibration file (OpenCV FileStorage YAML/XML), either of:
//   raw pair:        image_width, image_height, K1, D1, K2, D2 (intrinsics, distortion),
//                    R, T (pose of the left camera in the right camera: x_r = R x_l + T,
//                    as cv::stereoCalibrate returns it)
//   rectified pair:  image_width, image_height, fx, fy, cx, cy, baseline [m]
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/stereo_camera.h"

namespace sigma {

struct StereoCalibration {
  bool rectified = false;  // true: only `rectified_camera` is meaningful
  StereoCamera rectified_camera;
  cv::Size size;
  cv::Mat K1, D1, K2, D2, R, T;  // CV_64F
  double rms = 0;                // reprojection RMS of the calibration [px], if known
};

// Throws std::runtime_error naming the file and the missing/invalid key.
StereoCalibration loadStereoCalibration(const std::string& path);
// Writes atomically (temp + rename). Throws std::runtime_error naming the file.
void saveStereoCalibration(const std::string& path, const StereoCalibration& calib);

// Calibrates a stereo pair from chessboard views (inner corners pattern, square size [m]).
// Views where the board is not found in both images are skipped; throws std::runtime_error
// when fewer than 3 views remain. `used_views` (optional) receives the indices used.
StereoCalibration calibrateStereoChessboard(const std::vector<cv::Mat>& lefts,
                                            const std::vector<cv::Mat>& rights,
                                            cv::Size pattern, double square_size,
                                            std::vector<int>* used_views = nullptr);
// Sub-pixel chessboard corners of one image; false when the board is not found.
bool findChessboard(const cv::Mat& image, cv::Size pattern, std::vector<cv::Point2f>* corners);

// Rectification of a raw (distorted, unrectified) calibrated pair.
class StereoRectification {
 public:
  // alpha as in cv::stereoRectify (0 = only valid pixels, -1 = OpenCV default).
  explicit StereoRectification(const StereoCalibration& calib, double alpha = 0);
  // A given rectification (e.g. a camera_info pair's R and P, image_geometry's convention):
  // R1, R2 (3x3: x_rect = R x_raw of each camera) and P1, P2 (3x4 rectified projections,
  // P2(0,3) = -fx' * baseline) instead of cv::stereoRectify's, for a raw calibration. The
  // rectified pixels then are exactly in P1/P2's geometry and camera() is P's camera. Throws
  // std::runtime_error when R1/R2 are not rotations, P1 and P2 differ in fx, fy, cx, cy or
  // skew, P1(0,3) != 0, the pair is vertical (P2(1,3) != 0) or the baseline is not > 0.
  StereoRectification(const StereoCalibration& calib, const cv::Mat& R1, const cv::Mat& R2,
                      const cv::Mat& P1, const cv::Mat& P2);

  const StereoCalibration& calibration() const { return calib_; }
  // The rectified camera (common intrinsics, baseline) of the rectified pixel coordinates.
  const StereoCamera& camera() const { return camera_; }
  // x_rect = R1 x_raw of the left camera (identity for an already rectified calibration).
  Eigen::Matrix3d leftRotation() const;
  // Raw pixels -> rectified pixels.
  std::vector<cv::Point2f> rectifyLeft(const std::vector<cv::Point2f>& raw) const;
  std::vector<cv::Point2f> rectifyRight(const std::vector<cv::Point2f>& raw) const;
  // Raw pixels -> undistorted pixels of the original (unrectified) camera matrices.
  std::vector<cv::Point2f> undistortLeft(const std::vector<cv::Point2f>& raw) const;
  std::vector<cv::Point2f> undistortRight(const std::vector<cv::Point2f>& raw) const;
  // Fundamental matrix between undistorted left and right pixels: x_r^T F x_l = 0.
  const Eigen::Matrix3d& fundamental() const { return F_; }
  // Distance [px] of undistorted right pixel xr to the epipolar line of undistorted left xl.
  double epipolarDistance(const cv::Point2f& xl, const cv::Point2f& xr) const;
  // Remaps both images into the rectified geometry.
  void rectifyImages(const cv::Mat& left, const cv::Mat& right, cv::Mat* left_rect,
                     cv::Mat* right_rect) const;

 private:
  StereoCalibration calib_;
  StereoCamera camera_;
  cv::Mat R1_, R2_, P1_, P2_;
  cv::Mat map1x_, map1y_, map2x_, map2y_;
  Eigen::Matrix3d F_;

  void setCameraFromProjections();  // camera_ from P1_, P2_ (throws: vertical, baseline <= 0)
  void initMaps();  // remap tables and F_ from calib_, R1_, R2_, P1_, P2_
};

}  // namespace sigma
