// The offline tools' folder input: KITTI calib.txt -> rectified camera_info pair -> the same
// geometry as a bag's; poses.txt -> ground truth; errors name the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "features/ros/stereo_info_geometry.h"
#include "features/ros/stereo_input.h"

namespace sigma {
namespace {

namespace fs = std::filesystem;

const char* kCalib =
    "7.070912e+02 0.000000e+00 6.018873e+02 0.000000e+00 0.000000e+00 7.070912e+02 "
    "1.831104e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "7.070912e+02 0.000000e+00 6.018873e+02 -3.798145e+02 0.000000e+00 7.070912e+02 "
    "1.831104e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n";

fs::path makeFolder(const std::string& name, int n, bool poses) {
  const fs::path d = fs::temp_directory_path() / ("sigma_stereo_input_" + name);
  fs::remove_all(d);
  fs::create_directories(d / "image_0");
  fs::create_directories(d / "image_1");
  const cv::Mat img(37, 122, CV_8UC1, cv::Scalar(90));
  for (int i = 0; i < n; ++i) {
    char f[32];
    std::snprintf(f, sizeof f, "%06d.png", i);
    cv::imwrite((d / "image_0" / f).string(), img);
    cv::imwrite((d / "image_1" / f).string(), img);
  }
  std::ofstream(d / "calib.txt") << kCalib;
  if (poses) {
    std::ofstream p(d / "poses.txt");
    for (int i = 0; i < n; ++i) p << "1 0 0 0 0 1 0 0 0 0 1 " << 1.2 * i << "\n";
  }
  return d;
}

TEST(StereoInput, KittiCalibrationGivesTheRectifiedCamera) {
  const fs::path d = makeFolder("calib", 1, false);
  sensor_msgs::CameraInfo l, r;
  kittiCameraInfo((d / "calib.txt").string(), 1226, 370, &l, &r);
  const StereoInfoGeometry g = stereoGeometryFromInfo(l, r);
  EXPECT_TRUE(g.rectified) << g.why_raw;
  EXPECT_DOUBLE_EQ(g.camera.fx, 707.0912);
  EXPECT_DOUBLE_EQ(g.camera.cx, 601.8873);
  EXPECT_NEAR(g.camera.baseline, 379.8145 / 707.0912, 1e-9);  // 0.53715 m
  EXPECT_EQ(g.camera.width, 1226);
  // Labelled rows (KITTI's own "P0: ..." layout) with other matrices around them.
  std::ofstream(d / "labelled.txt") << "P2: 1 0 0 0 0 1 0 0 0 0 1 0\nP0: " << std::string(kCalib).substr(0, std::string(kCalib).find('\n'))
                                    << "\nP1: " << std::string(kCalib).substr(std::string(kCalib).find('\n') + 1);
  sensor_msgs::CameraInfo l2, r2;
  kittiCameraInfo((d / "labelled.txt").string(), 1226, 370, &l2, &r2);
  EXPECT_EQ(l2.P, l.P);
  EXPECT_EQ(r2.P, r.P);
  std::ofstream(d / "short.txt") << "1 2 3\n";
  try {
    kittiCameraInfo((d / "short.txt").string(), 10, 10, &l, &r);
    FAIL() << "3 numbers accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("short.txt:1: 3 numbers"), std::string::npos) << e.what();
  }
}

TEST(StereoInput, KittiFolderReadsPairsTimesAndGroundTruth) {
  const fs::path d = makeFolder("seq", 4, true);
  const StereoInput in(d.string(), BagStereoTopics(), 10.0);
  EXPECT_TRUE(in.isFolder());
  ASSERT_EQ(in.size(), 4u);
  const BagStereoPair p = in.pair(3);
  EXPECT_DOUBLE_EQ(p.stamp, 0.3);  // no times.txt: index / rate
  EXPECT_EQ(p.left.cols, 122);
  EXPECT_FALSE(p.has_odom);
  const auto gt = in.groundTruthCamera();
  ASSERT_EQ(gt.size(), 4u);
  // poses.txt's 3.6 m along the optical axis = 3.6 m forward (x) in the z-up world.
  EXPECT_NEAR(gt[3].pose.translation().x(), 3.6, 1e-12);
  EXPECT_NEAR(gt[0].pose.translation().norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(gt[3].t, 0.3);
  // base_link: x forward = the optical z axis, z up = -optical y.
  EXPECT_NEAR((in.baseToCamera().linear() * Eigen::Vector3d::UnitZ()).x(), 1.0, 1e-12);
  EXPECT_EQ(in.leftInfo().width, 122u);
  // A pose count that does not match the images is an error naming poses.txt.
  std::ofstream(d / "poses.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n";
  try {
    StereoInput bad(d.string(), BagStereoTopics(), 10.0);
    FAIL() << "1 pose for 4 pairs accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("poses.txt: 1 poses for 4 stereo pairs"), std::string::npos) << e.what();
  }
  fs::remove(d / "calib.txt");
  try {
    StereoInput bad(d.string(), BagStereoTopics(), 10.0);
    FAIL() << "a folder without calib.txt accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no calib.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sigma
