#include "common/rigid_transform.h"

#include <Eigen/SVD>

namespace sigma {

bool fitRigidTransform(const std::vector<Eigen::Vector3d>& src,
                       const std::vector<Eigen::Vector3d>& dst,
                       const std::vector<double>* weights, Eigen::Isometry3d* T) {
  const size_t n = src.size();
  if (n < 3 || dst.size() != n || (weights && weights->size() != n)) return false;
  double wsum = 0;
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), cd = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const double w = weights ? (*weights)[i] : 1.0;
    wsum += w;
    cs += w * src[i];
    cd += w * dst[i];
  }
  if (wsum <= 1e-12) return false;
  cs /= wsum;
  cd /= wsum;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const double w = weights ? (*weights)[i] : 1.0;
    H += w * (src[i] - cs) * (dst[i] - cd).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  // Rank < 2 (all points collinear or coincident): rotation about the line is free.
  if (s[1] <= 1e-9 * std::max(1.0, s[0])) return false;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  T->setIdentity();
  T->linear() = R;
  T->translation() = cd - R * cs;
  return true;
}

}  // namespace sigma
