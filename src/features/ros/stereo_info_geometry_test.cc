// The geometry of a raw camera_info pair follows the camera_info's own R and P (not a
// re-computed cv::stereoRectify): rectified pixels by projection for P of alpha 0, alpha 1, a
// scaled P and R with a common rotation about the baseline; matchStereoPair's feature pixels
// on the OpenCV chessboard pair map back onto raw SIFT keypoints through that P; and the
// rectified / forced / unusable cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/expect_error.h"
#include "common/ros/conversions.h"
#include "features/ros/camera_info_calibration.h"
#include "features/ros/stereo_info_geometry.h"
#include "features/sift_stereo_matcher.h"
#include "features/stereo_calibration.h"
#include "features/test_data.h"

namespace sigma {
namespace {

using sensor_msgs::CameraInfo;

Eigen::Matrix3d mat3(const boost::array<double, 9>& a) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = a[i];
  return m;
}

// P [X; 1] of a camera_info (rectified left-frame point X) in pixels.
cv::Point2d projectP(const CameraInfo& info, const Eigen::Vector3d& X) {
  const double* P = info.P.data();
  const double x = P[0] * X.x() + P[1] * X.y() + P[2] * X.z() + P[3];
  const double y = P[4] * X.x() + P[5] * X.y() + P[6] * X.z() + P[7];
  const double w = P[8] * X.x() + P[9] * X.y() + P[10] * X.z() + P[11];
  return {x / w, y / w};
}

struct Variant {
  const char* name;
  CameraInfo l, r;
};

// camera_calibration's alpha 0 and alpha 1, a scaled P and R turned about the baseline.
std::vector<Variant> variants(const StereoCalibration& c) {
  std::vector<Variant> v(4);
  v[0].name = "alpha 0";
  cameraInfoFromCalibration(c, 0.0, &v[0].l, &v[0].r);
  v[1].name = "alpha 1";
  cameraInfoFromCalibration(c, 1.0, &v[1].l, &v[1].r);
  v[2] = v[0];
  v[2].name = "scaled P (0.8 fx, cx + 12, cy - 7)";
  for (CameraInfo* i : {&v[2].l, &v[2].r}) {
    for (int k : {0, 3, 5}) i->P[k] *= 0.8;
    i->P[2] += 12;
    i->P[6] -= 7;
  }
  v[3] = v[0];
  v[3].name = "R turned 2 deg about the baseline";
  const Eigen::Matrix3d Rb = Eigen::AngleAxisd(2 * M_PI / 180, Eigen::Vector3d::UnitX()).matrix();
  for (CameraInfo* i : {&v[3].l, &v[3].r}) {
    const Eigen::Matrix3d R = Rb * mat3(i->R);
    for (int k = 0; k < 9; ++k) i->R[k] = R(k / 3, k % 3);
  }
  return v;
}

TEST(StereoInfoGeometry, RectifiedPixelsFollowTheCameraInfosRAndP) {
  const StereoCalibration c = handMadeRawCalibration(false);
  cv::Mat rvec;
  cv::Rodrigues(c.R, rvec);
  const std::vector<Variant> vs = variants(c);
  for (size_t k = 0; k < vs.size(); ++k) {
    const Variant& v = vs[k];
    SCOPED_TRACE(v.name);
    const StereoInfoGeometry g = stereoGeometryFromInfo(v.l, v.r);
    ASSERT_FALSE(g.rectified);
    ASSERT_TRUE(g.rectification);
    const StereoCamera want = rectifiedCameraFromInfo(v.l, v.r);
    EXPECT_EQ(g.camera.fx, want.fx);
    EXPECT_EQ(g.camera.fy, want.fy);
    EXPECT_EQ(g.camera.cx, want.cx);
    EXPECT_EQ(g.camera.cy, want.cy);
    EXPECT_NEAR(g.camera.baseline, want.baseline, 1e-15);
    EXPECT_EQ(g.rectification->camera().fx, want.fx);
    EXPECT_LT((g.R1 - mat3(v.l.R)).norm(), 1e-12);
    // The re-computed rectification (cv::stereoRectify, alpha 0) as the old nodelet had it.
    StereoCalibration calib;
    calibrationFromInfo(v.l, v.r, &calib);
    const StereoRectification recomputed(calib);
    double worst = 0, worst_old = 0;
    for (double x = -1.0; x <= 1.0; x += 0.25) {
      for (double y = -0.6; y <= 0.6; y += 0.3) {
        const Eigen::Vector3d X(x, y, 2.5 + x);  // raw left frame
        std::vector<cv::Point3d> obj = {cv::Point3d(X.x(), X.y(), X.z())};
        std::vector<cv::Point2d> pl, pr;
        cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K1, c.D1, pl);
        cv::projectPoints(obj, rvec, c.T, c.K2, c.D2, pr);
        const std::vector<cv::Point2f> raw_l = {cv::Point2f(pl[0].x, pl[0].y)},
                                       raw_r = {cv::Point2f(pr[0].x, pr[0].y)};
        const cv::Point2f rl = g.rectification->rectifyLeft(raw_l)[0];
        const cv::Point2f rr = g.rectification->rectifyRight(raw_r)[0];
        const Eigen::Vector3d q = g.R1 * X;  // rectified left frame
        const cv::Point2d el = projectP(v.l, q), er = projectP(v.r, q);
        worst = std::max({worst, std::hypot(rl.x - el.x, rl.y - el.y),
                          std::hypot(rr.x - er.x, rr.y - er.y)});
        const cv::Point2f ol = recomputed.rectifyLeft(raw_l)[0];
        worst_old = std::max(worst_old, std::hypot(ol.x - el.x, ol.y - el.y));
      }
    }
    std::printf("%-36s P fx %.1f cx %.1f cy %.1f: rectified pixels vs P [R1 X]: max %.5f px "
                "(re-computed alpha-0 rectification: %.2f px)\n", v.name, v.l.P[0], v.l.P[2],
                v.l.P[6], worst, worst_old);
    EXPECT_LT(worst, 1e-2);
    // The given P / R matter: only variant 0 (alpha 0) is what stereoRectify re-computes.
    if (k == 0) EXPECT_LT(worst_old, 0.05);
    else EXPECT_GT(worst_old, 1.0);
  }
}

// The raw image whose rectification (K, D, R, P of `info`) is `rect`: raw pixel x shows
// rect at undistortPoints(x) (the inverse of cv::initUndistortRectifyMap).
cv::Mat rawFromRectified(const cv::Mat& rect, const cv::Mat& K, const cv::Mat& D,
                         const CameraInfo& info) {
  cv::Mat R(3, 3, CV_64F), P(3, 4, CV_64F);
  for (int i = 0; i < 9; ++i) R.at<double>(i / 3, i % 3) = info.R[i];
  for (int i = 0; i < 12; ++i) P.at<double>(i / 4, i % 4) = info.P[i];
  std::vector<cv::Point2f> raw, out;
  for (int y = 0; y < rect.rows; ++y)
    for (int x = 0; x < rect.cols; ++x) raw.emplace_back(static_cast<float>(x), static_cast<float>(y));
  cv::undistortPoints(raw, out, K, D, R, P,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  cv::Mat mx(rect.size(), CV_32F), my(rect.size(), CV_32F);
  for (int y = 0; y < rect.rows; ++y)
    for (int x = 0; x < rect.cols; ++x) {
      mx.at<float>(y, x) = out[static_cast<size_t>(y) * rect.cols + x].x;
      my.at<float>(y, x) = out[static_cast<size_t>(y) * rect.cols + x].y;
    }
  cv::Mat img;
  cv::remap(rect, img, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return img;
}

// matchStereoPair (the nodelet's and the runners' path) on raw images made from OpenCV's
// rectified aloe pair (half size) with the hand-made calibration and the alpha-1 and the
// scaled P: every feature's rectified left pixel, taken back through P, R1^T, K1 and D1,
// lands on a raw SIFT keypoint of the left image.
TEST(StereoInfoGeometry, MatchedPixelsAreInTheGivenPsGeometry) {
  const std::string data = "/usr/share/doc/opencv-doc/examples/data/";
  cv::Mat aloe_l = cv::imread(data + "aloeL.jpg", cv::IMREAD_GRAYSCALE);
  cv::Mat aloe_r = cv::imread(data + "aloeR.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(aloe_l.empty());
  ASSERT_FALSE(aloe_r.empty());
  cv::resize(aloe_l, aloe_l, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::resize(aloe_r, aloe_r, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  StereoCalibration c = handMadeRawCalibration(false);
  c.size = aloe_l.size();
  c.K1.at<double>(0, 2) = c.K2.at<double>(0, 2) = 0.5 * c.size.width;
  c.K1.at<double>(1, 2) = c.K2.at<double>(1, 2) = 0.5 * c.size.height;
  SiftStereoParams p;
  p.max_disparity = 100;
  const SiftStereoMatcher matcher(p);
  const std::vector<Variant> vs = variants(c);
  for (int k : {1, 2}) {
    const Variant& v = vs[k];
    SCOPED_TRACE(v.name);
    const StereoInfoGeometry g = stereoGeometryFromInfo(v.l, v.r);
    const cv::Mat left = rawFromRectified(aloe_l, c.K1, c.D1, v.l);
    const cv::Mat right = rawFromRectified(aloe_r, c.K2, c.D2, v.r);
    std::vector<cv::KeyPoint> kps;
    cv::SIFT::create(0, 3, 0.01)->detect(left, kps);
    const StereoFrame frame = matchStereoPair(matcher, g, left, right);
    ASSERT_GE(frame.features.size(), 20u);
    const Eigen::Matrix3d Kp = [&] {
      Eigen::Matrix3d m;
      m << v.l.P[0], v.l.P[1], v.l.P[2], v.l.P[4], v.l.P[5], v.l.P[6], 0, 0, 1;
      return m;
    }();
    double worst = 0;
    for (const StereoFeature& f : frame.features) {
      const Eigen::Vector3d ray = g.R1.transpose() * Kp.inverse() * Eigen::Vector3d(f.u_left, f.v_left, 1);
      std::vector<cv::Point3d> obj = {cv::Point3d(ray.x(), ray.y(), ray.z())};
      std::vector<cv::Point2d> raw;
      cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K1, c.D1, raw);
      double best = 1e9;
      for (const cv::KeyPoint& kp : kps)
        best = std::min(best, std::hypot(kp.pt.x - raw[0].x, kp.pt.y - raw[0].y));
      worst = std::max(worst, best);
      // The 3D point is in the raw left frame: R1 P projects with P's camera to the pixel.
      double u, vv, d;
      ASSERT_TRUE(g.camera.project(g.R1 * f.P, &u, &vv, &d));
      EXPECT_NEAR(u, f.u_left, 1e-3);
      EXPECT_NEAR(vv, f.v_left, 1e-3);
    }
    std::printf("%s: %zu features, worst distance of a feature's raw pixel to a raw SIFT "
                "keypoint %.5f px\n", v.name, frame.features.size(), worst);
    EXPECT_LT(worst, 1e-2);
  }
}

TEST(StereoInfoGeometry, ModesAndErrors) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 1.0, 0.12);
  CameraInfo l, r;
  cameraInfoFromStereo(cam, &l, &r);
  const StereoInfoGeometry g = stereoGeometryFromInfo(l, r);
  EXPECT_TRUE(g.rectified);
  EXPECT_FALSE(g.rectification);
  EXPECT_EQ(g.camera.fx, cam.fx);
  EXPECT_EQ(g.R1, Eigen::Matrix3d::Identity());
  // Forced raw on a rectified pair: rectification with K = P, D = 0, R = I (identity maps).
  const StereoInfoGeometry f = stereoGeometryFromInfo(l, r, RectifiedMode::kUnrectified);
  EXPECT_FALSE(f.rectified);
  EXPECT_EQ(f.why_raw, "~rectified is false");
  const cv::Point2f q = f.rectification->rectifyLeft({cv::Point2f(31.5f, 200.25f)})[0];
  EXPECT_NEAR(q.x, 31.5, 1e-3);
  EXPECT_NEAR(q.y, 200.25, 1e-3);
  // Raw pair forced rectified: P only, R1 = I.
  CameraInfo rl, rr;
  cameraInfoFromCalibration(handMadeRawCalibration(false), 0.0, &rl, &rr);
  const StereoInfoGeometry t = stereoGeometryFromInfo(rl, rr, RectifiedMode::kRectified);
  EXPECT_TRUE(t.rectified);
  EXPECT_EQ(t.camera.fx, rl.P[0]);
  EXPECT_EQ(t.R1, Eigen::Matrix3d::Identity());
  // Unusable raw pairs: the reason, no fallback.
  CameraInfo bad = rl;
  bad.distortion_model = "equidistant";
  bad.header.frame_id = "cam_left";
  expectError([&] { stereoGeometryFromInfo(bad, rr); },
              "left camera_info (frame 'cam_left'): distortion_model 'equidistant' is not supported");
  const Eigen::Matrix3d Rt =  // a right R that does not rectify the pair with the left one
      Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).matrix() * mat3(rr.R);
  CameraInfo other = rr;
  other.P[0] += 3;
  expectError([&] { stereoGeometryFromInfo(rl, other); },
              "left and right rectified intrinsics differ: fx");
  StereoCalibration calib;
  calibrationFromInfo(rl, rr, &calib);
  cv::Mat R1(3, 3, CV_64F), R2(3, 3, CV_64F), P1(3, 4, CV_64F), P2(3, 4, CV_64F);
  for (int k = 0; k < 9; ++k) {
    R1.at<double>(k / 3, k % 3) = rl.R[k];
    R2.at<double>(k / 3, k % 3) = Rt(k / 3, k % 3);
  }
  for (int k = 0; k < 12; ++k) {
    P1.at<double>(k / 4, k % 4) = rl.P[k];
    P2.at<double>(k / 4, k % 4) = rr.P[k];
  }
  expectError([&] { StereoRectification x(calib, R1, R2, P1, P2); },
              "R1, R2, P1, P2 do not rectify the calibration's R, T");
}

}  // namespace
}  // namespace sigma
