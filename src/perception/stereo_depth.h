// Dense depth from a rectified grey stereo pair (OpenCV StereoSGBM, as the dense mapper of
// src/slam): the "stereo depth" the face detector averages and the people map lifts skin
// pixels with. OpenCV's calib3d header stays in the .cc.
#pragma once
#include <opencv2/core/mat.hpp>

namespace sigma {
namespace perception {

struct StereoDepthParams {
  int num_disparities = 64;  // search range (rounded up to a multiple of 16) [px]
  int block_size = 7;
  int uniqueness = 10;       // SGBM uniqueness ratio [%]
};

// CV_32FC1 depth [m] = fx * baseline / disparity of the left image, 0 where SGBM found none.
// Throws std::runtime_error unless both images are CV_8UC1 of one size.
cv::Mat stereoDepth(const cv::Mat& left, const cv::Mat& right, double fx, double baseline,
                    const StereoDepthParams& p = {});

}  // namespace perception
}  // namespace sigma
