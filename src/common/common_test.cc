#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/landmark.h"
#include "common/pose.h"
#include "common/stereo_camera.h"
#include "common/tum_io.h"

namespace sigma {
namespace {

std::string tmpPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("sigma_common_" + name)).string();
}

TEST(StereoCamera, ProjectTriangulateRoundTrip) {
  const auto cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  const Eigen::Vector3d p(0.4, -0.3, 3.0);
  double u, v, d;
  ASSERT_TRUE(cam.project(p, &u, &v, &d));
  EXPECT_NEAR(d, cam.fx * 0.12 / 3.0, 1e-12);
  EXPECT_LT((cam.triangulate(u, v, d) - p).norm(), 1e-12);
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0, 0, -1), &u, &v, &d));
}

TEST(StereoCamera, JacobianMatchesFiniteDifferences) {
  const auto cam = StereoCamera::fromFov(640, 480, 1.2, 0.12);
  const double u = 100, v = 300, d = 12;
  const Eigen::Matrix3d J = cam.triangulationJacobian(u, v, d);
  const double h = 1e-6;
  const Eigen::Vector3d x(u, v, d);
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d a = x, b = x;
    a[k] += h;
    b[k] -= h;
    const Eigen::Vector3d num = (cam.triangulate(a[0], a[1], a[2]) -
                                 cam.triangulate(b[0], b[1], b[2])) / (2 * h);
    EXPECT_LT((num - J.col(k)).norm(), 1e-5) << "column " << k;
  }
}

TEST(Pose, RpyXyzRoundTripAndOpticalFrame) {
  Vector6d v;
  v << 0.1, -0.2, 2.5, 1.0, -2.0, 0.3;
  const Vector6d w = rpyXyzFromPose(poseFromRpyXyz(v));
  EXPECT_LT((v - w).norm(), 1e-12);
  // Optical z (forward) is base x; optical x (right) is base -y; optical y (down) is base -z.
  const Eigen::Matrix3d R = baseToOptical();
  EXPECT_LT((R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((R * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(Tum, WriteReadRoundTripAndBadLine) {
  std::vector<StampedPose> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].t = 10.0 + i;
    Vector6d v;
    v << 0, 0, 0.3 * i, i, 2 * i, 0.1;
    poses[i].pose = poseFromRpyXyz(v);
  }
  const std::string path = tmpPath("traj.tum");
  writeTum(path, poses);
  const auto back = readTum(path);
  ASSERT_EQ(back.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(back[i].t, poses[i].t, 1e-6);
    EXPECT_LT((back[i].pose.translation() - poses[i].pose.translation()).norm(), 1e-5);
    EXPECT_LT(rotationAngle(back[i].pose, poses[i].pose), 1e-6);
  }
  { std::ofstream(path) << "1.0 2.0 oops\n"; }
  try {
    readTum(path);
    FAIL() << "malformed line accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":1:"), std::string::npos) << e.what();
  }
}

TEST(Landmarks, RoundTripAndCorruptFilesKeepGoodMap) {
  std::vector<Landmark> lms(5);
  for (int i = 0; i < 5; ++i) {
    lms[i].P = Eigen::Vector3d(i, -i, 0.5 * i);
    lms[i].C = Eigen::Matrix3d::Identity() * (0.01 * (i + 1));
    lms[i].descriptor.fill(static_cast<uint8_t>(10 * i));
    lms[i].scale = 2.0f + i;
  }
  const std::string path = tmpPath("landmarks.bin");
  writeLandmarks(path, lms);
  auto back = readLandmarks(path);
  ASSERT_EQ(back.size(), 5u);
  EXPECT_EQ(back[3].descriptor[7], 30);
  EXPECT_DOUBLE_EQ(back[4].C(2, 2), 0.05);

  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 10);
  EXPECT_THROW(readLandmarks(path), std::runtime_error);
  { std::ofstream(path, std::ios::binary) << "SGLM\x07\0\0\0"; }
  try {
    readLandmarks(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readLandmarks(tmpPath("does_not_exist.bin")), std::runtime_error);
}

}  // namespace
}  // namespace sigma
