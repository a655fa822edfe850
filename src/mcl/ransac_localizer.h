// Single-frame localization by adaptive RANSAC (thesis §5.6, after Se, Lowe & Little 2001):
// pose hypotheses from random minimal subsets of the frame's map correspondences (the same LM
// fit as the dual proposal), scored by Eq. 5.5 / their support (correspondences with
// d^2 < outlier_d2). The first hypothesis whose support reaches `accept_inlier_fraction` is
// accepted; otherwise the iteration count adapts to the best inlier ratio eps seen so far,
// N = log(1 - confidence) / log(1 - eps^m) (no fixed 10 samples as in [SLL01]). The winner is
// refitted on its inliers. Accurate from one frame, but with a high variance for tracking.
#pragma once
#include <random>
#include <string>
#include <vector>

#include "mcl/correspondences.h"
#include "mcl/observation_model.h"
#include "mcl/pose_fit.h"

namespace sigma {
namespace mcl {

struct RansacParams {
  int subset_size = 3;
  double confidence = 0.99;
  int max_iterations = 1000;
  double accept_inlier_fraction = 0.7;  // accept at once when this share of matches agree
  int min_support = 8;                  // fewer inliers: no answer
  PoseFitParams fit;
};

struct RansacResult {
  bool success = false;
  std::string message;  // why not, or a summary
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_map_cam
  Matrix6d covariance = Matrix6d::Identity();  // tangent [dT, w], ROS order
  int support = 0;
  int iterations = 0;
  int correspondences = 0;
};

RansacResult localizeSingleFrame(const std::vector<Correspondence>& corr,
                                 const ObservationModel& obs, const RansacParams& params,
                                 std::mt19937_64& rng);

}  // namespace mcl
}  // namespace sigma
