// World and path file parsing: good files give the expected geometry, bad files a clear
// error naming the file and the line.
#include "sim/world.h"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace sigma {
namespace sim {
namespace {

std::string tmpDir() {
  static std::string dir;
  if (dir.empty()) {
    char tmpl[] = "/tmp/sim_world_test_XXXXXX";
    dir = mkdtemp(tmpl);
    cv::imwrite(dir + "/t.png", cv::Mat(8, 8, CV_8UC1, cv::Scalar(99)));
  }
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = tmpDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Expects loadWorld/loadPath to throw with a message starting "<path>:<line>:" and
// containing `what`.
template <typename F>
void expectError(F f, const std::string& path, int line, const std::string& what) {
  try {
    f(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ":" + std::to_string(line) + ":", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

const char* kGood =
    "name: test\n"
    "floor: {min: [0, 0], max: [10, 6], texture: t.png, tile: 2}\n"
    "ceiling: {height: 2.5}\n"
    "start: [1, 1, 90]\n"
    "home_base: [2, 3, 180]\n"
    "walls:\n"
    "  - {from: [0, 0], to: [10, 0], texture: t.png}\n"
    "  - {from: [5, 0], to: [5, 6], doors: [{at: 3, width: 1.0, height: 2.0}]}\n"
    "boxes:\n"
    "  - {center: [8, 4], size: [1, 0.5, 0.8], yaw: 30, texture: t.png, tile: 0.5}\n"
    "posters:\n"
    "  - {center: [3, 0.06, 1.4], yaw: 90, size: [1.2, 0.8], texture: t.png, crop: [0, 0, 0.5, 1], rotate: 90}\n"
    "people:\n"
    "  - {at: [2, 2], yaw: 45}\n"
    "  - {path: [[1, 5], [4, 5]], speed: 1.0, body: t.png}\n";

TEST(World, LoadsGeometry) {
  const World w = loadWorld(writeFile("good.yaml", kGood));
  EXPECT_EQ(w.name, "test");
  EXPECT_DOUBLE_EQ(w.max_x, 10);
  EXPECT_DOUBLE_EQ(w.ceiling_height, 2.5);
  EXPECT_NEAR(w.start.z(), M_PI / 2, 1e-12);
  EXPECT_TRUE(w.has_home_base);
  ASSERT_EQ(w.walls.size(), 2u);
  ASSERT_EQ(w.walls[1].doors.size(), 1u);
  // wall 0: one piece; wall 1: two pieces + a lintel; one box: 5 footprints in all.
  EXPECT_EQ(w.footprints.size(), 5u);
  // floor + ceiling + 4 * 4 wall-piece sides + 5 box faces + 1 poster
  EXPECT_EQ(w.quads.size(), 2u + 16u + 5u + 1u);
  EXPECT_EQ(w.people.size(), 2u);
  // Texture cache: t.png plain and t.png cropped+rotated, plus the generated face and hand.
  EXPECT_EQ(w.textures.size(), 4u);
  const Texture& crop = w.textures[w.quads.back().texture];
  EXPECT_EQ(crop.width(), 8);   // 4 x 8 crop rotated by 90 degrees
  EXPECT_EQ(crop.height(), 4);
  EXPECT_EQ(crop.levels.size(), 3u);  // 8x4, 4x2, 2x1
  // The door is passable, the wall next to it is not.
  EXPECT_FALSE(w.collides(5.0, 3.0, 0.3));
  EXPECT_TRUE(w.collides(5.0, 1.0, 0.3));
  EXPECT_TRUE(w.collides(8.0, 4.0, 0.1));   // the box
  EXPECT_TRUE(w.collides(9.9, 3.0, 0.3));   // leaves the floor
  std::vector<Quad> q;
  w.peopleQuads(0, &q);
  EXPECT_EQ(q.size(), 2u * (4 + 2 * 5 + 5));  // body, two hands, head
}

TEST(World, PeopleWalkBackAndForth) {
  const World w = loadWorld(writeFile("good.yaml", kGood));
  const Person& p = w.people[1];
  Eigen::Vector2d xy;
  double yaw;
  p.poseAt(1.0, &xy, &yaw);
  EXPECT_NEAR((xy - Eigen::Vector2d(2, 5)).norm(), 0, 1e-9);
  EXPECT_NEAR(yaw, 0, 1e-9);
  p.poseAt(4.0, &xy, &yaw);  // 3 m out, 1 m back
  EXPECT_NEAR((xy - Eigen::Vector2d(3, 5)).norm(), 0, 1e-9);
  EXPECT_NEAR(std::abs(yaw), M_PI, 1e-9);
  w.people[0].poseAt(10.0, &xy, &yaw);
  EXPECT_NEAR((xy - Eigen::Vector2d(2, 2)).norm(), 0, 1e-12);
}

TEST(World, BadFilesNameFileAndLine) {
  auto load = [](const std::string& p) { loadWorld(p); };
  expectError(load, tmpDir() + "/does_not_exist.yaml", 0, "cannot open");
  expectError(load, writeFile("nofloor.yaml", "name: x\nwalls: []\n"), 1, "'floor'");
  expectError(load, writeFile("syntax.yaml", "floor: {min: [0, 0], max: [1, 1]\nwalls: [\n"),
              2, "syntax");
  expectError(load, writeFile("noto.yaml",
                              "floor: {min: [0, 0], max: [5, 5]}\n"
                              "walls:\n"
                              "  - {from: [0, 0]}\n"),
              3, "missing key 'to'");
  expectError(load, writeFile("badnum.yaml",
                              "floor: {min: [0, 0], max: [5, 5]}\n"
                              "posters:\n"
                              "  - {center: [1, 1, 1], size: [1, 1],\n"
                              "     yaw: north, texture: t.png}\n"),
              4, "'yaw' must be a number");
  expectError(load, writeFile("notex.yaml",
                              "floor: {min: [0, 0], max: [5, 5]}\n"
                              "posters:\n"
                              "  - {center: [1, 1, 1], size: [1, 1], yaw: 0,\n"
                              "     texture: missing.jpg}\n"),
              4, "cannot read texture");
  expectError(load, writeFile("door.yaml",
                              "floor: {min: [0, 0], max: [5, 5]}\n"
                              "walls:\n"
                              "  - from: [0, 0]\n"
                              "    to: [2, 0]\n"
                              "    doors:\n"
                              "      - {at: 1.9, width: 1.0}\n"),
              6, "does not fit");
  expectError(load, writeFile("size.yaml",
                              "floor: {min: [0, 0], max: [5, 5]}\n"
                              "boxes:\n"
                              "  - {center: [1, 1], size: [1, 1]}\n"),
              3, "'size' must be a list of 3 numbers");
  expectError(load, writeFile("floorsize.yaml", "floor: {min: [0, 0], max: [0, 5]}\n"), 1,
              "greater than");
  expectError(load, writeFile("path.yaml",
                              "floor: {min: [0, 0], max: [5, 5]}\n"
                              "people:\n"
                              "  - {path: [[1, 1]]}\n"),
              3, "at least 2");
}

TEST(Path, ParsesAndRejectsBadLines) {
  const auto p = loadPath(writeFile("ok.csv", "# waypoints\n1,2\n\n 3.5 , -4\r\n5,6 \n"));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1], Eigen::Vector2d(3.5, -4));
  auto load = [](const std::string& f) { loadPath(f); };
  expectError(load, writeFile("bad1.csv", "1,2\n3;4\n"), 2, "expected 'x,y'");
  expectError(load, writeFile("bad2.csv", "1,2\n# c\n3,abc\n"), 3, "'abc' is not a number");
  expectError(load, writeFile("bad3.csv", "1,2x\n"), 1, "is not a number");
  expectError(load, writeFile("empty.csv", "# nothing\n"), 1, "no waypoints");
  expectError(load, tmpDir() + "/nope.csv", 0, "cannot open");
}

}  // namespace
}  // namespace sim
}  // namespace sigma
