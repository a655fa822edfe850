// Test support for the features tests: the OpenCV sample images of Debian's opencv-doc
// (graf1/graf3 + H1to3p, aloe, the chessboard stereo pairs left01..14 / right01..14), their
// chessboard calibration, and a hand-made raw calibration.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "features/stereo_calibration.h"

namespace sigma {

inline const std::string kOpenCvData = "/usr/share/doc/opencv-doc/examples/data/";
inline const cv::Size kChessboardPattern(9, 6);  // inner corners of the sample board
constexpr double kChessboardSquare = 0.025;      // [m], nominal (only scales the baseline)

struct ChessboardViews {
  std::vector<cv::Mat> left, right;  // grey
  std::vector<std::string> names;    // left file names
};

// The chessboard pairs that exist (left10/right10 are not shipped), loaded once.
inline const ChessboardViews& chessboardViews() {
  static const ChessboardViews v = [] {
    ChessboardViews out;
    for (int i = 1; i <= 14; ++i) {
      char l[32], r[32];
      std::snprintf(l, sizeof l, "left%02d.jpg", i);
      std::snprintf(r, sizeof r, "right%02d.jpg", i);
      cv::Mat a = cv::imread(kOpenCvData + l, cv::IMREAD_GRAYSCALE);
      cv::Mat b = cv::imread(kOpenCvData + r, cv::IMREAD_GRAYSCALE);
      if (a.empty() || b.empty()) continue;
      out.left.push_back(a);
      out.right.push_back(b);
      out.names.push_back(l);
    }
    return out;
  }();
  return v;
}

// calibrateStereoChessboard of those pairs, computed once.
inline const StereoCalibration& chessboardCalibration() {
  static const StereoCalibration c = [] {
    const ChessboardViews& v = chessboardViews();
    return calibrateStereoChessboard(v.left, v.right, kChessboardPattern, kChessboardSquare);
  }();
  return c;
}

// A hand-made raw pair, 640x480: distortion with 8 (rational_polynomial) or 5 (plumb_bob)
// coefficients, ~3.6 deg toe-in and an off-axis 0.12 m baseline.
inline StereoCalibration handMadeRawCalibration(bool rational) {
  StereoCalibration c;
  c.size = cv::Size(640, 480);
  c.K1 = (cv::Mat_<double>(3, 3) << 500, 0, 322, 0, 505, 236, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 510, 0, 315, 0, 512, 244, 0, 0, 1);
  if (rational) {
    c.D1 = (cv::Mat_<double>(1, 8) << -0.2, 0.05, 0.001, -0.0005, 0.01, 0.02, -0.01, 0.003);
    c.D2 = (cv::Mat_<double>(1, 8) << -0.18, 0.04, -0.001, 0.0004, 0.0, 0.01, 0.0, 0.001);
  } else {
    c.D1 = (cv::Mat_<double>(1, 5) << -0.2, 0.05, 0.001, -0.0005, 0.0);
    c.D2 = (cv::Mat_<double>(1, 5) << -0.18, 0.04, -0.001, 0.0004, 0.0);
  }
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << 0.01, -0.06, 0.02);
  cv::Rodrigues(rvec, c.R);
  c.T = (cv::Mat_<double>(3, 1) << -0.12, 0.004, -0.006);
  return c;
}

}  // namespace sigma
