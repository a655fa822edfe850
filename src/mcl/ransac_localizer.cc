#include "mcl/ransac_localizer.h"

#include <algorithm>
#include <cmath>

#include "mcl/dual_proposal.h"

namespace sigma {
namespace mcl {

namespace {
std::vector<int> inliersOf(const Eigen::Isometry3d& T, const std::vector<Correspondence>& corr,
                           const ObservationModel& obs) {
  std::vector<int> in;
  for (size_t i = 0; i < corr.size(); ++i)
    if (obs.mahalanobis2(T, corr[i]) < obs.params().outlier_d2) in.push_back(static_cast<int>(i));
  return in;
}
}  // namespace

RansacResult localizeSingleFrame(const std::vector<Correspondence>& corr,
                                 const ObservationModel& obs, const RansacParams& p,
                                 std::mt19937_64& rng) {
  RansacResult r;
  const int n = static_cast<int>(corr.size());
  r.correspondences = n;
  if (n < std::max(p.min_support, p.subset_size)) {
    r.message = "only " + std::to_string(n) + " map correspondences (need " +
                std::to_string(std::max(p.min_support, p.subset_size)) + ")";
    return r;
  }
  std::vector<int> best_in;
  Eigen::Isometry3d best_pose = Eigen::Isometry3d::Identity();
  double needed = p.max_iterations;
  int it = 0;
  for (; it < needed && it < p.max_iterations; ++it) {
    const auto subset = randomSubset(n, p.subset_size, rng);
    const PoseFit fit = fitPose(corr, &subset, p.fit);
    if (!fit.ok) continue;
    auto in = inliersOf(fit.pose, corr, obs);
    if (in.size() > best_in.size()) {
      best_in = std::move(in);
      best_pose = fit.pose;
      const double eps = double(best_in.size()) / n;
      const double denom = std::log(std::max(1e-12, 1.0 - std::pow(eps, p.subset_size)));
      needed = denom < 0 ? std::log(1.0 - p.confidence) / denom : p.max_iterations;
      if (eps >= p.accept_inlier_fraction) {
        ++it;
        break;
      }
    }
  }
  r.iterations = it;
  if (static_cast<int>(best_in.size()) < p.min_support) {
    r.message = "no pose hypothesis is supported by " + std::to_string(p.min_support) +
                " correspondences (best: " + std::to_string(best_in.size()) + " of " +
                std::to_string(n) + ")";
    return r;
  }
  PoseFit refit = fitPose(corr, &best_in, p.fit, best_pose);
  if (refit.ok) {
    auto in = inliersOf(refit.pose, corr, obs);
    if (in.size() >= best_in.size()) {
      best_pose = refit.pose;
      best_in = std::move(in);
      PoseFit final_fit = fitPose(corr, &best_in, p.fit, best_pose);
      if (final_fit.ok) {
        best_pose = final_fit.pose;
        refit = final_fit;
      }
    }
    r.covariance = refit.covariance;
  }
  r.pose = best_pose;
  r.support = static_cast<int>(best_in.size());
  r.success = r.support >= p.min_support;
  r.message = std::to_string(r.support) + " of " + std::to_string(n) +
              " correspondences support the pose after " + std::to_string(it) + " hypotheses";
  return r;
}

}  // namespace mcl
}  // namespace sigma
