// Pairs two image streams by stamp (a colour image and its registered depth arrive on two
// topics in any order). Header-only; not thread-safe (callers hold their own mutex).
#pragma once
#include <cmath>
#include <deque>
#include <functional>

#include <sensor_msgs/Image.h>

namespace sigma {
namespace perception {

class StampPairer {
 public:
  using Pair = std::function<void(const sensor_msgs::ImageConstPtr&, const sensor_msgs::ImageConstPtr&)>;
  // `unpaired` is called with an image given up on (its depth never came).
  StampPairer(double tolerance, Pair pair, std::function<void(const sensor_msgs::ImageConstPtr&)> unpaired)
      : tol_(tolerance), pair_(std::move(pair)), unpaired_(std::move(unpaired)) {}
  void setTolerance(double t) { tol_ = t; }
  void addImage(const sensor_msgs::ImageConstPtr& m) { push(&images_, m); }
  void addDepth(const sensor_msgs::ImageConstPtr& m) { push(&depths_, m); }

 private:
  void push(std::deque<sensor_msgs::ImageConstPtr>* q, const sensor_msgs::ImageConstPtr& m) {
    q->push_back(m);
    if (q->size() > kQueue) q->pop_front();
    run();
  }
  void run() {
    while (!images_.empty()) {
      const sensor_msgs::ImageConstPtr img = images_.front();
      sensor_msgs::ImageConstPtr depth;
      for (const auto& d : depths_)
        if (std::abs((d->header.stamp - img->header.stamp).toSec()) <= tol_) depth = d;
      if (!depth) {
        const bool newer = !depths_.empty() &&
                           (depths_.back()->header.stamp - img->header.stamp).toSec() > tol_;
        if (!newer && images_.size() < kQueue) return;  // wait for its depth
        images_.pop_front();
        unpaired_(img);
        continue;
      }
      images_.pop_front();
      while (!depths_.empty() && depths_.front()->header.stamp <= depth->header.stamp)
        depths_.pop_front();
      pair_(img, depth);
    }
  }
  static constexpr size_t kQueue = 5;
  double tol_;
  Pair pair_;
  std::function<void(const sensor_msgs::ImageConstPtr&)> unpaired_;
  std::deque<sensor_msgs::ImageConstPtr> images_, depths_;
};

}  // namespace perception
}  // namespace sigma
