// SIFT matching between two views that are not a rectified stereo pair (relocalisation,
// loop closure, registering a poster or a wall): Lowe ratio test + mutual best match, then
// per-match affine refinement (match_refinement.h), then optionally geometric verification
// against one homography fitted by seeded RANSAC (a planar scene, or a camera that only
// rotates). ROS-free, deterministic for the same inputs and seed.
//
// The homography check is a model of the whole scene: correct matches on surfaces off the
// dominant plane are dropped with the wrong ones. Use it only when one plane is what matters.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "features/match_refinement.h"

namespace sigma {

struct ViewMatchParams {
  double ratio = 0.8;      // Lowe ratio: best < ratio * second-best descriptor distance
  bool mutual = true;      // keep only matches that are also best from image 2 to image 1
  bool refine = true;      // refineMatchesAffine (drops matches it cannot align)
  AffineRefineParams refine_params;
  // --- optional planar verification ---
  bool homography = false;         // fit one homography and keep its inliers
  double ransac_threshold = 1.0;   // [px] RANSAC inlier threshold (transfer error in image 2);
                                   // tight, because refined points are ~0.1 px accurate
  double inlier_threshold = 2.0;   // [px] final inliers w.r.t. the least-squares refit
  int ransac_iterations = 10000;   // upper bound (stops earlier at `confidence`)
  double confidence = 0.9999;
  uint64_t seed = 1;               // RANSAC sampling seed
};

struct ViewMatch {
  int index1 = -1, index2 = -1;  // keypoint indices in image 1 / image 2
  cv::Point2f p1, p2;            // p2 is the refined point when refinement is on
  float distance = 0;            // descriptor L2 distance
  double zncc = 0;               // refinement correlation (0 when not refined)
};

struct ViewMatchResult {
  std::vector<ViewMatch> matches;  // the kept matches, in image-1 keypoint order
  int ratio_mutual = 0;            // matches after the ratio and mutual tests
  int refined = 0;                 // after refinement (= ratio_mutual when refine is off)
  int ransac_inliers = 0;          // RANSAC consensus (homography only)
  bool homography_found = false;
  cv::Matx33d homography = cv::Matx33d::eye();  // image 1 -> image 2, when found
  RefineStats refine_stats;
};

// Lowe ratio + optional mutual-best matching of two descriptor sets (CV_32F rows), by brute
// force L2. queryIdx indexes d1, trainIdx d2; sorted by queryIdx.
std::vector<cv::DMatch> matchDescriptors(const cv::Mat& d1, const cv::Mat& d2, double ratio,
                                         bool mutual);

// |H a - b| in image-2 pixels (infinite when a maps to infinity).
double transferError(const cv::Matx33d& H, const cv::Point2f& a, const cv::Point2f& b);

// Seeded RANSAC homography p1 -> p2 (threshold = params.ransac_threshold), least-squares refit
// on its inliers, final inliers within params.inlier_threshold of the refit. Returns false
// (inliers all zero) when fewer than 4 points or no model is found. Throws
// std::invalid_argument when p1 and p2 differ in length.
bool fitHomography(const std::vector<cv::Point2f>& p1, const std::vector<cv::Point2f>& p2,
                   const ViewMatchParams& params, cv::Matx33d* homography,
                   std::vector<uint8_t>* inliers, int* ransac_inliers = nullptr);

// The whole pipeline on keypoints/descriptors already extracted from image1 and image2
// (e.g. SiftStereoMatcher::extract). Images 8-bit grey or BGR; they are used only by the
// refinement. Throws std::invalid_argument on mismatched keypoint/descriptor counts.
ViewMatchResult matchViews(const cv::Mat& image1, const cv::Mat& image2,
                           const std::vector<cv::KeyPoint>& kp1, const cv::Mat& d1,
                           const std::vector<cv::KeyPoint>& kp2, const cv::Mat& d2,
                           const ViewMatchParams& params = {});

}  // namespace sigma
