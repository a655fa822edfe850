// Tray monitor: non-black share, the 10 s sliding minimum, events.
#include "perception/tray_monitor.h"

#include <gtest/gtest.h>

#include "common/expect_error.h"

namespace sigma {
namespace perception {
namespace {

TEST(TrayMonitor, NonBlackShare) {
  cv::Mat img(100, 100, CV_8UC1, cv::Scalar(20));
  img(cv::Rect(0, 0, 50, 20)).setTo(200);  // 1000 of 10000 px
  EXPECT_DOUBLE_EQ(nonBlackShare(img, 60), 0.1);
  EXPECT_DOUBLE_EQ(nonBlackShare(img, 60, cv::Rect(0, 0, 50, 40)), 0.5);
  cv::Mat bgr(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 200);  // a red pixel counts
  EXPECT_DOUBLE_EQ(nonBlackShare(bgr, 60), 0.01);
  expectError([] { nonBlackShare(cv::Mat(4, 4, CV_32FC1), 60); }, "mono8 or bgr8");
}

TEST(SlidingMin, TenSecondWindow) {
  SlidingMin m(10.0);
  EXPECT_DOUBLE_EQ(m.push(0, 0.34), 0.34);
  EXPECT_DOUBLE_EQ(m.push(1, 0.50), 0.34);   // a hand
  EXPECT_DOUBLE_EQ(m.push(2, 0.45), 0.34);
  EXPECT_DOUBLE_EQ(m.push(9.9, 0.40), 0.34);
  EXPECT_DOUBLE_EQ(m.push(10.0, 0.40), 0.34);  // t - 10 = 0: the 0.34 sample is still in
  EXPECT_DOUBLE_EQ(m.push(10.5, 0.40), 0.40);  // it left the window
  EXPECT_DOUBLE_EQ(m.push(11, 0.26), 0.26);    // a drop shows at once
  EXPECT_DOUBLE_EQ(m.push(15, 0.30), 0.26);
  EXPECT_DOUBLE_EQ(m.push(21.5, 0.30), 0.30);
  EXPECT_DOUBLE_EQ(m.push(3, 0.9), 0.9);  // time went back (bag loop): history restarts
}

TEST(TrayMonitor, ThesisExampleAndEvents) {
  TrayMonitor t;
  std::string ev;
  double level = 0;
  // 34 % of food, a hand over the tray from 3 to 5 s (45 %), an item taken at 8 s (26 %).
  for (int k = 0; k <= 150; ++k) {
    const double time = k * 0.1;
    double share = 0.34;
    if (time >= 3 && time < 5) share = 0.45;
    if (time >= 8) share = 0.26;
    level = t.updateShare(time, share, &ev);
    EXPECT_EQ(ev, k == 0 ? "has_food" : "");
    if (time < 8) {
      EXPECT_DOUBLE_EQ(level, 0.34) << time;
    }
  }
  EXPECT_DOUBLE_EQ(level, 0.26);
  level = t.updateShare(16, 0.01, &ev);  // all taken
  EXPECT_DOUBLE_EQ(level, 0.01);
  EXPECT_EQ(ev, "no_food");
  EXPECT_EQ(t.state(), TrayMonitor::State::kNoFood);
  // Refilled: the minimum keeps the empty reading for 10 s, then has_food.
  t.updateShare(17, 0.30, &ev);
  EXPECT_EQ(ev, "");
  t.updateShare(26.5, 0.30, &ev);
  EXPECT_EQ(ev, "has_food");
  TrayMonitorParams bad;
  bad.black_threshold = 300;
  EXPECT_THROW(t.setParams(bad), std::runtime_error);
}

}  // namespace
}  // namespace perception
}  // namespace sigma
