// Linear step of the visual odometry (thesis §5.4.1): the essential matrix of two views of
// the reference (left) camera from the normalised 8-point algorithm (Hartley) inside RANSAC,
// for outlier removal and a rotation guess. Eigen only; deterministic for a given seed.
#pragma once
#include <vector>

#include <Eigen/Core>

namespace sigma {

struct EssentialRansacParams {
  int max_iterations = 300;    // RANSAC iterations at most (adaptive stop before)
  double confidence = 0.999;   // adaptive stop: P(at least one outlier-free sample)
  double threshold_px = 1.0;   // Sampson distance of an inlier [px]
  double focal_px = 1.0;       // focal length that converts normalised units to pixels
  unsigned seed = 0;           // sampling seed
};

struct EssentialResult {
  bool ok = false;                     // false: fewer than 8 points or no model with 8 inliers
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();  // x_cur^T E x_prev = 0 (normalised coords)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // x_cur = R x_prev + t (rotation part)
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // unit translation direction
  std::vector<bool> inliers;
  int num_inliers = 0;
  int iterations = 0;
};

// Normalised 8-point essential matrix from >= 8 correspondences (normalised camera
// coordinates x = K^-1 p), projected onto the essential manifold (singular values 1, 1, 0).
Eigen::Matrix3d essentialEightPoint(const std::vector<Eigen::Vector2d>& prev,
                                    const std::vector<Eigen::Vector2d>& cur,
                                    const std::vector<int>& indices);
// Sampson distance of a correspondence to E [normalised units].
double sampsonDistance(const Eigen::Matrix3d& E, const Eigen::Vector2d& prev,
                       const Eigen::Vector2d& cur);
// Decomposes E into the (R, t) of the four candidates that puts most `inliers` in front of
// both cameras. Returns the number of points in front.
int decomposeEssential(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& prev,
                       const std::vector<Eigen::Vector2d>& cur, const std::vector<bool>& inliers,
                       Eigen::Matrix3d* R, Eigen::Vector3d* t);

EssentialResult estimateEssentialRansac(const std::vector<Eigen::Vector2d>& prev,
                                        const std::vector<Eigen::Vector2d>& cur,
                                        const EssentialRansacParams& params);

}  // namespace sigma
