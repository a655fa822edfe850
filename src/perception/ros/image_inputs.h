// Conversions of the perception nodelets' inputs (ROS messages -> OpenCV / core types), each
// throwing std::runtime_error("<topic>: <what was wrong>") on bad input.
#pragma once
#include <string>

#include <opencv2/core/mat.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "perception/face_detector.h"

namespace sigma {
namespace perception {

// bgr8 / rgb8 / bgra8 / rgba8 -> CV_8UC3 BGR (a copy only when the layout differs).
cv::Mat colorImage(const sensor_msgs::Image& msg, const std::string& topic);
// mono8 or any colour encoding above -> CV_8UC1 / CV_8UC3 as it is (the tray camera).
cv::Mat monoOrColorImage(const sensor_msgs::Image& msg, const std::string& topic);
// 32FC1 metres or 16UC1 millimetres (0 = no depth) -> CV_32FC1 metres.
cv::Mat depthImage(const sensor_msgs::Image& msg, const std::string& topic);
// fx, fy, cx, cy from P (rectified) or else K; throws when both are zero or the size is 0.
Intrinsics intrinsicsFromInfo(const sensor_msgs::CameraInfo& info, const std::string& topic);

}  // namespace perception
}  // namespace sigma
