#include "slam/map_io.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/pose.h"
#include "slam/dense_mapper.h"

namespace fs = std::filesystem;

namespace sigma {
namespace slam {
namespace {

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("slam_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

Eigen::Isometry3d baseToCam(double height) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = baseToOptical();
  T.translation() << 0.1, 0, height;
  return T;
}

// A fronto-parallel textured wall Z metres ahead: the right image is the left shifted by the
// disparity fx * b / Z. The grid must mark the wall at x = Z (+ the camera offset) as occupied
// and the cells in between as free.
TEST(DenseMapper, WallAheadIsOccupiedAndSpaceBeforeItFree) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  const double Z = 3.0, d = cam.fx * cam.baseline / Z;
  cv::Mat tex(240, 320 + 64, CV_8UC1);
  cv::RNG rng(4);
  rng.fill(tex, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(tex, tex, cv::Size(5, 5), 1.2);
  cv::Mat left = tex(cv::Rect(32, 0, 320, 240)).clone();
  cv::Mat right;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, -d, 0, 1, 0);  // right(u) = left(u + d)
  cv::warpAffine(tex, right, M, tex.size(), cv::INTER_LINEAR);
  right = right(cv::Rect(32, 0, 320, 240)).clone();
  const Eigen::Isometry3d bc = baseToCam(1.0);
  DenseMapper dm(cam, bc);
  ASSERT_TRUE(dm.addFrame(0.0, left, right, bc));
  EXPECT_FALSE(dm.addFrame(0.1, left, right, bc));  // did not move: no new keyframe
  const OccupancyGrid g = dm.buildGrid({{0.0, bc}});
  int cx, cy;
  ASSERT_TRUE(g.cellOf(Eigen::Vector2d(0.1 + Z, 0.0), &cx, &cy));
  int occ_near_wall = 0;
  for (int dx = -1; dx <= 1; ++dx) occ_near_wall += g.cell(cx + dx, cy) == OccupancyGrid::kOccupied;
  EXPECT_GE(occ_near_wall, 1);
  ASSERT_TRUE(g.cellOf(Eigen::Vector2d(1.5, 0.0), &cx, &cy));
  EXPECT_EQ(g.cell(cx, cy), OccupancyGrid::kFree);
  ASSERT_TRUE(g.cellOf(Eigen::Vector2d(1.5, 0.5), &cx, &cy));
  EXPECT_EQ(g.cell(cx, cy), OccupancyGrid::kFree);
  // Nothing behind the wall is known: a cell inside the grid (which ends 2 cells beyond the
  // farthest ray end) 0.28 m behind it.
  ASSERT_TRUE(g.cellOf(Eigen::Vector2d(0.1 + Z + 0.28, 0.0), &cx, &cy));
  EXPECT_EQ(g.cell(cx, cy), OccupancyGrid::kUnknown);
}

OccupancyGrid smallGrid() {
  OccupancyGrid g(Eigen::Vector2d(-1, -2), Eigen::Vector2d(3, 2), GridParams());
  for (int k = 0; k < 3; ++k) g.addRay(Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 1), true);
  return g;
}

std::vector<Landmark> someLandmarks(int n) {
  std::vector<Landmark> v(n);
  for (int i = 0; i < n; ++i) {
    v[i].P = Eigen::Vector3d(i, 2 * i, 1);
    v[i].C = Eigen::Matrix3d::Identity() * 0.01;
    v[i].descriptor.fill(static_cast<uint8_t>(i));
    v[i].observations = 3;
  }
  return v;
}

TEST(MapIo, SaveReloadRoundTrip) {
  const std::string dir = tempDir("office");
  const OccupancyGrid g = smallGrid();
  saveMapDirectory(dir, someLandmarks(10), g, {{1.0, Eigen::Isometry3d::Identity()}}, nullptr);
  const SavedMap m = loadMapDirectory(dir);
  ASSERT_EQ(m.landmarks.size(), 10u);
  EXPECT_DOUBLE_EQ(m.landmarks[7].P.y(), 14.0);
  EXPECT_EQ(m.landmarks[7].descriptor[5], 7);
  ASSERT_EQ(m.grid.width(), g.width());
  ASSERT_EQ(m.grid.height(), g.height());
  const GridAgreement a = compareGrids(g, m.grid, Eigen::Vector3d::Zero(), 0);
  EXPECT_GT(a.compared, 10);
  EXPECT_EQ(a.agree, a.compared);
  EXPECT_GT(a.ref_occupied, 0);
  EXPECT_EQ(m.trajectory.size(), 1u);
}

TEST(MapIo, FailedSaveKeepsTheGoodMap) {
  const std::string dir = tempDir("keep");
  saveMapDirectory(dir, someLandmarks(5), smallGrid(), {}, nullptr);
  EXPECT_THROW(saveMapDirectory(dir, someLandmarks(50), smallGrid(), {},
                                [](const std::string&) { throw std::runtime_error("disk full"); }),
               std::runtime_error);
  EXPECT_EQ(loadMapDirectory(dir).landmarks.size(), 5u);  // the old map, complete
  for (const auto& e : fs::directory_iterator(fs::path(dir).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".keep.staging"), std::string::npos);
}

TEST(MapIo, CorruptOrWrongVersionFilesGiveClearErrors) {
  const std::string dir = tempDir("bad");
  saveMapDirectory(dir, someLandmarks(5), smallGrid(), {}, nullptr);
  auto expectError = [&](const std::string& needle) {
    try {
      loadMapDirectory(dir);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {  // wrong version
    std::fstream f(dir + "/landmarks.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4);
    const uint32_t v = 99;
    f.write(reinterpret_cast<const char*>(&v), 4);
  }
  expectError("version");
  fs::resize_file(dir + "/landmarks.bin", 100);  // truncated
  expectError("landmarks.bin");
  saveMapDirectory(dir, someLandmarks(5), smallGrid(), {}, nullptr);
  { std::ofstream(dir + "/grid.pgm") << "P2 garbage"; }
  expectError("grid.pgm");
  EXPECT_THROW(loadMapDirectory(dir + "_missing"), std::runtime_error);
}

}  // namespace
}  // namespace slam
}  // namespace sigma
