// Food-tray monitor (thesis §2.6, DIGEST §2.6), ROS-free: the tray is matte black, so the food
// level is the share of non-black pixels, and the reported level is the minimum over a sliding
// history (10 s) so that a hand passing over the tray (which adds non-black pixels) changes
// nothing, while food taken away shows at once. Events: has_food / no_food with hysteresis.
#pragma once
#include <deque>
#include <string>
#include <utility>

#include <opencv2/core/mat.hpp>

namespace sigma {
namespace perception {

// Share in [0, 1] of the pixels of `roi` (whole image if empty) whose grey level (mono8, or
// max of B, G, R for bgr8) is above `black_threshold`. Throws std::runtime_error for other
// image types.
double nonBlackShare(const cv::Mat& image, int black_threshold, const cv::Rect& roi = cv::Rect());

// Minimum of the samples of the last `window` seconds (monotonic deque, amortised O(1)).
class SlidingMin {
 public:
  explicit SlidingMin(double window = 10.0) : window_(window) {}
  // Adds a sample at time t (non-decreasing; an earlier t restarts the history) and returns
  // the minimum over [t - window, t].
  double push(double t, double value);
  double min() const { return q_.empty() ? 0.0 : q_.front().second; }
  bool empty() const { return q_.empty(); }
  void reset() { q_.clear(); }
  void setWindow(double w) { window_ = w; }

 private:
  double window_;
  std::deque<std::pair<double, double>> q_;  // (t, value), values increasing
  double last_t_ = -1e300;
};

struct TrayMonitorParams {
  int black_threshold = 60;     // grey level above which a pixel is not tray [0, 255]
  double window = 10.0;         // history of the minimum [s]
  double empty_level = 0.03;    // level at or below which the tray is empty -> no_food
  double hysteresis = 0.02;     // has_food again only above empty_level + hysteresis
  cv::Rect roi;                 // tray region (empty = whole image)
};

class TrayMonitor {
 public:
  enum class State { kUnknown, kHasFood, kNoFood };
  explicit TrayMonitor(const TrayMonitorParams& p = {}) : p_(p), min_(p.window) {}
  void setParams(const TrayMonitorParams& p);

  // One frame at time t: returns the level (sliding minimum of the share). `event` (if not
  // null) gets "has_food" / "no_food" when the state changes (first frame included), else "".
  double update(double t, const cv::Mat& image, std::string* event = nullptr);
  // Same from an already computed share.
  double updateShare(double t, double share, std::string* event = nullptr);
  State state() const { return state_; }
  double lastShare() const { return share_; }

 private:
  TrayMonitorParams p_;
  SlidingMin min_;
  State state_ = State::kUnknown;
  double share_ = 0;
};

}  // namespace perception
}  // namespace sigma
