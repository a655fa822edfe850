#include "camera/stereo_device.h"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace sigma {
namespace {

// "/dev/video3" -> 3, "3" -> 3, anything else -> -1.
int deviceIndex(const std::string& dev) {
  std::string digits = dev;
  const std::string prefix = "/dev/video";
  if (dev.compare(0, prefix.size(), prefix) == 0) digits = dev.substr(prefix.size());
  if (digits.empty() || digits.size() > 3 ||
      !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); })) {
    return -1;
  }
  return std::stoi(digits);
}

void openOne(const std::string& dev, const StereoDeviceConfig& c, cv::VideoCapture* cap) {
  if (dev.empty()) throw std::runtime_error("stereo device name is empty");
  const int index = deviceIndex(dev);
  bool ok = false;
  try {
    ok = index >= 0 ? cap->open(index, cv::CAP_V4L2) : cap->open(dev);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot open stereo device " + dev + ": " + e.what());
  }
  if (!ok || !cap->isOpened()) {
    throw std::runtime_error("cannot open stereo device " + dev +
                             (index >= 0 ? " (V4L2: does it exist, is it readable by this user, "
                                           "is it busy?)"
                                         : " (not a video file or image pattern OpenCV can read)"));
  }
  if (c.width > 0) cap->set(cv::CAP_PROP_FRAME_WIDTH, c.width);
  if (c.height > 0) cap->set(cv::CAP_PROP_FRAME_HEIGHT, c.height);
  if (c.fps > 0) cap->set(cv::CAP_PROP_FPS, c.fps);
}

void toFormat(const cv::Mat& in, bool mono, cv::Mat* out) {
  if (in.channels() == 1) {
    if (mono) *out = in;
    else cv::cvtColor(in, *out, cv::COLOR_GRAY2BGR);
  } else if (in.channels() == 3) {
    if (mono) cv::cvtColor(in, *out, cv::COLOR_BGR2GRAY);
    else *out = in;
  } else {
    cv::cvtColor(in, *out, mono ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGRA2BGR);
  }
}

}  // namespace

void splitSideBySide(const cv::Mat& frame, cv::Mat* left, cv::Mat* right) {
  if (frame.empty()) throw std::runtime_error("side-by-side frame is empty");
  if (frame.cols % 2 != 0) {
    throw std::runtime_error("side-by-side frame width " + std::to_string(frame.cols) +
                             " is odd; it must hold two images of equal width");
  }
  const int w = frame.cols / 2;
  *left = frame(cv::Rect(0, 0, w, frame.rows)).clone();
  *right = frame(cv::Rect(w, 0, w, frame.rows)).clone();
}

struct StereoDevice::Impl {
  StereoDeviceConfig config;
  cv::VideoCapture left, right;
};

StereoDevice::StereoDevice(const StereoDeviceConfig& config) : impl_(new Impl) {
  impl_->config = config;
  if (!config.side_by_side && config.right == config.left) {
    throw std::runtime_error("left and right stereo devices are both " + config.left +
                             " (set side_by_side for a single side-by-side device)");
  }
  openOne(config.left, config, &impl_->left);
  if (!config.side_by_side) openOne(config.right, config, &impl_->right);
}

StereoDevice::~StereoDevice() = default;

std::string StereoDevice::describe() const {
  const StereoDeviceConfig& c = impl_->config;
  return c.side_by_side ? "side-by-side " + c.left : "left=" + c.left + " right=" + c.right;
}

void StereoDevice::read(bool mono, cv::Mat* left, cv::Mat* right) {
  Impl& d = *impl_;
  const StereoDeviceConfig& c = d.config;
  cv::Mat l, r;
  if (c.side_by_side) {
    cv::Mat frame;
    if (!d.left.read(frame) || frame.empty()) {
      throw std::runtime_error("stereo device " + c.left + " delivered no frame");
    }
    splitSideBySide(frame, &l, &r);
  } else {
    // Grab both first (cheap, latches the frames), then decode.
    const bool gl = d.left.grab();
    const bool gr = d.right.grab();
    if (!gl || !d.left.retrieve(l) || l.empty()) {
      throw std::runtime_error("stereo device " + c.left + " delivered no frame");
    }
    if (!gr || !d.right.retrieve(r) || r.empty()) {
      throw std::runtime_error("stereo device " + c.right + " delivered no frame");
    }
  }
  if (l.size() != r.size()) {
    std::ostringstream s;
    s << "stereo images differ in size: " << c.left << " gives " << l.cols << "x" << l.rows
      << ", " << c.right << " gives " << r.cols << "x" << r.rows;
    throw std::runtime_error(s.str());
  }
  toFormat(l, mono, left);
  toFormat(r, mono, right);
}

}  // namespace sigma
