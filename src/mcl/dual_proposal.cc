#include "mcl/dual_proposal.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "mcl/resampling.h"

namespace sigma {
namespace mcl {

std::vector<int> randomSubset(int n, int k, std::mt19937_64& rng) {
  std::vector<int> out;
  while (static_cast<int>(out.size()) < k) {
    const int i = std::uniform_int_distribution<int>(0, n - 1)(rng);
    if (std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  }
  return out;
}

Eigen::Isometry3d perturbPose(const Eigen::Isometry3d& pose, const Matrix6d& cov,
                              std::mt19937_64& rng) {
  Eigen::LLT<Matrix6d> llt(0.5 * (cov + cov.transpose()) + 1e-12 * Matrix6d::Identity());
  if (llt.info() != Eigen::Success) return pose;
  std::normal_distribution<double> N01;
  Vector6d z;
  for (int k = 0; k < 6; ++k) z[k] = N01(rng);
  const Vector6d v = llt.matrixL() * z;
  Eigen::Isometry3d out = pose;
  out.linear() = expSO3(v.tail<3>()) * pose.linear();
  out.translation() += v.head<3>();
  return out;
}

void DualProposal::generate(const std::vector<Correspondence>& corr, std::mt19937_64& rng) {
  cands_.clear();
  cdf_.clear();
  comps_.clear();
  log_pi_ = -std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(corr.size());
  if (n < std::max(params_.min_correspondences, params_.subset_size)) return;
  const double cap = obs_.params().outlier_d2;
  // Subset fits, scored by Eq. 5.5.
  for (int j = 0; j < params_.candidates; ++j) {
    const auto subset = randomSubset(n, params_.subset_size, rng);
    const PoseFit fit = fitPose(corr, &subset, params_.fit);
    if (!fit.ok) continue;
    PoseCandidate c;
    c.pose = fit.pose;
    c.covariance = fit.covariance * params_.spread_scale;
    const ObservationScore s = obs_.score(c.pose, corr);
    c.log_likelihood = s.log_likelihood;
    c.inliers = s.inliers;
    cands_.push_back(c);
  }
  // Refit the best `refine_top` (by support) on the correspondences they explain; candidates
  // within 3 cm / 1 deg of an already refitted one share its refit.
  if (params_.refine_min_inliers > 0 && !cands_.empty()) {
    std::vector<size_t> order(cands_.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return cands_[a].inliers > cands_[b].inliers; });
    std::vector<std::pair<Eigen::Isometry3d, PoseCandidate>> refits;
    std::vector<int> inl;
    int refined = 0;
    for (size_t r = 0; r < order.size(); ++r) {
      PoseCandidate& c = cands_[order[r]];
      if (c.inliers < params_.refine_min_inliers) break;
      bool shared = false;
      for (const auto& done : refits)
        if ((done.first.translation() - c.pose.translation()).norm() < 0.03 &&
            Eigen::AngleAxisd(done.first.linear() * c.pose.linear().transpose()).angle() < 0.0175) {
          c = done.second;
          shared = true;
          break;
        }
      if (shared || refined >= params_.refine_top) continue;
      const Eigen::Isometry3d subset_pose = c.pose;
      inl.clear();
      for (int i = 0; i < n; ++i)
        if (obs_.mahalanobis2(c.pose, corr[i]) < cap) inl.push_back(i);
      PoseFitParams rp = params_.fit;
      rp.max_iterations = params_.refine_iterations;
      const PoseFit refit = fitPose(corr, &inl, rp, c.pose);
      ++refined;
      if (refit.ok) {
        const ObservationScore s = obs_.score(refit.pose, corr);
        if (s.log_likelihood >= c.log_likelihood) {
          c.pose = refit.pose;
          c.covariance = refit.covariance * params_.spread_scale;
          c.log_likelihood = s.log_likelihood;
          c.inliers = s.inliers;
        }
      }
      refits.emplace_back(subset_pose, c);
    }
  }
  if (cands_.empty()) return;
  std::vector<double> lw;
  for (const auto& c : cands_) lw.push_back(c.log_likelihood);
  log_pi_ = logSumExp(lw);
  const auto w = normalizeLogWeights(lw);
  double acc = 0;
  for (double v : w) cdf_.push_back(acc += v);
  best_ = std::max_element(lw.begin(), lw.end()) - lw.begin();
  chol_.clear();
  for (const auto& c : cands_) {
    Eigen::LLT<Matrix6d> llt(0.5 * (c.covariance + c.covariance.transpose()) +
                             1e-12 * Matrix6d::Identity());
    chol_.push_back(llt.info() == Eigen::Success ? Matrix6d(llt.matrixL()) : Matrix6d::Zero());
  }
  comps_.clear();
  for (size_t j = 0; j < cands_.size(); ++j) {
    if (w[j] < 1e-9) continue;
    const Matrix6d cov = 0.5 * (cands_[j].covariance + cands_[j].covariance.transpose()) +
                         1e-12 * Matrix6d::Identity();
    Eigen::LDLT<Matrix6d> ldlt(cov);
    if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0).any()) continue;
    Component c;
    c.pose = cands_[j].pose;
    c.R_t = c.pose.linear().transpose();
    c.info = ldlt.solve(Matrix6d::Identity());
    c.log_norm = std::log(w[j]) - 0.5 * (6 * std::log(2 * M_PI) + ldlt.vectorD().array().log().sum());
    comps_.push_back(c);
  }
}

double DualProposal::logDensity(const Eigen::Isometry3d& s) const {
  std::vector<double> terms;
  terms.reserve(comps_.size());
  for (const auto& c : comps_) {
    Vector6d v;
    v.head<3>() = s.translation() - c.pose.translation();
    // Rotation vector for small angles without trigonometry: vee((R - R^T) / 2); components
    // are a few degrees wide, poses beyond 90 deg are pushed far away.
    const Eigen::Matrix3d R = s.linear() * c.R_t;
    v.tail<3>() << 0.5 * (R(2, 1) - R(1, 2)), 0.5 * (R(0, 2) - R(2, 0)), 0.5 * (R(1, 0) - R(0, 1));
    if (R.trace() < 1.0) v.tail<3>() *= 1e3;
    terms.push_back(c.log_norm - 0.5 * v.dot(c.info * v));
  }
  return logSumExp(terms);
}

Eigen::Isometry3d DualProposal::sample(std::mt19937_64& rng) const {
  const double u = std::uniform_real_distribution<double>(0.0, cdf_.back())(rng);
  const size_t j = std::min<size_t>(std::lower_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin(),
                                    cands_.size() - 1);
  std::normal_distribution<double> N01;
  Vector6d z;
  for (int k = 0; k < 6; ++k) z[k] = N01(rng);
  const Vector6d v = chol_[j] * z;
  Eigen::Isometry3d out = cands_[j].pose;
  out.linear() = expSO3(v.tail<3>()) * out.linear();
  out.translation() += v.head<3>();
  return out;
}

}  // namespace mcl
}  // namespace sigma
