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
  std::vector<int> inl;
  // Subset fits that land within 3 cm / 1 deg of an earlier one share its refit (they find
  // the same inlier set); this keeps k = 100 candidates cheap.
  std::vector<std::pair<Eigen::Isometry3d, PoseCandidate>> refits;
  for (int j = 0; j < params_.candidates; ++j) {
    const auto subset = randomSubset(n, params_.subset_size, rng);
    PoseFit fit = fitPose(corr, &subset, params_.fit);
    if (!fit.ok) continue;
    bool reused = false;
    for (const auto& r : refits) {
      if ((r.first.translation() - fit.pose.translation()).norm() < 0.03 &&
          Eigen::AngleAxisd(r.first.linear() * fit.pose.linear().transpose()).angle() < 0.0175) {
        cands_.push_back(r.second);
        reused = true;
        break;
      }
    }
    if (reused) continue;
    PoseCandidate c;
    c.pose = fit.pose;
    c.covariance = fit.covariance * params_.spread_scale;
    const auto W = obs_.informationAt(fit.pose.linear(), corr);
    ObservationScore s = obs_.score(fit.pose, corr, W);
    if (params_.refine_min_inliers > 0 && s.inliers >= params_.refine_min_inliers) {
      inl.clear();
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d e = fit.pose * corr[i].P_obs - corr[i].P_map;
        if (e.dot(W[i] * e) < cap) inl.push_back(i);
      }
      PoseFitParams rp = params_.fit;
      rp.max_iterations = params_.refine_iterations;
      PoseFit refit = fitPose(corr, &inl, rp, fit.pose);
      if (refit.ok) {
        c.pose = refit.pose;
        c.covariance = refit.covariance * params_.spread_scale;
        s = obs_.score(c.pose, corr, obs_.informationAt(c.pose.linear(), corr));
      }
      c.log_likelihood = s.log_likelihood;
      c.inliers = s.inliers;
      refits.emplace_back(fit.pose, c);
    }
    c.log_likelihood = s.log_likelihood;
    c.inliers = s.inliers;
    cands_.push_back(c);
  }
  if (cands_.empty()) return;
  std::vector<double> lw;
  for (const auto& c : cands_) lw.push_back(c.log_likelihood);
  log_pi_ = logSumExp(lw);
  const auto w = normalizeLogWeights(lw);
  double acc = 0;
  for (double v : w) cdf_.push_back(acc += v);
  best_ = std::max_element(lw.begin(), lw.end()) - lw.begin();
  comps_.clear();
  for (size_t j = 0; j < cands_.size(); ++j) {
    if (w[j] < 1e-9) continue;
    const Matrix6d cov = 0.5 * (cands_[j].covariance + cands_[j].covariance.transpose()) +
                         1e-12 * Matrix6d::Identity();
    Eigen::LDLT<Matrix6d> ldlt(cov);
    if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0).any()) continue;
    Component c;
    c.pose = cands_[j].pose;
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
    const Eigen::AngleAxisd aa(s.linear() * c.pose.linear().transpose());
    v.tail<3>() = aa.angle() * aa.axis();
    terms.push_back(c.log_norm - 0.5 * v.dot(c.info * v));
  }
  return logSumExp(terms);
}

Eigen::Isometry3d DualProposal::sample(std::mt19937_64& rng) const {
  const double u = std::uniform_real_distribution<double>(0.0, cdf_.back())(rng);
  const size_t j = std::min<size_t>(std::lower_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin(),
                                    cands_.size() - 1);
  return perturbPose(cands_[j].pose, cands_[j].covariance, rng);
}

}  // namespace mcl
}  // namespace sigma
