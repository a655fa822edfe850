#include "perception/tray_monitor.h"

#include <algorithm>
#include <stdexcept>

namespace sigma {
namespace perception {

double nonBlackShare(const cv::Mat& image, int black_threshold, const cv::Rect& roi) {
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3)
    throw std::runtime_error("tray monitor: image must be mono8 or bgr8");
  cv::Rect r = roi.area() > 0 ? roi & cv::Rect(0, 0, image.cols, image.rows)
                              : cv::Rect(0, 0, image.cols, image.rows);
  if (r.area() <= 0) throw std::runtime_error("tray monitor: the tray region is outside the image");
  const cv::Mat v = image(r);
  const int c = image.channels();
  long count = 0;
  for (int y = 0; y < v.rows; ++y) {
    const uchar* p = v.ptr<uchar>(y);
    if (c == 1) {
      for (int x = 0; x < v.cols; ++x) count += p[x] > black_threshold;
    } else {
      for (int x = 0; x < v.cols; ++x, p += 3)
        count += std::max(p[0], std::max(p[1], p[2])) > black_threshold;
    }
  }
  return static_cast<double>(count) / r.area();
}

double SlidingMin::push(double t, double value) {
  if (t < last_t_) q_.clear();
  last_t_ = t;
  while (!q_.empty() && q_.back().second >= value) q_.pop_back();
  q_.emplace_back(t, value);
  while (q_.front().first < t - window_) q_.pop_front();
  return q_.front().second;
}

void TrayMonitor::setParams(const TrayMonitorParams& p) {
  if (p.black_threshold < 0 || p.black_threshold > 255)
    throw std::runtime_error("tray monitor: black_threshold must be in [0, 255]");
  if (!(p.window >= 0)) throw std::runtime_error("tray monitor: window must be >= 0");
  if (!(p.empty_level >= 0) || !(p.hysteresis >= 0))
    throw std::runtime_error("tray monitor: empty_level and hysteresis must be >= 0");
  p_ = p;
  min_.setWindow(p.window);
}

double TrayMonitor::update(double t, const cv::Mat& image, std::string* event) {
  return updateShare(t, nonBlackShare(image, p_.black_threshold, p_.roi), event);
}

double TrayMonitor::updateShare(double t, double share, std::string* event) {
  share_ = share;
  const double level = min_.push(t, share);
  State next = state_;
  if (level <= p_.empty_level)
    next = State::kNoFood;
  else if (state_ != State::kHasFood &&
           (state_ == State::kUnknown || level > p_.empty_level + p_.hysteresis))
    next = State::kHasFood;
  if (event) *event = "";
  if (next != state_) {
    state_ = next;
    if (event) *event = next == State::kHasFood ? "has_food" : "no_food";
  }
  return level;
}

}  // namespace perception
}  // namespace sigma
