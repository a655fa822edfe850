// OpenCV Haar/LBP cascade face detector behind the skin detector's interface (FaceCandidate):
// boxes from cv::CascadeClassifier::detectMultiScale on the equalised grey image, each box's
// depth = median valid depth of its central half, position = box centre at that depth,
// score = 1. Cascade files: Debian's opencv-data (/usr/share/opencv4/haarcascades,
// lbpcascades). The OpenCV objdetect header stays in the .cc.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "perception/face_detector.h"

namespace sigma {
namespace perception {

struct CascadeParams {
  std::string file = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
  double scale_factor = 1.1;
  int min_neighbors = 3;
  int min_size = 12;  // [px] smallest face
  bool equalize = true;
};

class CascadeFaceDetector {
 public:
  // Throws std::runtime_error("<file>: cannot load the cascade") when it does not load.
  explicit CascadeFaceDetector(const CascadeParams& p = {});
  ~CascadeFaceDetector();
  const CascadeParams& params() const { return p_; }
  // Same inputs and checks as FaceDetector::detect; boxes without depth get depth 0 and are
  // still reported (position zero). Largest box first.
  std::vector<FaceCandidate> detect(const cv::Mat& bgr, const cv::Mat& depth,
                                    const Intrinsics& K) const;

 private:
  CascadeParams p_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace perception
}  // namespace sigma
