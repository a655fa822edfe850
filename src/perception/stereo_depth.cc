#include "perception/stereo_depth.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace sigma {
namespace perception {

cv::Mat stereoDepth(const cv::Mat& left, const cv::Mat& right, double fx, double baseline,
                    const StereoDepthParams& p) {
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1 || left.size() != right.size())
    throw std::runtime_error("stereoDepth: need two 8-bit grey images of one size");
  const int nd = std::max(16, (p.num_disparities + 15) / 16 * 16);
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, nd, p.block_size);
  const int b = p.block_size;
  sgbm->setP1(8 * b * b);
  sgbm->setP2(32 * b * b);
  sgbm->setUniquenessRatio(p.uniqueness);
  sgbm->setSpeckleWindowSize(50);
  sgbm->setSpeckleRange(2);
  cv::Mat disp16;
  sgbm->compute(left, right, disp16);
  cv::Mat depth(left.size(), CV_32FC1, cv::Scalar(0));
  const double fb = fx * baseline * 16.0;
  for (int y = 0; y < disp16.rows; ++y) {
    const int16_t* d = disp16.ptr<int16_t>(y);
    float* z = depth.ptr<float>(y);
    for (int x = 0; x < disp16.cols; ++x)
      if (d[x] > 8) z[x] = static_cast<float>(fb / d[x]);  // disparity > 0.5 px
  }
  return depth;
}

}  // namespace perception
}  // namespace sigma
