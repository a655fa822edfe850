// A raw (distorted, rotated) stereo pair of a known 3D point rendered as a Gaussian blob:
// after rectification the blob must sit where the rectified projection P R X predicts, on the
// same row in both images, with the disparity fx * baseline / z.
#include "camera/stereo_rectifier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <opencv2/calib3d.hpp>

namespace sigma {
namespace {

const int kW = 320, kH = 240;

// Renders a Gaussian blob (sigma 1.5 px) at sub-pixel position p.
cv::Mat blob(const cv::Point2d& p) {
  cv::Mat img(kH, kW, CV_8UC1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double r2 = (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y);
      img.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(250.0 * std::exp(-r2 / (2 * 1.5 * 1.5))));
    }
  return img;
}

cv::Point2d centroid(const cv::Mat& img) {
  double sx = 0, sy = 0, s = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double v = img.at<uint8_t>(y, x) > 10 ? img.at<uint8_t>(y, x) : 0;
      sx += v * x;
      sy += v * y;
      s += v;
    }
  return {sx / s, sy / s};
}

struct Rig {
  CameraCalibration left, right;
  cv::Matx33d R_l, R_r;  // raw camera -> rectified frame
  double baseline = 0.12;
};

// Two raw cameras with distortion; rectified frame rotated by R_l / R_r from the raw frames.
Rig makeRig() {
  Rig rig;
  const double f_rect = 250;
  cv::Matx34d P(f_rect, 0, 158, 0, 0, f_rect, 121, 0, 0, 0, 1, 0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), rig.R_l);
  cv::Rodrigues(cv::Vec3d(0.012, -0.015, -0.004), rig.R_r);
  rig.left.width = rig.right.width = kW;
  rig.left.height = rig.right.height = kH;
  rig.left.K = cv::Matx33d(262, 0, 161, 0, 263, 118, 0, 0, 1);
  rig.right.K = cv::Matx33d(259, 0, 157, 0, 260, 122, 0, 0, 1);
  rig.left.D = {-0.25, 0.08, 0.001, -0.0005, 0};
  rig.right.D = {-0.22, 0.06, -0.0008, 0.0004, 0};
  rig.left.R = rig.R_l;
  rig.right.R = rig.R_r;
  rig.left.P = P;
  P(0, 3) = -f_rect * rig.baseline;
  rig.right.P = P;
  return rig;
}

// Raw pixel of a point given in the rectified left frame, for side s.
cv::Point2d rawPixel(const Rig& rig, const cv::Vec3d& X_rect, int s) {
  cv::Vec3d Xs = X_rect;
  if (s == 1) Xs[0] -= rig.baseline;  // rectified right frame
  const cv::Matx33d& R = s == 0 ? rig.R_l : rig.R_r;
  const cv::Vec3d X_raw = R.t() * Xs;  // rectified = R * raw
  const CameraCalibration& c = s == 0 ? rig.left : rig.right;
  std::vector<cv::Point3d> in{cv::Point3d(X_raw[0], X_raw[1], X_raw[2])};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.K), cv::Mat(c.D), out);
  return out[0];
}

TEST(StereoRectifier, BlobLandsOnThePredictedRectifiedPixels) {
  const Rig rig = makeRig();
  EXPECT_FALSE(rig.left.isRectified());
  StereoRectifier rect(rig.left, rig.right);
  double worst = 0, worst_rect = 0;
  for (const cv::Vec3d& X : {cv::Vec3d(0.3, -0.2, 2.0), cv::Vec3d(-0.6, 0.35, 1.5),
                            cv::Vec3d(0.05, 0.02, 4.0)}) {
    const cv::Mat l = blob(rawPixel(rig, X, 0)), r = blob(rawPixel(rig, X, 1));
    cv::Mat lr, rr;
    rect.rectify(l, r, &lr, &rr);
    const double f = 250, u = f * X[0] / X[2] + 158, v = f * X[1] / X[2] + 121;
    const double d = f * rig.baseline / X[2];
    const cv::Point2d cl = centroid(lr), cr = centroid(rr);
    EXPECT_NEAR(cl.x, u, 0.15) << X;
    EXPECT_NEAR(cl.y, v, 0.15) << X;
    EXPECT_NEAR(cr.x, u - d, 0.15) << X;
    EXPECT_NEAR(cr.y, v, 0.15) << X;
    worst_rect = std::max({worst_rect, std::abs(cl.x - u), std::abs(cl.y - v),
                           std::abs(cr.x - (u - d)), std::abs(cr.y - v)});
    // Raw images are not rectified: the blob is far from the prediction before remapping.
    const cv::Point2d raw = centroid(l);
    worst = std::max(worst, std::hypot(raw.x - u, raw.y - v));
  }
  EXPECT_GT(worst, 3.0);
  std::cout << "rectified blob error max " << worst_rect << " px (raw offset max " << worst
            << " px)" << std::endl;
}

TEST(StereoRectifier, RectifiedCalibration) {
  const Rig rig = makeRig();
  const CameraCalibration r = rig.right.rectified();
  EXPECT_TRUE(r.isRectified());
  EXPECT_EQ(r.K(0, 0), 250);
  EXPECT_EQ(r.K(1, 2), 121);
  EXPECT_EQ(r.P(0, 3), -250 * 0.12);
  ASSERT_EQ(r.D.size(), 5u);
  EXPECT_EQ(r.D[0], 0);
}

TEST(StereoRectifier, BadInputsAreNamed) {
  Rig rig = makeRig();
  StereoRectifier rect(rig.left, rig.right);
  cv::Mat a(kH, kW, CV_8UC1, cv::Scalar(0)), b(kH, kW + 2, CV_8UC1), o1, o2;
  try {
    rect.rectify(a, b, &o1, &o2);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "right image is 322x240, its calibration is for 320x240");
  }
  rig.left.K(0, 0) = 0;
  try {
    StereoRectifier bad(rig.left, rig.right);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("left calibration cannot be rectified"), std::string::npos);
  }
}

}  // namespace
}  // namespace sigma
