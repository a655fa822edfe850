// Tray camera scene: the thesis example file's food shares and the hand pass.
#include "sim/tray_scene.h"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace sigma {
namespace sim {
namespace {

double nonBlack(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  cv::Mat mx;
  cv::Mat ch[3];
  cv::split(bgr, ch);
  mx = cv::max(cv::max(ch[0], ch[1]), ch[2]);
  return static_cast<double>(cv::countNonZero(mx > 60)) / mx.total();
}

TEST(TrayScene, ThesisExampleShares) {
  const TrayScene s = loadTrayScene(std::string(SIGMA_SOURCE_DIR) + "/worlds/tray_thesis.yaml");
  ASSERT_EQ(s.items.size(), 4u);
  EXPECT_NEAR(s.foodShare(0), 6532 / 19200.0, 1e-12);
  EXPECT_NEAR(s.foodShare(8.5), 4983 / 19200.0, 1e-12);
  EXPECT_EQ(s.foodShare(20), 0.0);
  EXPECT_NEAR(nonBlack(s.render(1.0)), 6532 / 19200.0, 0.002);  // noise keeps the tray black
  EXPECT_GT(nonBlack(s.render(4.0)), 0.40);                       // the hand passing
  EXPECT_NEAR(nonBlack(s.render(9.5)), 4983 / 19200.0, 0.002);
  EXPECT_EQ(s.render(3.0, 1).size(), cv::Size(160, 120));
}

TEST(TrayScene, BadFilesNameTheLine) {
  const std::string path = ::testing::TempDir() + "/tray_bad.yaml";
  std::ofstream(path) << "items:\n  - {center: [1, 2], axes: [3, 3]}\ntakes:\n  - {time: 1, item: 4}\n";
  try {
    loadTrayScene(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4: take 'item' 4 does not exist"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(loadTrayScene("/nonexistent/tray.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace sim
}  // namespace sigma
