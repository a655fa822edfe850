// Bad input to the perception nodelets: the error names the topic and what was wrong.
#include "perception/ros/image_inputs.h"

#include <gtest/gtest.h>
#include <cv_bridge/cv_bridge.h>

#include "common/expect_error.h"

namespace sigma {
namespace perception {
namespace {

sensor_msgs::Image image(const cv::Mat& m, const std::string& enc) {
  return *cv_bridge::CvImage(std_msgs::Header(), enc, m).toImageMsg();
}

TEST(ImageInputs, ColourAndDepthConversions) {
  cv::Mat rgb(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat bgr = colorImage(image(rgb, "rgb8"), "/cam/image");
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  cv::Mat mm(4, 6, CV_16UC1, cv::Scalar(2500));
  EXPECT_FLOAT_EQ(depthImage(image(mm, "16UC1"), "/cam/depth").at<float>(1, 1), 2.5f);
  EXPECT_EQ(monoOrColorImage(image(cv::Mat(4, 6, CV_8UC1), "mono8"), "/tray").type(), CV_8UC1);
}

TEST(ImageInputs, BadInputNamesTheTopic) {
  expectError([] { colorImage(image(cv::Mat(4, 6, CV_8UC1), "mono8"), "/stereo/left/image_color"); },
              "/stereo/left/image_color: image encoding 'mono8'");
  expectError([] { depthImage(image(cv::Mat(4, 6, CV_8UC3), "bgr8"), "/stereo/left/depth"); },
              "/stereo/left/depth: depth encoding 'bgr8'");
  expectError([] { colorImage(sensor_msgs::Image(), "/cam"); }, "/cam: empty image");
  sensor_msgs::CameraInfo info;
  expectError([&] { intrinsicsFromInfo(info, "/stereo/left/camera_info"); },
              "/stereo/left/camera_info: camera_info has neither P nor K");
  info.K[0] = info.K[4] = 250;
  info.K[2] = 160;
  info.K[5] = 120;
  expectError([&] { intrinsicsFromInfo(info, "/info"); }, "/info: camera_info has image size 0");
  info.width = 320;
  info.height = 240;
  EXPECT_DOUBLE_EQ(intrinsicsFromInfo(info, "/info").cx, 160);
}

}  // namespace
}  // namespace perception
}  // namespace sigma
