// Per-match local refinement of SIFT correspondences between two views (no global model):
// for each match the local affine map between the views is predicted from the two keypoints'
// scales and orientations (a similarity), then refined by ECC image alignment
// (cv::findTransformECC, MOTION_AFFINE) of a square patch of image 1 around the first
// keypoint against image 2. The second point is replaced by the refined affine image of the
// first point; matches whose alignment fails to converge, leaves its basin or ends with a low
// zero-mean normalised cross-correlation (ZNCC) are dropped. ROS-free, deterministic.
#pragma once
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/types.hpp>

namespace sigma {

struct AffineRefineParams {
  int half_window = 15;      // patch of image 1 is (2w+1)^2 pixels around the keypoint
  double min_zncc = 0.9;     // keep a match only if the aligned patches correlate this well
  int max_iterations = 50;   // ECC iterations
  double epsilon = 1e-4;     // ECC convergence: correlation increment
  int gauss_filter = 5;      // Gaussian blur (odd kernel size) applied by ECC before aligning
  double max_shift = 8.0;    // [px] refined point may move at most this far from keypoint 2
};

struct RefinedMatch {
  int index = -1;            // index into the input `matches`
  cv::Point2f p1, p2;        // p1 = keypoint in image 1, p2 = refined point in image 2
  double zncc = 0;           // ECC correlation of the aligned patches
  cv::Matx23f affine;        // image-1 pixel -> image-2 pixel, valid near p1
};

struct RefineStats {
  int input = 0;
  int border = 0;            // patch of image 1 not inside the image
  int not_converged = 0;     // ECC threw (singular / diverged)
  int low_zncc = 0;
  int too_far = 0;           // moved more than max_shift
};

// matches: queryIdx into kp1 (image 1), trainIdx into kp2 (image 2). Images 8-bit grey or BGR
// (any size). Returns the kept, refined matches in input order. Throws std::invalid_argument
// on empty images or out-of-range match indices.
std::vector<RefinedMatch> refineMatchesAffine(const cv::Mat& image1, const cv::Mat& image2,
                                              const std::vector<cv::KeyPoint>& kp1,
                                              const std::vector<cv::KeyPoint>& kp2,
                                              const std::vector<cv::DMatch>& matches,
                                              const AffineRefineParams& params = {},
                                              RefineStats* stats = nullptr);

}  // namespace sigma
