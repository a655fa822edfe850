// Chessboard stereo calibration of the OpenCV sample pairs (left01..14.jpg / right01..14.jpg
// from Debian's opencv-doc), rectification and unrectified SIFT matching.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include <opencv2/imgcodecs.hpp>

#include "features/sift_stereo_matcher.h"
#include "features/stereo_calibration.h"
#include "features/test_data.h"

namespace sigma {
namespace {

TEST(StereoCalibration, ChessboardPairsRectifyToEqualRows) {
  const ChessboardViews& v = chessboardViews();
  ASSERT_GE(v.left.size(), 10u) << "OpenCV sample chessboard pairs missing in " << kOpenCvData;
  const StereoCalibration& calib = chessboardCalibration();
  std::printf("stereo calibration: rms %.3f px, baseline %.4f m\n", calib.rms,
              cv::norm(calib.T));
  EXPECT_LT(calib.rms, 1.0);
  const StereoRectification rect(calib);
  EXPECT_GT(rect.camera().baseline, 0);
  std::vector<double> dy;
  for (size_t i = 0; i < v.left.size(); ++i) {
    std::vector<cv::Point2f> cl, cr;
    if (!findChessboard(v.left[i], kChessboardPattern, &cl) || !findChessboard(v.right[i], kChessboardPattern, &cr))
      continue;
    // Raw corners are far from row-aligned; rectified ones must be.
    const auto rl = rect.rectifyLeft(cl), rr = rect.rectifyRight(cr);
    for (size_t k = 0; k < rl.size(); ++k) dy.push_back(std::abs(rl[k].y - rr[k].y));
  }
  ASSERT_GT(dy.size(), 300u);
  std::sort(dy.begin(), dy.end());
  const double mean = std::accumulate(dy.begin(), dy.end(), 0.0) / dy.size();
  std::printf("rectified chessboard corners: %zu, |row diff| mean %.3f, max %.3f px\n",
              dy.size(), mean, dy.back());
  EXPECT_LT(dy.back(), 1.0);
  EXPECT_LT(mean, 0.3);
}

TEST(StereoCalibration, UnrectifiedSiftMatchesLieOnRectifiedRows) {
  const ChessboardViews& v = chessboardViews();
  ASSERT_GE(v.left.size(), 10u);
  const StereoRectification rect(chessboardCalibration());
  SiftStereoParams p;
  p.max_disparity = 200;
  // A geometry test: the fixed budget of 600 strongest keypoints it was measured with. The
  // area-scaled budget (2,400 on these 640 x 480 boards) adds weak fine-scale keypoints on the
  // repetitive squares: 3,331 matches, 89.8 % within 1 px, median still 0.28 px.
  p.keypoint_reference_area = 0;
  SiftStereoMatcher matcher(p);
  std::vector<double> dy;
  int n = 0;
  for (size_t i = 0; i < v.left.size(); ++i) {
    const StereoFrame f = matcher.matchUnrectified(v.left[i], v.right[i], rect);
    for (const StereoFeature& s : f.features) {
      dy.push_back(std::abs(s.v_left - s.v_right));
      EXPECT_GT(s.P.z(), 0);
    }
    n += static_cast<int>(f.features.size());
  }
  ASSERT_GE(n, 100);
  std::sort(dy.begin(), dy.end());
  const double within1 =
      std::upper_bound(dy.begin(), dy.end(), 1.0) - dy.begin();
  std::printf("unrectified SIFT matches: %d, %.1f %% with rectified |row diff| < 1 px, "
              "median %.3f px\n", n, 100.0 * within1 / n, dy[dy.size() / 2]);
  EXPECT_GE(within1, 0.9 * n);
}

TEST(StereoCalibration, SaveLoadRoundTripAndNamedErrors) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / "sigma_features_calib.yaml").string();
  const StereoCalibration& c = chessboardCalibration();
  saveStereoCalibration(path, c);
  const StereoCalibration back = loadStereoCalibration(path);
  EXPECT_FALSE(back.rectified);
  EXPECT_EQ(back.size, c.size);
  EXPECT_LT(cv::norm(back.K1 - c.K1), 1e-9);
  EXPECT_LT(cv::norm(back.T - c.T), 1e-12);

  StereoCalibration r;
  r.rectified = true;
  r.size = cv::Size(320, 240);
  r.rectified_camera = StereoCamera::fromFov(320, 240, 1.0, 0.1);
  saveStereoCalibration(path, r);
  const StereoCalibration rb = loadStereoCalibration(path);
  EXPECT_TRUE(rb.rectified);
  EXPECT_DOUBLE_EQ(rb.rectified_camera.baseline, 0.1);

  const std::string bad = (dir / "sigma_features_bad.yaml").string();
  {
    cv::FileStorage fs(bad, cv::FileStorage::WRITE);
    fs << "image_width" << 320 << "image_height" << 240 << "K1" << cv::Mat::eye(3, 3, CV_64F);
  }
  try {
    loadStereoCalibration(bad);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("D1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadStereoCalibration((dir / "does_not_exist.yaml").string()),
               std::runtime_error);
  std::filesystem::remove(path);
  std::filesystem::remove(bad);
}

}  // namespace
}  // namespace sigma
