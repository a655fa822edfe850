#include "camera/stereo_rectifier.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace sigma {

bool CameraCalibration::isRectified() const {
  for (double d : D)
    if (std::abs(d) > 1e-12) return false;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      if (std::abs(R(r, c) - (r == c ? 1.0 : 0.0)) > 1e-9) return false;
      if (std::abs(K(r, c) - P(r, c)) > 1e-6 * std::max(1.0, std::abs(K(r, c)))) return false;
    }
  return true;
}

CameraCalibration CameraCalibration::rectified() const {
  CameraCalibration c = *this;
  c.D.assign(5, 0.0);
  c.R = cv::Matx33d::eye();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.K(r, k) = P(r, k);
  return c;
}

struct StereoRectifier::Impl {
  cv::Size size[2];
  cv::Mat map1[2], map2[2];
};

StereoRectifier::StereoRectifier(const CameraCalibration& left, const CameraCalibration& right)
    : impl_(new Impl) {
  const CameraCalibration* cal[2] = {&left, &right};
  for (int s = 0; s < 2; ++s) {
    const CameraCalibration& c = *cal[s];
    const char* side = s == 0 ? "left" : "right";
    if (c.width <= 0 || c.height <= 0 || !(c.K(0, 0) > 0) || !(c.K(1, 1) > 0) ||
        !(c.P(0, 0) > 0) || !(c.P(1, 1) > 0)) {
      std::ostringstream m;
      m << side << " calibration cannot be rectified: size " << c.width << "x" << c.height
        << ", K fx=" << c.K(0, 0) << " fy=" << c.K(1, 1) << ", P fx=" << c.P(0, 0)
        << " fy=" << c.P(1, 1);
      throw std::runtime_error(m.str());
    }
    impl_->size[s] = cv::Size(c.width, c.height);
    const cv::Mat K(c.K), R(c.R), D = c.D.empty() ? cv::Mat() : cv::Mat(c.D).clone();
    const cv::Mat P = cv::Mat(c.P).colRange(0, 3).clone();
    cv::initUndistortRectifyMap(K, D, R, P, impl_->size[s], CV_32FC1, impl_->map1[s],
                                impl_->map2[s]);
  }
}

StereoRectifier::~StereoRectifier() = default;

void StereoRectifier::rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat* left_out,
                              cv::Mat* right_out) const {
  const cv::Mat* in[2] = {&left, &right};
  cv::Mat* out[2] = {left_out, right_out};
  for (int s = 0; s < 2; ++s) {
    if (in[s]->size() != impl_->size[s]) {
      std::ostringstream m;
      m << (s == 0 ? "left" : "right") << " image is " << in[s]->cols << "x" << in[s]->rows
        << ", its calibration is for " << impl_->size[s].width << "x" << impl_->size[s].height;
      throw std::runtime_error(m.str());
    }
    cv::remap(*in[s], *out[s], impl_->map1[s], impl_->map2[s], cv::INTER_LINEAR,
              cv::BORDER_CONSTANT);
  }
}

}  // namespace sigma
