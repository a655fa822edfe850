#include "mcl/observation_model.h"

#include <algorithm>
#include <cmath>

namespace sigma {
namespace mcl {
namespace {

// e^T C^-1 e for a symmetric 3x3 C by its adjugate (6 cofactors, one division) instead of a
// full inverse; +inf when C is not positive definite or the result is not finite.
inline double quadInverseSym(const Eigen::Matrix3d& C, const Eigen::Vector3d& e) {
  const double a = C(0, 0), b = 0.5 * (C(0, 1) + C(1, 0)), c = 0.5 * (C(0, 2) + C(2, 0));
  const double d = C(1, 1), f = 0.5 * (C(1, 2) + C(2, 1)), g = C(2, 2);
  const double A = d * g - f * f, B = c * f - b * g, D = b * f - c * d;
  const double E = a * g - c * c, F = b * c - a * f, G = a * d - b * b;
  const double det = a * A + b * B + c * D;
  const double x = e.x(), y = e.y(), z = e.z();
  const double q = A * x * x + E * y * y + G * z * z + 2 * (B * x * y + D * x * z + F * y * z);
  const double d2 = q / det;
  return det > 0 && std::isfinite(d2) && d2 >= 0 ? d2 : std::numeric_limits<double>::infinity();
}

}  // namespace

double ObservationModel::mahalanobis2(const Eigen::Isometry3d& T, const Correspondence& c) const {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d e = R * c.P_obs + T.translation() - c.P_map;
  Eigen::Matrix3d C = c.C_map;
  if (params_.include_view_covariance) C += R * c.C_obs * R.transpose();
  C.diagonal().array() += params_.min_variance;
  return quadInverseSym(C, e);
}

ObservationScore ObservationModel::score(const Eigen::Isometry3d& T,
                                         const std::vector<Correspondence>& corr) const {
  ObservationScore s;
  double sum = 0;
  for (const auto& c : corr) {
    const double d2 = mahalanobis2(T, c);
    if (d2 < params_.outlier_d2) {
      ++s.inliers;
      sum += d2;
    } else {
      sum += params_.outlier_d2;
    }
  }
  s.log_likelihood = -0.5 * sum;
  return s;
}

std::vector<Eigen::Matrix3d> ObservationModel::informationAt(
    const Eigen::Matrix3d& R, const std::vector<Correspondence>& corr) const {
  std::vector<Eigen::Matrix3d> W;
  W.reserve(corr.size());
  for (const auto& c : corr) {
    Eigen::Matrix3d C = c.C_map;
    if (params_.include_view_covariance) C += R * c.C_obs * R.transpose();
    C.diagonal().array() += params_.min_variance;
    W.push_back(C.inverse());
  }
  return W;
}

ObservationScore ObservationModel::score(const Eigen::Isometry3d& T,
                                         const std::vector<Correspondence>& corr,
                                         const std::vector<Eigen::Matrix3d>& W) const {
  ObservationScore s;
  double sum = 0;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  for (size_t b = 0; b < corr.size(); ++b) {
    const Eigen::Vector3d e = R * corr[b].P_obs + t - corr[b].P_map;
    const double d2 = e.dot(W[b] * e);
    if (d2 < params_.outlier_d2) {
      ++s.inliers;
      sum += d2;
    } else {
      sum += params_.outlier_d2;
    }
  }
  s.log_likelihood = -0.5 * sum;
  return s;
}

double logSumExp(const std::vector<double>& v) {
  if (v.empty()) return -std::numeric_limits<double>::infinity();
  const double m = *std::max_element(v.begin(), v.end());
  if (!std::isfinite(m)) return m;
  double s = 0;
  for (double x : v) s += std::exp(x - m);
  return m + std::log(s);
}

}  // namespace mcl
}  // namespace sigma
