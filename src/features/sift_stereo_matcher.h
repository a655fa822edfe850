// SIFT stereo matching (thesis §5.3, DIGEST §6.3): SIFT keypoints in both images, matched
// under the epipolar constraint of the calibrated pair, triangulated to 3D points in the left
// optical frame with a 3x3 covariance propagated from pixel noise. ROS-free, deterministic.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "common/stereo_camera.h"
#include "common/stereo_frame.h"

namespace sigma {

class StereoRectification;  // features/stereo_calibration.h

struct SiftStereoParams {
  // --- SIFT (cv::SIFT::create) ---
  int max_keypoints = 600;          // per image, strongest kept (0 = all), for an image of
                                    // keypoint_reference_area pixels:
  int keypoint_reference_area = 76800;  // larger images keep max_keypoints * area / this
                                    // (the budget scales with the image; 0 = fixed budget)
  int octave_layers = 3;            // DoG layers per octave
  int first_octave = -1;            // -1: cv::SIFT's own pyramid, which starts from the image
                                    // doubled (octave -1, 3/4 of its work); 0: start at the
                                    // image's own resolution (SIFT runs on the image halved,
                                    // which cv::SIFT doubles back: the same octave 0 and up,
                                    // the finest keypoints dropped, ~4x less work)
  double contrast_threshold = 0.03; // DoG contrast threshold (lower = more keypoints)
  double edge_threshold = 10;       // principal-curvature ratio for edge rejection
  double sift_sigma = 1.6;          // Gaussian of octave 0
  // --- matching ---
  double ratio = 0.8;               // Lowe ratio: best < ratio * second-best distance
  bool mutual = true;               // keep only mutual best matches (left->right and back)
  double max_descriptor_distance = 350;  // absolute L2 cap on 0..255 descriptors (0 = off)
  double row_tolerance = 1.5;       // rectified pairs: |v_left - v_right| <= tol [px]
  double epipolar_tolerance = 2.0;  // unrectified pairs: distance to epipolar line [px]
  double min_disparity = 0.5;       // [px]; > 0 keeps points in front of the camera
  double max_disparity = 96;        // [px]; bounds the nearest depth (fx*baseline/max)
  double max_scale_ratio = 1.6;     // left/right SIFT size ratio allowed (0 = off)
  // --- subpixel disparity (both paths; raw pairs on the rectified images) ---
  bool subpixel = true;             // refine disparity by ZNCC + parabola along the row
  int subpixel_half_window = 3;     // ZNCC patch (2w+1)^2
  double subpixel_min_zncc = 0.7;   // below this, keep the keypoint disparity
  // --- disparity uniqueness (repetitive texture: tiles, chessboards, window rows) ---
  double uniqueness_ratio = 0.98;   // drop a match when the ZNCC profile of its left patch
                                    // along the right row has another peak (> 2 px away, over
                                    // the whole disparity range) >= ratio * its own peak (0 = off)
  int uniqueness_half_window = 4;   // ZNCC patch (2w+1)^2 of that check
  // --- uncertainty ---
  double pixel_sigma = 0.5;         // std of u and v [px]
  double disparity_sigma = 0.35;    // std of the disparity [px]
};

// Per-pair diagnostics.
struct StereoMatchStats {
  int candidates = 0;       // left keypoints with at least one epipolar candidate
  int ratio_rejected = 0;   // failed the ratio test or absolute distance cap
  int mutual_rejected = 0;  // not mutual best
  int subpixel_refined = 0; // disparities refined by ZNCC
  int ambiguous = 0;        // dropped by the disparity uniqueness check
  double extract_ms = 0, match_ms = 0;
  double checks_ms = 0;     // of match_ms: uniqueness check + subpixel refinement
};

class SiftStereoMatcher {
 public:
  explicit SiftStereoMatcher(const SiftStereoParams& params = {}) : params_(params) {}

  const SiftStereoParams& params() const { return params_; }
  void setParams(const SiftStereoParams& params) { params_ = params; }

  // Rectified pair (8-bit grey or BGR, same size as cam). Throws std::invalid_argument on
  // empty or mismatched images. Features sorted by (v_left, u_left).
  StereoFrame match(const cv::Mat& left, const cv::Mat& right, const StereoCamera& cam,
                    StereoMatchStats* stats = nullptr) const;
  // Unrectified (raw) pair: keypoints are undistorted, candidates must lie within
  // epipolar_tolerance of the epipolar line given by the calibration, and the output pixels
  // are in the rectified geometry of `rect` (rect.camera()).
  StereoFrame matchUnrectified(const cv::Mat& left, const cv::Mat& right,
                               const StereoRectification& rect,
                               StereoMatchStats* stats = nullptr) const;

  // SIFT keypoints and 0..255 descriptors (CV_32F, one row per keypoint) of one image
  // (8-bit grey or BGR). Thread-safe (match() extracts the two images concurrently).
  // The keypoint budget for an image of width x height pixels (0 = all).
  int keypointBudget(int width, int height) const;
  void extract(const cv::Mat& image, std::vector<cv::KeyPoint>* keypoints,
               cv::Mat* descriptors) const;
  // extract() of both images of a pair, concurrently.
  void extractPair(const cv::Mat& left, const cv::Mat& right, std::vector<cv::KeyPoint>* kl,
                   cv::Mat* dl, std::vector<cv::KeyPoint>* kr, cv::Mat* dr) const;

  // Covariance of the triangulated point of (u, v, d) from the configured pixel noise.
  Eigen::Matrix3d pointCovariance(const StereoCamera& cam, double u, double v, double d) const;

 private:
  // Triangulated point, its covariance, SIFT scale/orientation and 0..255 descriptor of the
  // left keypoint `key` at rectified (u, v) with disparity d.
  void fillPointAndKey(const StereoCamera& cam, double u, double v, double d,
                       const cv::KeyPoint& key, const float* descriptor, StereoFeature* f) const;
  SiftStereoParams params_;
};

// Draws left|right side by side with a line per match (debug image, BGR).
cv::Mat drawStereoMatches(const cv::Mat& left, const cv::Mat& right, const StereoFrame& frame);

}  // namespace sigma
