#include "features/ros/camera_info_calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>
#include <opencv2/calib3d.hpp>

#include "common/ros/conversions.h"
#include "features/stereo_calibration.h"

namespace sigma {
namespace {

using sensor_msgs::CameraInfo;

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

std::string describe(const CameraInfo& info, const char* side) {
  std::ostringstream s;
  s << side << " camera_info";
  if (!info.header.frame_id.empty()) s << " (frame '" << info.header.frame_id << "')";
  return s.str();
}

Eigen::Matrix3d mat3(const boost::array<double, 9>& a) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a[3 * r + c];
  return m;
}

cv::Mat cvMat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

Eigen::Matrix3d eigen3(const cv::Mat& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m.at<double>(r, c);
  return e;
}

// One side on its own: what the raw path needs from it.
void checkRawSide(const CameraInfo& info, const char* side) {
  const std::string who = describe(info, side);
  const std::string& model = info.distortion_model;
  const bool zero_d = std::all_of(info.D.begin(), info.D.end(), [](double d) { return d == 0; });
  if (model == "plumb_bob") {
    if (!info.D.empty() && info.D.size() != 5)
      throw std::runtime_error(who + ": distortion_model plumb_bob needs 5 coefficients D, has " +
                               std::to_string(info.D.size()));
  } else if (model == "rational_polynomial") {
    if (!info.D.empty() && info.D.size() != 8)
      throw std::runtime_error(who + ": distortion_model rational_polynomial needs 8 "
                               "coefficients D, has " + std::to_string(info.D.size()));
  } else if (!(model.empty() && zero_d)) {
    throw std::runtime_error(who + ": distortion_model '" + model +
                             "' is not supported (only plumb_bob and rational_polynomial)");
  }
  if (!(info.K[0] > 0) || !(info.K[4] > 0) || info.K[8] != 1.0) {
    std::ostringstream s;
    s << who << ": camera matrix K has fx=" << info.K[0] << " fy=" << info.K[4]
      << " K[8]=" << info.K[8] << " (fx, fy must be > 0, K[8] = 1; is the camera calibrated?)";
    throw std::runtime_error(s.str());
  }
  if (!(info.P[0] > 0) || !(info.P[5] > 0)) {
    std::ostringstream s;
    s << who << ": projection matrix P has fx=" << info.P[0] << " fy=" << info.P[5]
      << " (must be > 0)";
    throw std::runtime_error(s.str());
  }
  const Eigen::Matrix3d R = mat3(info.R);
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (!(orth < 1e-6) || !(R.determinant() > 0)) {
    std::ostringstream s;
    s << who << ": rectification matrix R is not a rotation (|R^T R - I| = " << orth
      << ", det = " << R.determinant() << ")";
    throw std::runtime_error(s.str());
  }
}

}  // namespace

RectifiedMode parseRectifiedMode(const std::string& text) {
  if (text == "auto") return RectifiedMode::kAuto;
  if (text == "true") return RectifiedMode::kRectified;
  if (text == "false") return RectifiedMode::kUnrectified;
  throw std::invalid_argument("rectified must be \"auto\", \"true\" or \"false\", not \"" + text +
                              "\"");
}

std::string whyNotRectified(const CameraInfo& left, const CameraInfo& right) {
  std::ostringstream s;
  for (int side = 0; side < 2; ++side) {
    const CameraInfo& info = side == 0 ? left : right;
    const std::string who = describe(info, side == 0 ? "left" : "right");
    for (size_t i = 0; i < info.D.size(); ++i) {
      if (info.D[i] != 0) {
        s << who << " D[" << i << "] = " << info.D[i] << " is not zero";
        return s.str();
      }
    }
    for (int i = 0; i < 9; ++i) {
      if (!same(info.R[i], i % 4 == 0 ? 1.0 : 0.0)) {
        s << who << " R is not the identity (R[" << i << "] = " << info.R[i] << ")";
        return s.str();
      }
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        if (!same(info.K[3 * r + c], info.P[4 * r + c])) {
          s << who << " K[" << 3 * r + c << "] = " << info.K[3 * r + c] << " differs from P["
            << 4 * r + c << "] = " << info.P[4 * r + c];
          return s.str();
        }
      }
    }
    if (info.P[7] != 0) {
      s << who << " P[7] = " << info.P[7] << " is not zero (vertical offset)";
      return s.str();
    }
  }
  if (left.P[3] != 0) {
    s << describe(left, "left") << " P[3] = " << left.P[3] << " is not zero";
    return s.str();
  }
  static const char* kNames[] = {"fx", "", "cx", "", "", "fy", "cy"};
  for (int i : {0, 2, 5, 6}) {
    if (!same(left.P[i], right.P[i])) {
      s << "left and right P differ in " << kNames[i] << ": " << left.P[i] << " vs " << right.P[i];
      return s.str();
    }
  }
  if (!(right.P[3] < 0)) {
    s << describe(right, "right") << " P[3] = " << right.P[3] << " is not -fx * baseline < 0";
    return s.str();
  }
  return "";
}

StereoCamera rectifiedCameraFromInfo(const CameraInfo& left, const CameraInfo& right) {
  return stereoCameraFromProjection(left, right);
}

void calibrationFromInfo(const CameraInfo& left, const CameraInfo& right,
                         StereoCalibration* out) {
  checkRawSide(left, "left");
  checkRawSide(right, "right");
  if (left.width == 0 || left.height == 0 || left.width != right.width ||
      left.height != right.height) {
    std::ostringstream s;
    s << "camera_info sizes " << left.width << "x" << left.height << " (left) / " << right.width
      << "x" << right.height << " (right) must be equal and non-zero";
    throw std::runtime_error(s.str());
  }
  if (std::abs(right.P[7]) > 1e-9 * std::abs(right.P[3]) + 1e-12)
    throw std::runtime_error(describe(right, "right") + ": P[7] = " + std::to_string(right.P[7]) +
                             " (vertical stereo pairs are not supported)");
  // Baseline of the rectified pair: right P[3] = -fx' B (+ the left's P[3], normally 0).
  const double B = -(right.P[3] / right.P[0] - left.P[3] / left.P[0]);
  if (!(B > 0)) {
    std::ostringstream s;
    s << describe(right, "right") << ": P[3] = " << right.P[3]
      << " gives no positive baseline (expected P[3] = -fx * baseline < 0)";
    throw std::runtime_error(s.str());
  }
  StereoCalibration c;
  c.rectified = false;
  c.size = cv::Size(static_cast<int>(left.width), static_cast<int>(left.height));
  auto intrinsics = [](const CameraInfo& info, cv::Mat* K, cv::Mat* D) {
    *K = cvMat(mat3(info.K));
    const size_t n = info.D.empty() ? 5 : info.D.size();
    *D = cv::Mat::zeros(1, static_cast<int>(n), CV_64F);
    for (size_t i = 0; i < info.D.size(); ++i) D->at<double>(0, static_cast<int>(i)) = info.D[i];
  };
  intrinsics(left, &c.K1, &c.D1);
  intrinsics(right, &c.K2, &c.D2);
  const Eigen::Matrix3d R1 = mat3(left.R), R2 = mat3(right.R);
  const Eigen::Matrix3d R = R2.transpose() * R1;
  const Eigen::Vector3d T = -R2.transpose() * Eigen::Vector3d(B, 0, 0);
  c.R = cvMat(R);
  c.T = cvMat(T);
  *out = c;
}

void cameraInfoFromCalibration(const StereoCalibration& calib, double alpha, CameraInfo* left,
                               CameraInfo* right) {
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(calib.K1, calib.D1, calib.K2, calib.D2, calib.size, calib.R, calib.T, R1, R2,
                    P1, P2, Q, cv::CALIB_ZERO_DISPARITY, alpha, calib.size);
  for (int side = 0; side < 2; ++side) {
    CameraInfo& info = side == 0 ? *left : *right;
    const cv::Mat& K = side == 0 ? calib.K1 : calib.K2;
    const cv::Mat& D = side == 0 ? calib.D1 : calib.D2;
    const cv::Mat& Rr = side == 0 ? R1 : R2;
    const cv::Mat& P = side == 0 ? P1 : P2;
    info.width = static_cast<uint32_t>(calib.size.width);
    info.height = static_cast<uint32_t>(calib.size.height);
    const int n = static_cast<int>(D.total());
    info.distortion_model = n == 8 ? "rational_polynomial" : "plumb_bob";
    info.D.assign(n == 8 ? 8 : 5, 0.0);
    for (int i = 0; i < std::min(n, static_cast<int>(info.D.size())); ++i)
      info.D[i] = D.at<double>(i);
    for (int i = 0; i < 9; ++i) {
      info.K[i] = K.at<double>(i / 3, i % 3);
      info.R[i] = Rr.at<double>(i / 3, i % 3);
    }
    for (int i = 0; i < 12; ++i) info.P[i] = P.at<double>(i / 4, i % 4);
  }
}

Eigen::Matrix3d leftRectificationRotation(const StereoCalibration& calib) {
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(calib.K1, calib.D1, calib.K2, calib.D2, calib.size, calib.R, calib.T, R1, R2,
                    P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0, calib.size);
  return eigen3(R1);
}

void rectifiedToRawLeft(const Eigen::Matrix3d& R1, StereoFrame* frame) {
  const Eigen::Matrix3d Rt = R1.transpose();
  for (StereoFeature& f : frame->features) {
    f.P = Rt * f.P;
    const Eigen::Matrix3d C = Rt * f.C * R1;
    f.C = 0.5 * (C + C.transpose());
  }
}

bool sameCalibration(const CameraInfo& a, const CameraInfo& b) {
  return a.width == b.width && a.height == b.height && a.distortion_model == b.distortion_model &&
         a.D == b.D && a.K == b.K && a.R == b.R && a.P == b.P;
}

}  // namespace sigma
