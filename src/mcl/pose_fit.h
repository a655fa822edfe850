// Non-linear (Levenberg-Marquardt) camera pose from 3D-3D correspondences, minimising the
// Mahalanobis error of Eq. 5.5: sum_b e_b^T C_b^{-1} e_b, e_b = R P_obs + T - P_map. This is the
// candidate generator of the dual proposal (§5.5) and of the single-frame RANSAC localizer
// (§5.6). As in §5.5 it starts from zero rotation and translation (identity) by default, with no
// robust linear step; `start_from_rigid_fit` starts instead from the closed-form weighted
// Arun/Umeyama fit of the same points (common/rigid_transform.h).
// The pose is updated as R <- Exp(w) R, T <- T + dT (perturbation in the map frame); the
// covariance is (J^T C^-1 J)^-1 in that tangent, ordered [dT_x, dT_y, dT_z, w_x, w_y, w_z]
// (the ROS PoseWithCovariance order).
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "mcl/correspondences.h"

namespace sigma {
namespace mcl {

struct PoseFitParams {
  int max_iterations = 40;
  double initial_lambda = 1e-3;     // LM damping, relative to diag(J^T W J)
  double step_tolerance = 1e-7;     // stop when |step| (rad, m) is below this
  bool include_view_covariance = true;  // C_b = C_map + R C_obs R^T (as the observation model)
  bool start_from_rigid_fit = false;    // default: start from identity (thesis §5.5)
  double min_variance = 1e-8;
};

struct PoseFit {
  bool ok = false;  // false: fewer than 3 points, degenerate, or non-finite
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_map_cam
  Matrix6d covariance = Matrix6d::Identity();
  double cost = 0;  // sum of squared Mahalanobis errors at the solution
  int iterations = 0;
};

// Fits the pose to correspondences corr[idx[0..]] (all of corr if idx is null).
PoseFit fitPose(const std::vector<Correspondence>& corr, const std::vector<int>* idx,
                const PoseFitParams& params = {},
                const Eigen::Isometry3d& start = Eigen::Isometry3d::Identity());

// Exp map of a rotation vector.
Eigen::Matrix3d expSO3(const Eigen::Vector3d& w);

}  // namespace mcl
}  // namespace sigma
