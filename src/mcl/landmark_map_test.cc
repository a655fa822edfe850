#include "mcl/landmark_map.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "mcl/correspondences.h"
#include "mcl/synthetic_scene.h"

using namespace sigma;
using namespace sigma::mcl;
namespace fs = std::filesystem;

namespace {
std::string tmpDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcl_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(LandmarkMap, LoadsASavedMapAndNotesTheGrid) {
  std::mt19937_64 rng(1);
  SyntheticRoom room;
  room.wall_landmarks = 200;
  room.furniture_landmarks = 0;
  const auto lms = makeRoomLandmarks(room, rng);
  const auto dir = tmpDir("ok");
  writeLandmarks(dir + "/landmarks.bin", lms);
  auto map = LandmarkMap::load(dir);
  ASSERT_EQ(map->size(), 200u);
  EXPECT_EQ(map->index().size(), 200u);
  EXPECT_TRUE((map->landmarks()[17].P - lms[17].P).norm() < 1e-12);
  EXPECT_EQ(map->gridYaml(), "");
  std::ofstream(dir + "/map.yaml") << "image: map.pgm\n";
  EXPECT_EQ(LandmarkMap::load(dir)->gridYaml(), dir + "/map.yaml");
  fs::remove_all(dir);
}

TEST(LandmarkMap, BadInputGivesClearErrors) {
  EXPECT_NE(errorOf([] { LandmarkMap::load("/nonexistent/map_dir"); }).find("'/nonexistent/map_dir' does not exist"),
            std::string::npos);
  const auto dir = tmpDir("bad");
  EXPECT_NE(errorOf([&] { LandmarkMap::load(dir); }).find("has no landmarks.bin"), std::string::npos);
  std::ofstream(dir + "/landmarks.bin") << "this is not a map";
  const auto corrupt = errorOf([&] { LandmarkMap::load(dir); });
  EXPECT_NE(corrupt.find(dir + "/landmarks.bin"), std::string::npos) << corrupt;
  EXPECT_NE(corrupt.find("bad magic"), std::string::npos) << corrupt;
  // Truncated: a valid header, too few bytes.
  std::mt19937_64 rng(2);
  SyntheticRoom room;
  room.wall_landmarks = 10;
  room.furniture_landmarks = 0;
  auto lms = makeRoomLandmarks(room, rng);
  writeLandmarks(dir + "/landmarks.bin", lms);
  fs::resize_file(dir + "/landmarks.bin", fs::file_size(dir + "/landmarks.bin") - 100);
  EXPECT_NE(errorOf([&] { LandmarkMap::load(dir); }).find("truncated"), std::string::npos);
  // Without descriptors.
  for (auto& l : lms) l.descriptor.fill(0);
  writeLandmarks(dir + "/landmarks.bin", lms);
  const auto nodesc = errorOf([&] { LandmarkMap::load(dir); });
  EXPECT_NE(nodesc.find("no SIFT descriptors"), std::string::npos) << nodesc;
  writeLandmarks(dir + "/landmarks.bin", {});
  EXPECT_NE(errorOf([&] { LandmarkMap::load(dir); }).find("holds no landmarks"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Correspondences, MatchesTheRightLandmarksAndRejectsFeaturesInTheWrongFrame) {
  std::mt19937_64 rng(3);
  SyntheticRoom room;
  const auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic");
  const auto T = planarLoop(room, 1)[0].pose;
  SyntheticView view;
  view.wrong_fraction = 0;
  view.clutter = 0;
  const StereoFrame f = renderSyntheticView(lms, T, view, 0, rng);
  ASSERT_GT(f.features.size(), 100u);
  const auto corr = findCorrespondences(*map, f);
  EXPECT_GT(corr.size(), 0.9 * f.features.size());
  int right = 0;
  // Right = within 4 sigma of the stereo noise (depth sigma reaches ~0.7 m at 8 m).
  for (const auto& c : corr)
    right += (T * c.P_obs - c.P_map).norm() < 0.05 + 4 * std::sqrt(c.C_obs.trace());
  EXPECT_EQ(right, static_cast<int>(corr.size()));
  // The same cloud in base_link (x forward, z up): most points have z <= 0 -> clear error.
  StereoFrame base = f;
  for (auto& sf : base.features) sf.P = Eigen::Vector3d(sf.P.z(), -sf.P.x(), -sf.P.y() - 2.0);
  const auto err = errorOf([&] { findCorrespondences(*map, base); });
  EXPECT_NE(err.find("not in the left camera optical frame"), std::string::npos) << err;
}
