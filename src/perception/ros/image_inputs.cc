#include "perception/ros/image_inputs.h"

#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgproc.hpp>
#include <sensor_msgs/image_encodings.h>

namespace sigma {
namespace perception {
namespace enc = sensor_msgs::image_encodings;

namespace {
void checkSize(const sensor_msgs::Image& msg, const std::string& topic) {
  if (msg.width == 0 || msg.height == 0 || msg.data.empty())
    throw std::runtime_error(topic + ": empty image");
}
cv_bridge::CvImageConstPtr share(const sensor_msgs::Image& msg, const std::string& topic) {
  try {
    return cv_bridge::toCvCopy(msg);
  } catch (const std::exception& e) {
    throw std::runtime_error(topic + ": cannot convert the image: " + e.what());
  }
}
}  // namespace

cv::Mat colorImage(const sensor_msgs::Image& msg, const std::string& topic) {
  checkSize(msg, topic);
  const std::string& e = msg.encoding;
  if (e != enc::BGR8 && e != enc::RGB8 && e != enc::BGRA8 && e != enc::RGBA8)
    throw std::runtime_error(topic + ": image encoding '" + e +
                             "', the face detector needs a colour image (bgr8 or rgb8)");
  const cv::Mat m = share(msg, topic)->image;
  if (e == enc::BGR8) return m;
  cv::Mat out;
  cv::cvtColor(m, out, e == enc::RGB8 ? cv::COLOR_RGB2BGR
                       : e == enc::BGRA8 ? cv::COLOR_BGRA2BGR : cv::COLOR_RGBA2BGR);
  return out;
}

cv::Mat monoOrColorImage(const sensor_msgs::Image& msg, const std::string& topic) {
  checkSize(msg, topic);
  if (msg.encoding == enc::MONO8) return share(msg, topic)->image;
  if (msg.encoding == enc::BGR8 || msg.encoding == enc::RGB8 || msg.encoding == enc::BGRA8 ||
      msg.encoding == enc::RGBA8)
    return colorImage(msg, topic);
  throw std::runtime_error(topic + ": image encoding '" + msg.encoding +
                           "', need mono8, bgr8 or rgb8");
}

cv::Mat depthImage(const sensor_msgs::Image& msg, const std::string& topic) {
  checkSize(msg, topic);
  if (msg.encoding == enc::TYPE_32FC1) return share(msg, topic)->image;
  if (msg.encoding == enc::TYPE_16UC1 || msg.encoding == enc::MONO16) {
    cv::Mat out;
    share(msg, topic)->image.convertTo(out, CV_32FC1, 0.001);
    return out;
  }
  throw std::runtime_error(topic + ": depth encoding '" + msg.encoding +
                           "', need 32FC1 (metres) or 16UC1 (millimetres)");
}

Intrinsics intrinsicsFromInfo(const sensor_msgs::CameraInfo& info, const std::string& topic) {
  Intrinsics k;
  if (info.P[0] > 0 && info.P[5] > 0) {
    k = {info.P[0], info.P[5], info.P[2], info.P[6]};
  } else if (info.K[0] > 0 && info.K[4] > 0) {
    k = {info.K[0], info.K[4], info.K[2], info.K[5]};
  } else {
    throw std::runtime_error(topic + ": camera_info has neither P nor K (focal lengths 0)");
  }
  if (info.width == 0 || info.height == 0)
    throw std::runtime_error(topic + ": camera_info has image size 0");
  return k;
}

}  // namespace perception
}  // namespace sigma
