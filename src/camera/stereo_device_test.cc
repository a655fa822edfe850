// StereoDevice through cv::VideoCapture image patterns (the same API that opens a V4L2
// device), the side-by-side split, and errors for devices that cannot be opened.
#include "camera/stereo_device.h"
#include "common/expect_error.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace fs = std::filesystem;

namespace sigma {
namespace {

fs::path tempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("sigma_dev_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(SplitSideBySide, HalvesTheFrame) {
  cv::Mat frame(4, 10, CV_8UC1, cv::Scalar(7));
  frame(cv::Rect(5, 0, 5, 4)).setTo(200);
  cv::Mat l, r;
  splitSideBySide(frame, &l, &r);
  EXPECT_EQ(l.cols, 5);
  EXPECT_EQ(r.cols, 5);
  EXPECT_EQ(cv::countNonZero(l != 7), 0);
  EXPECT_EQ(cv::countNonZero(r != 200), 0);
  expectError([] { cv::Mat a, b; splitSideBySide(cv::Mat(4, 9, CV_8UC1), &a, &b); },
              "width 9 is odd");
  expectError([] { cv::Mat a, b; splitSideBySide(cv::Mat(), &a, &b); }, "empty");
}

TEST(StereoDevice, TwoDevicesDeliverPairsInOrder) {
  const fs::path d = tempDir("pair");
  for (int k = 0; k < 3; ++k) {
    char l[32], r[32];
    std::snprintf(l, sizeof(l), "l_%03d.png", k);
    std::snprintf(r, sizeof(r), "r_%03d.png", k);
    cv::imwrite((d / l).string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(10 + 20 * k)));
    cv::imwrite((d / r).string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(15 + 20 * k)));
  }
  StereoDeviceConfig c;
  c.left = (d / "l_%03d.png").string();
  c.right = (d / "r_%03d.png").string();
  StereoDevice dev(c);
  EXPECT_EQ(dev.describe(), "left=" + c.left + " right=" + c.right);
  for (int k = 0; k < 3; ++k) {
    cv::Mat l, r;
    dev.read(true, &l, &r);
    ASSERT_EQ(l.type(), CV_8UC1);
    EXPECT_EQ(l.size(), cv::Size(32, 24));
    EXPECT_EQ(l.at<uint8_t>(5, 5), 10 + 20 * k);
    EXPECT_EQ(r.at<uint8_t>(5, 5), 15 + 20 * k);
  }
  expectError([&] { cv::Mat l, r; dev.read(true, &l, &r); },
              "stereo device " + c.left + " delivered no frame");
  fs::remove_all(d);
}

TEST(StereoDevice, SideBySideDeviceIsSplit) {
  const fs::path d = tempDir("sbs");
  for (int k = 0; k < 2; ++k) {
    cv::Mat f(24, 64, CV_8UC3, cv::Scalar(30 + k, 30 + k, 30 + k));
    f(cv::Rect(32, 0, 32, 24)).setTo(cv::Scalar(90 + k, 90 + k, 90 + k));
    char n[32];
    std::snprintf(n, sizeof(n), "s_%03d.png", k);
    cv::imwrite((d / n).string(), f);
  }
  StereoDeviceConfig c;
  c.left = (d / "s_%03d.png").string();
  c.side_by_side = true;
  StereoDevice dev(c);
  EXPECT_EQ(dev.describe(), "side-by-side " + c.left);
  cv::Mat l, r;
  dev.read(false, &l, &r);
  ASSERT_EQ(l.type(), CV_8UC3);
  EXPECT_EQ(l.size(), cv::Size(32, 24));
  EXPECT_EQ(l.at<cv::Vec3b>(3, 31)[0], 30);
  EXPECT_EQ(r.at<cv::Vec3b>(3, 0)[0], 90);
  dev.read(true, &l, &r);
  EXPECT_EQ(l.at<uint8_t>(0, 0), 31);
  EXPECT_EQ(r.at<uint8_t>(0, 0), 91);
  fs::remove_all(d);
}

TEST(StereoDevice, UnopenableDevicesAreNamed) {
  StereoDeviceConfig c;
  c.left = "/dev/video87";
  c.right = "/dev/video88";
  expectError([&] { StereoDevice dev(c); }, "cannot open stereo device /dev/video87 (V4L2");
  c.left = "/nonexistent/clip.avi";
  expectError([&] { StereoDevice dev(c); }, "cannot open stereo device /nonexistent/clip.avi");
  c.left = c.right = "/dev/video0";
  expectError([&] { StereoDevice dev(c); }, "left and right stereo devices are both /dev/video0");
}

}  // namespace
}  // namespace sigma
