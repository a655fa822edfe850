// q_global of the σSLAM mixture proposal (thesis §6.3, Eq. 6.12–6.14).
//
// From the 3D–3D correspondences of the current view with the most likely particle's map,
// RANSAC-style pose candidates are computed by weighted least squares on random subsets
// (Arun/Umeyama, common/rigid_transform.h; weight 1 / trace(S) of each correspondence), each
// candidate is scored with Eq. 6.5, and a Gaussian N_global(μ, Σ) is fitted to the weighted
// candidates: μ = the best candidate refined by Gauss-Newton on the Mahalanobis distances of its inliers, Σ = the
// candidates' weighted spread around μ + the (inflated) Laplace covariance of Eq. 6.5 at μ + a
// small floor (the spread alone collapses onto the best candidate, whose weight dominates when
// there are hundreds of correspondences). Poses are parameterised locally around μ: s = μ * poseFromRpyXyz(x), x ~ N(0, Σ).
//
// Mixing-ratio convention (one for the whole of src/slam/): φ is the probability of drawing a
// pose from q_global, as in Eq. 6.12, q = φ q_global + (1 − φ) q_motion. (The thesis' Algorithm 4
// sends rand < φ to the motion model and σMCL's φ weights the motion model; DIGEST §12. Here
// rand < φ draws from q_global.)
#pragma once
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "slam/motion_model.h"
#include "slam/observation_model.h"

namespace sigma {
namespace slam {

struct GlobalProposalParams {
  int candidates = 200;          // pose candidates h^(1..200)
  int subset = 4;                // correspondences per candidate (>= 3)
  int min_correspondences = 8;   // fewer: no q_global this frame
  double max_innovation = kDefaultMaxInnovation;  // T_l for scoring (Eq. 6.6)
  int refine_iterations = 5;       // Gauss-Newton steps on the inliers of the best candidate
  double laplace_inflation = 2.0;  // factor on the Laplace covariance of Eq. 6.5 at μ
  double min_sigma_rot = 0.002;    // floor on Σ's rotation std-devs [rad]
  double min_sigma_trans = 0.005;  // floor on Σ's translation std-devs [m]
};

struct PoseCandidate {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double log_likelihood = 0;  // Eq. 6.5 against the map used to build it
};

class GlobalProposal {
 public:
  // Builds N_global; returns false (and valid() stays false) when there are too few
  // correspondences or no subset gives a pose.
  bool build(const std::vector<Correspondence>& z, const SharedLandmarkMap& map,
             const GlobalProposalParams& params, std::mt19937_64& rng);
  bool valid() const { return valid_; }
  const Eigen::Isometry3d& mean() const { return mean_; }
  const Matrix6d& covariance() const { return gauss_.cov(); }
  const std::vector<PoseCandidate>& candidates() const { return candidates_; }
  Eigen::Isometry3d sample(std::mt19937_64& rng) const;
  double logDensity(const Eigen::Isometry3d& s) const;

 private:
  bool valid_ = false;
  Eigen::Isometry3d mean_ = Eigen::Isometry3d::Identity();
  Gaussian6 gauss_;
  std::vector<PoseCandidate> candidates_;
};

// Eq. 6.14 in log form for one particle:
//   log w = log p(z|s',m) + log p(s'|s,u) − log(φ q_global(s') + (1 − φ) p(s'|s,u)).
// With φ = 0 it reduces to the standard proposal's weight log p(z|s',m).
double mixtureLogWeight(double log_likelihood, double log_motion, double log_global, double phi);

// Mixing ratio from the share of old landmarks among the ones observed this frame: 0 when the
// share is at most `threshold` (the motion model alone), else min(max_phi, share).
double mixingRatio(double old_share, double threshold = 0.3, double max_phi = 0.5);

}  // namespace slam
}  // namespace sigma
