// Weighted least-squares rigid transform between 3D point sets (Arun, Huang & Blostein 1987;
// Umeyama 1991, without scale): the pose candidates of the sigma-SLAM/sigma-MCL proposals.
#pragma once
#include <vector>

#include <Eigen/Geometry>

namespace sigma {

// Finds T minimising sum_i w_i ||T * src_i - dst_i||^2 (w = 1 when weights is null).
// Returns false (T untouched) when fewer than 3 points, the weights sum to ~0, or the points
// are degenerate (collinear), so the rotation is not determined.
bool fitRigidTransform(const std::vector<Eigen::Vector3d>& src,
                       const std::vector<Eigen::Vector3d>& dst,
                       const std::vector<double>* weights, Eigen::Isometry3d* T);

}  // namespace sigma
