#include "mcl/dual_proposal.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "common/parallel_for.h"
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
  // Subset fits, scored by Eq. 5.5. The subsets are drawn first (the only use of `rng`), then
  // the fits run in parallel; the result does not depend on the thread count.
  std::vector<std::vector<int>> subsets(params_.candidates);
  for (auto& sub : subsets) sub = randomSubset(n, params_.subset_size, rng);
  std::vector<PoseCandidate> fitted(subsets.size());
  std::vector<char> fit_ok(subsets.size(), 0);
  parallelFor(static_cast<int>(subsets.size()), params_.threads, 8, [&](int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      const PoseFit fit = fitPose(corr, &subsets[j], params_.fit);
      if (!fit.ok) continue;
      PoseCandidate& c = fitted[j];
      c.pose = fit.pose;
      c.covariance = fit.covariance * params_.spread_scale;
      const ObservationScore s = obs_.score(c.pose, corr);
      c.log_likelihood = s.log_likelihood;
      c.inliers = s.inliers;
      fit_ok[j] = 1;
    }
  });
  for (size_t j = 0; j < fitted.size(); ++j)
    if (fit_ok[j]) cands_.push_back(fitted[j]);
  // Refit the best `refine_top` (by support) on the correspondences they explain; candidates
  // within 3 cm / 1 deg of an already refitted one (its subset pose) share its refit. Which
  // candidate is refitted and which shares depends only on the subset poses, so the plan is
  // made first and the refits run in parallel.
  if (params_.refine_min_inliers > 0 && !cands_.empty()) {
    std::vector<size_t> order(cands_.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return cands_[a].inliers > cands_[b].inliers; });
    std::vector<size_t> refit_of;            // candidate index of each refit
    std::vector<std::pair<size_t, size_t>> share;  // (candidate, refit it shares)
    for (size_t r = 0; r < order.size(); ++r) {
      const PoseCandidate& c = cands_[order[r]];
      if (c.inliers < params_.refine_min_inliers) break;
      bool shared = false;
      for (size_t k = 0; k < refit_of.size(); ++k) {
        const Eigen::Isometry3d& done = cands_[refit_of[k]].pose;
        if ((done.translation() - c.pose.translation()).norm() < 0.03 &&
            Eigen::AngleAxisd(done.linear() * c.pose.linear().transpose()).angle() < 0.0175) {
          share.emplace_back(order[r], k);
          shared = true;
          break;
        }
      }
      if (!shared && static_cast<int>(refit_of.size()) < params_.refine_top)
        refit_of.push_back(order[r]);
    }
    std::vector<PoseCandidate> refitted(refit_of.size());
    parallelFor(static_cast<int>(refit_of.size()), params_.threads, 2, [&](int k0, int k1) {
      for (int k = k0; k < k1; ++k) {
        PoseCandidate c = cands_[refit_of[k]];
        std::vector<int> inl;
        for (int i = 0; i < n; ++i)
          if (obs_.mahalanobis2(c.pose, corr[i]) < cap) inl.push_back(i);
        PoseFitParams rp = params_.fit;
        rp.max_iterations = params_.refine_iterations;
        const PoseFit refit = fitPose(corr, &inl, rp, c.pose);
        if (refit.ok) {
          const ObservationScore s = obs_.score(refit.pose, corr);
          if (s.log_likelihood >= c.log_likelihood) {
            c.pose = refit.pose;
            c.covariance = refit.covariance * params_.spread_scale;
            c.log_likelihood = s.log_likelihood;
            c.inliers = s.inliers;
          }
        }
        refitted[k] = c;
      }
    });
    for (size_t k = 0; k < refit_of.size(); ++k) cands_[refit_of[k]] = refitted[k];
    for (const auto& sh : share) cands_[sh.first] = refitted[sh.second];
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
  // Candidates that share one refit are the same Gaussian: one component with their summed
  // weight (exactly the same density, evaluated once per particle instead of once per copy).
  std::vector<double> wsum(cands_.size(), 0.0);
  std::vector<size_t> owner(cands_.size());
  for (size_t j = 0; j < cands_.size(); ++j) {
    owner[j] = j;
    for (size_t i = 0; i < j; ++i)
      if (owner[i] == i && cands_[i].pose.matrix() == cands_[j].pose.matrix() &&
          cands_[i].covariance == cands_[j].covariance) {
        owner[j] = i;
        break;
      }
    wsum[owner[j]] += w[j];
  }
  for (size_t j = 0; j < cands_.size(); ++j) {
    if (owner[j] != j || wsum[j] < 1e-9) continue;
    const Matrix6d cov = 0.5 * (cands_[j].covariance + cands_[j].covariance.transpose()) +
                         1e-12 * Matrix6d::Identity();
    Eigen::LDLT<Matrix6d> ldlt(cov);
    if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0).any()) continue;
    Component c;
    c.pose = cands_[j].pose;
    c.R_t = c.pose.linear().transpose();
    c.info = ldlt.solve(Matrix6d::Identity());
    c.log_norm = std::log(wsum[j]) - 0.5 * (6 * std::log(2 * M_PI) + ldlt.vectorD().array().log().sum());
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
