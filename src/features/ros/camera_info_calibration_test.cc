// camera_info pair <-> raw stereo calibration (features/ros/camera_info_calibration.h): the
// round trip through cv::stereoRectify as camera_calibration writes it, the sign conventions
// checked by projecting points, the rectified-pair detection, the named errors, and the
// unrectified matches of the OpenCV chessboard pair expressed in the raw left frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/expect_error.h"
#include "common/ros/conversions.h"
#include "features/ros/camera_info_calibration.h"
#include "features/sift_stereo_matcher.h"
#include "features/stereo_calibration.h"
#include "features/test_data.h"

namespace sigma {
namespace {

using sensor_msgs::CameraInfo;

void expectSameCalibration(const StereoCalibration& a, const StereoCalibration& b) {
  EXPECT_EQ(a.size, b.size);
  EXPECT_LT(cv::norm(a.K1 - b.K1), 1e-9);
  EXPECT_LT(cv::norm(a.K2 - b.K2), 1e-9);
  ASSERT_EQ(a.D1.total(), b.D1.total());
  ASSERT_EQ(a.D2.total(), b.D2.total());
  EXPECT_LT(cv::norm(a.D1.reshape(1, 1) - b.D1.reshape(1, 1)), 1e-9);
  EXPECT_LT(cv::norm(a.D2.reshape(1, 1) - b.D2.reshape(1, 1)), 1e-9);
  EXPECT_LT(cv::norm(a.R - b.R), 1e-9) << "R\n" << a.R << "\nvs\n" << b.R;
  EXPECT_LT(cv::norm(a.T.reshape(1, 3) - b.T.reshape(1, 3)), 1e-9) << a.T << " vs " << b.T;
}

TEST(CameraInfoCalibration, RoundTripThroughStereoRectify) {
  const StereoCalibration chess = chessboardCalibration();
  for (const StereoCalibration& c : {chess, handMadeRawCalibration(true)}) {
    CameraInfo l, r;
    cameraInfoFromCalibration(c, 0.0, &l, &r);
    l.header.frame_id = "left_optical";
    // What camera_calibration writes: raw K/D, R = rectification, shared rectified P.
    EXPECT_EQ(l.distortion_model, c.D1.total() == 8 ? "rational_polynomial" : "plumb_bob");
    EXPECT_DOUBLE_EQ(l.P[0], r.P[0]);
    EXPECT_DOUBLE_EQ(l.P[2], r.P[2]);
    EXPECT_DOUBLE_EQ(l.P[6], r.P[6]);
    EXPECT_EQ(l.P[3], 0.0);
    EXPECT_NEAR(r.P[3], -r.P[0] * cv::norm(c.T), 1e-9 * r.P[0]);
    const std::string why = whyNotRectified(l, r);
    EXPECT_NE(why.find("left camera_info (frame 'left_optical') D[0]"), std::string::npos) << why;
    StereoCalibration back;
    calibrationFromInfo(l, r, &back);
    EXPECT_FALSE(back.rectified);
    expectSameCalibration(c, back);
    // R1 of the rectification is the left camera_info's R.
    const Eigen::Matrix3d R1 = leftRectificationRotation(back);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(R1(i / 3, i % 3), l.R[i], 1e-12);
  }
}

// The conventions by projecting points: x_r = R x_l + T for the raw pair, P1 [R1 x_l; 1] and
// P2 [R1 x_l; 1] for the rectified pixels, the StereoRectification's rectified pixels, and
// triangulation + rectifiedToRawLeft recovering the raw-left point.
TEST(CameraInfoCalibration, SignConventionsByProjection) {
  const StereoCalibration c = handMadeRawCalibration(true);
  CameraInfo li, ri;
  cameraInfoFromCalibration(c, 0.0, &li, &ri);
  StereoCalibration back;
  calibrationFromInfo(li, ri, &back);
  const StereoRectification rect(back);
  const Eigen::Matrix3d R1 = leftRectificationRotation(back);
  Eigen::Matrix3d R2, R;
  Eigen::Vector3d T;
  for (int i = 0; i < 9; ++i) {
    R2(i / 3, i % 3) = ri.R[i];
    R(i / 3, i % 3) = back.R.at<double>(i / 3, i % 3);
  }
  for (int i = 0; i < 3; ++i) T(i) = back.T.at<double>(i);
  const double B = -ri.P[3] / ri.P[0];
  const StereoCamera& cam = rect.camera();
  EXPECT_NEAR(cam.fx, li.P[0], 1e-9);
  EXPECT_NEAR(cam.baseline, B, 1e-12);
  std::vector<StereoFeature> feats;
  const std::vector<Eigen::Vector3d> points = {
      {0.1, -0.05, 1.0}, {-0.4, 0.2, 2.5}, {0.6, 0.3, 4.0}, {0.0, 0.0, 0.8}};
  for (const Eigen::Vector3d& X : points) {
    // Rectified right frame = rectified left frame shifted by -B along x.
    const Eigen::Vector3d xr_rect = R2 * (R * X + T);
    EXPECT_LT((xr_rect - (R1 * X - Eigen::Vector3d(B, 0, 0))).norm(), 1e-12);
    // Raw pixels of the point, then the rectification of the nodelet's StereoRectification.
    std::vector<cv::Point3d> obj = {cv::Point3d(X.x(), X.y(), X.z())};
    std::vector<cv::Point2d> pl, pr;
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K1, c.D1, pl);
    cv::Mat rvec;
    cv::Rodrigues(c.R, rvec);
    cv::projectPoints(obj, rvec, c.T, c.K2, c.D2, pr);
    const auto rl = rect.rectifyLeft({cv::Point2f(pl[0].x, pl[0].y)});
    const auto rr = rect.rectifyRight({cv::Point2f(pr[0].x, pr[0].y)});
    const Eigen::Vector3d q = R1 * X;
    double u, v, d;
    ASSERT_TRUE(cam.project(q, &u, &v, &d));
    EXPECT_NEAR(rl[0].x, u, 2e-3);
    EXPECT_NEAR(rl[0].y, v, 2e-3);
    EXPECT_NEAR(rr[0].x, u - d, 2e-3);
    EXPECT_NEAR(rr[0].y, v, 2e-3);
    StereoFeature f;
    f.P = cam.triangulate(rl[0].x, rl[0].y, rl[0].x - rr[0].x);
    f.C = Eigen::Vector3d(1e-6, 2e-6, 9e-4).asDiagonal();
    feats.push_back(f);
  }
  StereoFrame frame;
  frame.features = feats;
  rectifiedToRawLeft(R1, &frame);
  for (size_t i = 0; i < points.size(); ++i) {
    const double z = points[i].z();
    EXPECT_LT((frame.features[i].P - points[i]).norm(), 2e-5 * z * z) << "point " << i;
    const Eigen::Matrix3d& C = frame.features[i].C;
    EXPECT_LT((C - C.transpose()).norm(), 1e-18);
    // The depth variance follows the rectified optical axis: R1^T e_z.
    const Eigen::Vector3d axis = R1.transpose().col(2);
    EXPECT_NEAR(axis.dot(C * axis), 9e-4, 1e-12);
  }
}

TEST(CameraInfoCalibration, RectifiedDetection) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 1.0, 0.12);
  CameraInfo l, r;
  cameraInfoFromStereo(cam, &l, &r);
  EXPECT_EQ(whyNotRectified(l, r), "");
  l.D.clear();
  r.D.clear();
  EXPECT_TRUE(isRectifiedPair(l, r));  // empty D = no distortion

  auto expectReason = [&](CameraInfo a, CameraInfo b, const std::string& part) {
    const std::string why = whyNotRectified(a, b);
    EXPECT_NE(why.find(part), std::string::npos) << "'" << why << "' lacks '" << part << "'";
  };
  CameraInfo d = r;
  d.D = {0, 0, 0, 0, 1e-4};  // looks rectified, but the right image is distorted
  expectReason(l, d, "right camera_info D[4] = 0.0001 is not zero");
  CameraInfo rot = l;
  rot.R[1] = 0.01;
  expectReason(rot, r, "left camera_info R is not the identity (R[1]");
  CameraInfo k = l;
  k.K[2] += 3;
  expectReason(k, r, "left camera_info K[2]");
  CameraInfo fx = r;
  fx.P[0] += 1;
  fx.K[0] += 1;
  expectReason(l, fx, "left and right P differ in fx");
  CameraInfo vert = r;
  vert.P[7] = -5;
  expectReason(l, vert, "right camera_info P[7] = -5");
  CameraInfo nob = r;
  nob.P[3] = 0;
  expectReason(l, nob, "right camera_info P[3] = 0");

  // Forced rectified: P alone, whatever D says.
  const StereoCamera forced = rectifiedCameraFromInfo(l, d);
  EXPECT_DOUBLE_EQ(forced.fx, cam.fx);
  EXPECT_NEAR(forced.baseline, 0.12, 1e-12);
  EXPECT_THROW(stereoCameraFromInfo(l, d), std::runtime_error);

  // Forced unrectified on a rectified pair: the identity rectification.
  StereoCalibration c;
  calibrationFromInfo(l, r, &c);
  EXPECT_LT(cv::norm(c.R - cv::Mat::eye(3, 3, CV_64F)), 1e-12);
  EXPECT_NEAR(c.T.at<double>(0), -0.12, 1e-12);
  const StereoRectification rect(c);
  EXPECT_NEAR(rect.camera().fx, cam.fx, 1e-6);
  EXPECT_NEAR(rect.camera().baseline, 0.12, 1e-12);
  EXPECT_LT((leftRectificationRotation(c) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(CameraInfoCalibration, NamedErrors) {
  CameraInfo l, r;
  cameraInfoFromCalibration(handMadeRawCalibration(true), 0.0, &l, &r);
  l.header.frame_id = "cam_left";
  r.header.frame_id = "cam_right";
  auto expectCalibError = [](const CameraInfo& a, const CameraInfo& b, const std::string& part) {
    StereoCalibration c;
    expectError([&] { calibrationFromInfo(a, b, &c); }, part);
  };
  CameraInfo fish = r;
  fish.distortion_model = "equidistant";
  fish.D.resize(4);
  expectCalibError(l, fish, "right camera_info (frame 'cam_right'): distortion_model "
                            "'equidistant' is not supported");
  CameraInfo few = l;
  few.distortion_model = "plumb_bob";
  few.D.resize(4);
  expectCalibError(few, r, "plumb_bob needs 5 coefficients D, has 4");
  CameraInfo rat = l;
  rat.D.resize(5);
  expectCalibError(rat, r, "rational_polynomial needs 8");
  CameraInfo uncal = l;
  uncal.K = {};
  expectCalibError(uncal, r, "left camera_info (frame 'cam_left'): camera matrix K has fx=0");
  CameraInfo badr = l;
  badr.R[0] = 2;
  expectCalibError(badr, r, "rectification matrix R is not a rotation");
  CameraInfo vert = r;
  vert.P[7] = 3;
  expectCalibError(l, vert, "vertical stereo pairs are not supported");
  CameraInfo swapped = r;
  swapped.P[3] = -swapped.P[3];
  expectCalibError(l, swapped, "no positive baseline");
  CameraInfo small = r;
  small.width = 320;
  expectCalibError(l, small, "must be equal");
  // No model and no distortion is a pinhole camera.
  CameraInfo none = l, none_r = r;
  none.distortion_model = none_r.distortion_model = "";
  none.D.clear();
  none_r.D.clear();
  StereoCalibration ok;
  EXPECT_NO_THROW(calibrationFromInfo(none, none_r, &ok));
  EXPECT_EQ(ok.D1.total(), 5u);
  EXPECT_EQ(cv::countNonZero(ok.D1), 0);

  EXPECT_EQ(parseRectifiedMode("auto"), RectifiedMode::kAuto);
  EXPECT_EQ(parseRectifiedMode("true"), RectifiedMode::kRectified);
  EXPECT_EQ(parseRectifiedMode("false"), RectifiedMode::kUnrectified);
  EXPECT_THROW(parseRectifiedMode("yes"), std::invalid_argument);

  CameraInfo later = l;
  later.header.stamp.sec = 42;  // a new message, the same calibration
  EXPECT_TRUE(sameCalibration(l, later));
  later.D[0] += 1e-6;
  EXPECT_FALSE(sameCalibration(l, later));
}

// Real raw pair: SIFT matches of left01/right01 on the chessboard, matched unrectified and
// expressed in the raw left frame, lie on the board plane that solvePnP finds from the raw
// left corners with K1, D1 (the raw left optical frame).
TEST(CameraInfoCalibration, ChessboardMatchesLieOnTheBoardInTheRawLeftFrame) {
  const StereoCalibration& calib = chessboardCalibration();
  CameraInfo li, ri;
  cameraInfoFromCalibration(calib, 0.0, &li, &ri);
  StereoCalibration c;
  calibrationFromInfo(li, ri, &c);
  const StereoRectification rect(c);
  const cv::Mat left = cv::imread(kOpenCvData + "left01.jpg", cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(kOpenCvData + "right01.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(left.empty());
  std::vector<cv::Point2f> corners;
  ASSERT_TRUE(findChessboard(left, kChessboardPattern, &corners));
  std::vector<cv::Point3f> board;
  for (int y = 0; y < kChessboardPattern.height; ++y)
    for (int x = 0; x < kChessboardPattern.width; ++x)
      board.emplace_back(static_cast<float>(x * kChessboardSquare), static_cast<float>(y * kChessboardSquare), 0.f);
  cv::Mat rvec, tvec, Rb;
  ASSERT_TRUE(cv::solvePnP(board, corners, c.K1, c.D1, rvec, tvec));
  cv::Rodrigues(rvec, Rb);
  const Eigen::Vector3d n(Rb.at<double>(0, 2), Rb.at<double>(1, 2), Rb.at<double>(2, 2));
  const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  // Board outline in rectified pixels (the features' pixels), shrunk by half a square.
  const auto rc = rect.rectifyLeft(corners);
  std::vector<cv::Point2f> hull;
  cv::convexHull(rc, hull);

  SiftStereoParams p;
  p.max_disparity = 200;
  p.uniqueness_ratio = 0;  // a chessboard is the repetitive texture that check drops
  const SiftStereoMatcher matcher(p);
  StereoFrame frame = matcher.matchUnrectified(left, right, rect);
  const StereoFrame rectified_frame = frame;
  rectifiedToRawLeft(leftRectificationRotation(c), &frame);
  std::vector<double> raw_d, rect_d;
  for (size_t i = 0; i < frame.features.size(); ++i) {
    const StereoFeature& f = frame.features[i];
    if (cv::pointPolygonTest(hull, cv::Point2f(f.u_left, f.v_left), true) < 5) continue;
    raw_d.push_back(n.dot(f.P - t));
    rect_d.push_back(n.dot(rectified_frame.features[i].P - t));
  }
  // The repetitive board also gives matches two squares off (far behind the board): the
  // plane is judged on the matches within 1 cm of it.
  std::vector<double> in_raw, in_rect;
  for (size_t i = 0; i < raw_d.size(); ++i) {
    if (std::abs(raw_d[i]) > 0.01) continue;
    in_raw.push_back(raw_d[i]);
    in_rect.push_back(rect_d[i]);
  }
  auto rms = [](const std::vector<double>& v) {
    return std::sqrt(std::inner_product(v.begin(), v.end(), v.begin(), 0.0) / v.size());
  };
  std::printf("left01/right01: %zu matches, %zu on the board, %zu within 1 cm of the solvePnP "
              "board plane (at %.3f m): RMS %.2f mm in the raw left frame, %.2f mm without the "
              "R1 rotation\n", frame.features.size(), raw_d.size(), in_raw.size(), t.norm(),
              1e3 * rms(in_raw), 1e3 * rms(in_rect));
  ASSERT_GE(in_raw.size(), 12u);
  EXPECT_GE(in_raw.size(), raw_d.size() / 2);
  EXPECT_LT(rms(in_raw), 0.002);
  EXPECT_LT(rms(in_raw), rms(in_rect));
}

}  // namespace
}  // namespace sigma
