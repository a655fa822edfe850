#include "perception/cascade_face_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace sigma {
namespace perception {

struct CascadeFaceDetector::Impl {
  mutable cv::CascadeClassifier cascade;
};

CascadeFaceDetector::CascadeFaceDetector(const CascadeParams& p) : p_(p), impl_(new Impl) {
  if (!(p.scale_factor > 1.0)) throw std::runtime_error("cascade: scale_factor must be > 1");
  bool ok = false;
  try {
    ok = impl_->cascade.load(p.file);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || impl_->cascade.empty())
    throw std::runtime_error(p.file + ": cannot load the cascade (install opencv-data?)");
}

CascadeFaceDetector::~CascadeFaceDetector() = default;

std::vector<FaceCandidate> CascadeFaceDetector::detect(const cv::Mat& bgr, const cv::Mat& depth,
                                                       const Intrinsics& K) const {
  if (bgr.type() != CV_8UC3)
    throw std::runtime_error("cascade face detector: the image must be 8-bit BGR (3 channels)");
  if (depth.empty() || depth.type() != CV_32FC1 || depth.size() != bgr.size())
    throw std::runtime_error("cascade face detector: depth must be CV_32FC1 metres of the image's size");
  if (!(K.fx > 0) || !(K.fy > 0))
    throw std::runtime_error("cascade face detector: focal lengths must be > 0");
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  if (p_.equalize) cv::equalizeHist(grey, grey);
  std::vector<cv::Rect> boxes;
  impl_->cascade.detectMultiScale(grey, boxes, p_.scale_factor, p_.min_neighbors, 0,
                                  cv::Size(p_.min_size, p_.min_size));
  std::vector<FaceCandidate> out;
  std::vector<float> z;
  for (const cv::Rect& b : boxes) {
    FaceCandidate c;
    c.box = b;
    c.u = b.x + 0.5 * b.width;
    c.v = b.y + 0.5 * b.height;
    c.area = b.area();
    const cv::Rect inner(b.x + b.width / 4, b.y + b.height / 4, std::max(1, b.width / 2),
                         std::max(1, b.height / 2));
    z.clear();
    for (int y = inner.y; y < inner.y + inner.height; ++y)
      for (int x = inner.x; x < inner.x + inner.width; ++x) {
        const float d = depth.at<float>(y, x);
        if (std::isfinite(d) && d > 0) z.push_back(d);
      }
    c.depth_pixels = static_cast<int>(z.size());
    if (!z.empty()) {
      std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
      c.depth = z[z.size() / 2];
      c.position = Eigen::Vector3d((c.u - K.cx) * c.depth / K.fx, (c.v - K.cy) * c.depth / K.fy,
                                   c.depth);
    }
    c.score = 1.0;
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const FaceCandidate& a, const FaceCandidate& b) { return a.area > b.area; });
  return out;
}

}  // namespace perception
}  // namespace sigma
