#include "slam/observation_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace sigma {
namespace slam {

double correspondenceMahalanobis2(const Eigen::Isometry3d& T, const Eigen::Vector3d& P_local,
                                  const Eigen::Matrix3d& C_local, const LandmarkEstimate& l) {
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d d = R * P_local + T.translation() - l.P;
  const Eigen::Matrix3d S = R * C_local * R.transpose() + l.C;
  bool invertible = false;
  Eigen::Matrix3d S_inv;
  double det;
  S.computeInverseAndDetWithCheck(S_inv, det, invertible, 1e-30);
  if (!invertible) return std::numeric_limits<double>::infinity();
  return d.dot(S_inv * d);
}

double observationLogLikelihood(const Eigen::Isometry3d& T, const std::vector<Correspondence>& z,
                                const SharedLandmarkMap& map, double max_innovation) {
  double ll = 0;
  for (const Correspondence& c : z) {
    const double m2 = correspondenceMahalanobis2(T, c.P_local, c.C_local, map.get(c.landmark));
    ll += -0.5 * std::min(max_innovation, m2);  // NaN/inf distances are capped too
  }
  return ll;
}

double logAddExp(double a, double b) {
  if (a == -std::numeric_limits<double>::infinity()) return b;
  if (b == -std::numeric_limits<double>::infinity()) return a;
  const double m = std::max(a, b);
  return m + std::log1p(std::exp(-std::fabs(a - b)));
}

std::vector<double> normalizeLogWeights(const std::vector<double>& log_w) {
  std::vector<double> w(log_w.size(), 0.0);
  if (log_w.empty()) return w;
  double shift = -std::numeric_limits<double>::infinity();
  for (double v : log_w)
    if (std::isfinite(v)) shift = std::max(shift, v);
  if (!std::isfinite(shift)) {
    std::fill(w.begin(), w.end(), 1.0 / w.size());
    return w;
  }
  double sum = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    w[i] = std::isfinite(log_w[i]) ? std::exp(log_w[i] - shift) : 0.0;
    sum += w[i];
  }
  for (double& v : w) v /= sum;  // sum >= 1: the largest term is exactly 1
  return w;
}

LandmarkEstimate initLandmark(const Eigen::Isometry3d& T, const Eigen::Vector3d& P_local,
                              const Eigen::Matrix3d& C_local) {
  LandmarkEstimate l;
  const Eigen::Matrix3d& R = T.linear();
  l.P = R * P_local + T.translation();
  l.C = R * C_local * R.transpose();
  l.C = 0.5 * (l.C + l.C.transpose());
  return l;
}

void updateLandmark(const Eigen::Isometry3d& T, const Eigen::Vector3d& P_local,
                    const Eigen::Matrix3d& C_local, LandmarkEstimate* l) {
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d z = R * P_local + T.translation();
  const Eigen::Matrix3d Q = R * C_local * R.transpose();
  const Eigen::Matrix3d S = l->C + Q;
  const Eigen::Matrix3d K = l->C * S.inverse();
  l->P += K * (z - l->P);
  const Eigen::Matrix3d C = (Eigen::Matrix3d::Identity() - K) * l->C;
  l->C = 0.5 * (C + C.transpose());
}

}  // namespace slam
}  // namespace sigma
