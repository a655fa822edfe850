// People map core on hand-made frames: static-map rejection, decay, clusters.
#include "perception/people_map.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/expect_error.h"

namespace sigma {
namespace perception {
namespace {

// 10 x 10 m map, 0.1 m cells, a wall along x = 5 m (cells 50..51).
Grid roomWithWall() {
  Grid g;
  g.width = g.height = 100;
  g.resolution = 0.1;
  g.cells.assign(100 * 100, 0);
  for (int y = 0; y < 100; ++y) g.cells[y * 100 + 50] = g.cells[y * 100 + 51] = 100;
  return g;
}

// Camera at (x0, y0, 1.5 m) looking along +x; one skin patch straight ahead at `range`.
void frame(double range, cv::Mat* bgr, cv::Mat* depth) {
  *bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  *depth = cv::Mat(240, 320, CV_32FC1, cv::Scalar(0.0f));
  (*bgr)(cv::Rect(150, 110, 20, 20)).setTo(cv::Scalar(64, 76, 128));
  (*depth)(cv::Rect(150, 110, 20, 20)).setTo(static_cast<float>(range));
}

TEST(PeopleMap, RejectsWallsIntegratesDecaysClusters) {
  PeopleMap m(roomWithWall());
  const Intrinsics K{250, 250, 160, 120};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(2.0, 3.0, 1.5);
  cv::Mat bgr, depth;
  frame(2.0, &bgr, &depth);  // a face at (4, 3): free floor
  PeopleMapStats s;
  for (int k = 0; k < 10; ++k) s = m.update(k * 0.1, bgr, depth, K, T);
  EXPECT_GT(s.used, 50);
  EXPECT_EQ(s.rejected_static, 0);
  int cx, cy;
  Grid g = m.toGrid();
  ASSERT_TRUE(g.cellOf(4.0, 3.0, &cx, &cy));
  EXPECT_GT(g.at(cx, cy), 80);  // 1 - 0.7^10 = 0.97
  EXPECT_EQ(g.at(50, 30), -1);  // the wall: no people there
  auto cl = m.clusters();
  ASSERT_EQ(cl.size(), 1u);
  EXPECT_NEAR(cl[0].position.x(), 4.0, 0.1);
  EXPECT_NEAR(cl[0].position.y(), 3.0, 0.1);
  // Skin seen on the wall (a poster at 3 m: x = 5) is rejected.
  frame(3.0, &bgr, &depth);
  s = m.update(1.0, bgr, depth, K, T);
  EXPECT_EQ(s.used, 0);
  EXPECT_GT(s.rejected_static, 50);
  // Decay: one time constant later P has dropped by e.
  const float before = m.probability().at<float>(cy, cx);
  m.decayTo(61.0);
  EXPECT_NEAR(m.probability().at<float>(cy, cx), before * std::exp(-1.0), 1e-4);
  // A live obstacle grid that sees the cell free rejects the evidence too.
  Grid live = roomWithWall();
  frame(2.0, &bgr, &depth);
  s = m.update(62.0, bgr, depth, K, T, &live);
  EXPECT_EQ(s.used, 0);
  EXPECT_GT(s.rejected_live, 50);
  expectError([&] { m.update(63.0, cv::Mat(240, 320, CV_8UC1), depth, K, T); }, "8-bit BGR");
  EXPECT_THROW(PeopleMap{Grid{}}, std::runtime_error);
}

}  // namespace
}  // namespace perception
}  // namespace sigma
