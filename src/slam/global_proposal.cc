#include "slam/global_proposal.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "common/rigid_transform.h"

namespace sigma {
namespace slam {

bool GlobalProposal::build(const std::vector<Correspondence>& z, const SharedLandmarkMap& map,
                           const GlobalProposalParams& p, std::mt19937_64& rng) {
  valid_ = false;
  candidates_.clear();
  const int n = static_cast<int>(z.size());
  const int k = std::max(3, p.subset);
  if (n < std::max(k, p.min_correspondences)) return false;

  std::vector<double> weight(n);
  for (int i = 0; i < n; ++i)
    weight[i] = 1.0 / std::max(1e-12, z[i].C_local.trace() + map.get(z[i].landmark).C.trace());

  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  std::vector<Eigen::Vector3d> src(k), dst(k);
  std::vector<double> w(k);
  for (int c = 0; c < p.candidates; ++c) {
    for (int j = 0; j < k; ++j) {  // partial Fisher-Yates: k distinct correspondences
      std::uniform_int_distribution<int> pick(j, n - 1);
      std::swap(idx[j], idx[pick(rng)]);
      const Correspondence& cj = z[idx[j]];
      src[j] = cj.P_local;
      dst[j] = map.get(cj.landmark).P;
      w[j] = weight[idx[j]];
    }
    PoseCandidate h;
    if (!fitRigidTransform(src, dst, &w, &h.pose)) continue;
    h.log_likelihood = observationLogLikelihood(h.pose, z, map, p.max_innovation);
    candidates_.push_back(h);
  }
  if (candidates_.empty()) return false;

  // The best candidate, refined by weighted least squares over its inliers (d^2 < T_l), is the
  // centre; the covariance is the candidates' weighted spread around it plus the Laplace
  // approximation of Eq. 6.5 at the centre, (sum_k J_k^T S_k^-1 J_k)^-1 with
  // J_k = [-R [P^L_k]x, R] (local rotation, translation), inflated, plus a floor.
  std::vector<double> lls;
  for (const auto& h : candidates_) lls.push_back(h.log_likelihood);
  const size_t best = std::max_element(lls.begin(), lls.end()) - lls.begin();
  Eigen::Isometry3d ref = candidates_[best].pose;
  // Gauss-Newton on sum_k d_k^T S_k^-1 d_k over the inliers (the mode of Eq. 6.5 near the
  // best candidate), with the local right perturbation T * exp(δ).
  Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
  double best_ll = candidates_[best].log_likelihood;
  for (int iter = 0; iter < p.refine_iterations + 1; ++iter) {
    info.setZero();
    Vector6d g = Vector6d::Zero();
    const Eigen::Matrix3d R = ref.linear();
    for (int i = 0; i < n; ++i) {
      const LandmarkEstimate& l = map.get(z[i].landmark);
      const Eigen::Vector3d& q = z[i].P_local;
      const Eigen::Vector3d d = ref * q - l.P;
      const Eigen::Matrix3d S_inv = (R * z[i].C_local * R.transpose() + l.C).inverse();
      if (d.dot(S_inv * d) >= p.max_innovation) continue;
      Eigen::Matrix3d px;
      px << 0, -q.z(), q.y(), q.z(), 0, -q.x(), -q.y(), q.x(), 0;
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>() = -R * px;
      J.rightCols<3>() = R;
      info += J.transpose() * S_inv * J;
      g += J.transpose() * S_inv * d;
    }
    if (iter == p.refine_iterations) break;  // last pass: information at the final centre
    Eigen::FullPivLU<Matrix6d> lu(info);
    if (lu.rank() < 6) break;
    const Vector6d delta = -lu.solve(g);
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = Eigen::AngleAxisd(delta.head<3>().norm(),
                                      delta.head<3>().norm() > 0 ? delta.head<3>().normalized()
                                                                 : Eigen::Vector3d::UnitX())
                        .toRotationMatrix();
    step.translation() = delta.tail<3>();
    const Eigen::Isometry3d cand = ref * step;
    const double ll = observationLogLikelihood(cand, z, map, p.max_innovation);
    if (ll < best_ll) break;
    best_ll = ll;
    ref = cand;
  }
  const std::vector<double> cw = normalizeLogWeights(lls);
  Matrix6d cov = Matrix6d::Zero();
  for (size_t j = 0; j < candidates_.size(); ++j) {
    const Vector6d x = wrapAngles(rpyXyzFromPose(ref.inverse() * candidates_[j].pose));
    cov += cw[j] * x * x.transpose();
  }
  Eigen::FullPivLU<Matrix6d> lu(info);
  if (lu.isInvertible()) cov += p.laplace_inflation * lu.inverse();
  for (int i = 0; i < 3; ++i) cov(i, i) += p.min_sigma_rot * p.min_sigma_rot;
  for (int i = 3; i < 6; ++i) cov(i, i) += p.min_sigma_trans * p.min_sigma_trans;
  mean_ = ref;
  gauss_ = Gaussian6(Vector6d::Zero(), cov);
  valid_ = true;
  return true;
}

Eigen::Isometry3d GlobalProposal::sample(std::mt19937_64& rng) const {
  return mean_ * poseFromRpyXyz(gauss_.sample(rng));
}

double GlobalProposal::logDensity(const Eigen::Isometry3d& s) const {
  return gauss_.logDensity(wrapAngles(rpyXyzFromPose(mean_.inverse() * s)));
}

double mixtureLogWeight(double log_likelihood, double log_motion, double log_global, double phi) {
  if (phi <= 0) return log_likelihood;
  const double denom = phi >= 1 ? log_global
                                : logAddExp(std::log(phi) + log_global,
                                            std::log1p(-phi) + log_motion);
  return log_likelihood + log_motion - denom;
}

double mixingRatio(double old_share, double threshold, double max_phi) {
  if (!(old_share > threshold)) return 0.0;
  return std::min(max_phi, old_share);
}

}  // namespace slam
}  // namespace sigma
