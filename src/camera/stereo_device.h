// Live stereo capture from V4L2 devices through cv::VideoCapture (ROS-free): either a pair of
// devices (left, right) or one side-by-side device whose frames hold the left image in the
// left half and the right image in the right half (e.g. ZED, ELP stereo USB cameras).
#pragma once
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace sigma {

struct StereoDeviceConfig {
  // "/dev/videoN" or "N" opens V4L2 device N; anything else is passed to cv::VideoCapture as a
  // file name (a video file or an image pattern such as "frames/%04d.png").
  std::string left = "/dev/video0";
  std::string right = "/dev/video1";  // unused when side_by_side
  bool side_by_side = false;
  int width = 0, height = 0;  // requested frame size per device (side-by-side: full frame); 0 = driver default
  double fps = 0;             // requested device frame rate; 0 = driver default
};

// Splits a side-by-side frame into its halves (deep copies). Throws std::runtime_error when
// the frame is empty or its width is odd.
void splitSideBySide(const cv::Mat& frame, cv::Mat* left, cv::Mat* right);

class StereoDevice {
 public:
  // Opens the device(s). Throws std::runtime_error naming the device that cannot be opened.
  explicit StereoDevice(const StereoDeviceConfig& config);
  ~StereoDevice();

  // Grabs one pair (both devices grab before either frame is decoded, so the two exposures are
  // as close as the drivers allow), converted to 8-bit grey when `mono` else BGR. Throws
  // std::runtime_error naming the device when it delivers no frame, or when the two images
  // differ in size.
  void read(bool mono, cv::Mat* left, cv::Mat* right);

  // "left=/dev/video0 right=/dev/video1" or "side-by-side /dev/video0", for messages.
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigma
