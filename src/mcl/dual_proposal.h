// Dual proposal q~ = p(y_t | s~) / pi(y_t) of sigma-MCL (thesis §5.5, DIGEST §6.5): k random
// subsets of the frame's map correspondences, a non-linear (LM) pose fit of each (pose_fit.h;
// no robust linear step: wrong candidates just score low), each weighted by Eq. 5.5.
// pi(y_t) = sum_j p(y_t | s~_j). A dual sample draws candidate j with probability
// p(y|s~_j) / pi(y) and perturbs it with the fit's covariance, so repeated draws of one
// candidate form a cloud of the right size rather than identical particles.
#pragma once
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "mcl/correspondences.h"
#include "mcl/observation_model.h"
#include "mcl/pose_fit.h"

namespace sigma {
namespace mcl {

struct DualProposalParams {
  int candidates = 100;         // k pose candidates per frame (thesis: about 100 suffice)
  int subset_size = 3;          // correspondences per candidate (3 = minimal for 6-DoF)
  int min_correspondences = 6;  // fewer: no candidates (the frame cannot localize)
  // Refit a candidate on all correspondences it explains (d^2 < outlier_d2) when it explains at
  // least this many; 0 disables (then the subset fit's covariance is used for the spread).
  int refine_min_inliers = 6;
  int refine_iterations = 4;  // LM iterations of that refit (it starts close; 8 gave the same
                              // accuracy on the bench and the office runs at twice the cost)
  int refine_top = 10;        // refit only the best-supported this many (others score low)
  double spread_scale = 1.0;  // multiplies the candidate covariance when perturbing draws
  int threads = 0;            // candidate fits/refits over this many threads (0 = all cores)
  PoseFitParams fit;
};

struct PoseCandidate {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_map_cam
  Matrix6d covariance = Matrix6d::Identity();  // tangent [dT, w] (pose_fit.h)
  double log_likelihood = -std::numeric_limits<double>::infinity();
  int inliers = 0;
};

class DualProposal {
 public:
  DualProposal(const DualProposalParams& params, const ObservationModel& obs)
      : params_(params), obs_(obs) {}
  const DualProposalParams& params() const { return params_; }

  // Generates the candidates for this frame (empty if too few correspondences).
  void generate(const std::vector<Correspondence>& corr, std::mt19937_64& rng);
  const std::vector<PoseCandidate>& candidates() const { return cands_; }
  bool empty() const { return cands_.empty(); }
  // log pi(y_t) = log sum_j p(y_t | s~_j); -inf without candidates.
  double logPi() const { return log_pi_; }
  // Best candidate (highest likelihood); requires !empty().
  const PoseCandidate& best() const { return cands_[best_]; }
  // One dual sample s~ ~ q~ (requires !empty()).
  Eigen::Isometry3d sample(std::mt19937_64& rng) const;
  // log q~(s): the density `sample` draws from, a mixture of Gaussians (tangent [dT, w]) around
  // the candidates with mixture weights p(y|s~_j)/pi(y) (components below 1e-9 are skipped).
  double logDensity(const Eigen::Isometry3d& s) const;

 private:
  DualProposalParams params_;
  ObservationModel obs_;
  std::vector<PoseCandidate> cands_;
  std::vector<double> cdf_;
  struct Component {
    Eigen::Isometry3d pose;
    Eigen::Matrix3d R_t;  // pose rotation transposed
    Matrix6d info;
    double log_norm;  // log(weight) - 0.5 log det(2 pi cov)
  };
  std::vector<Component> comps_;
  std::vector<Matrix6d> chol_;  // Cholesky factors of the candidates' covariances (sampling)
  double log_pi_ = -std::numeric_limits<double>::infinity();
  size_t best_ = 0;
};

// Draws a pose from N(pose, cov) in the tangent [dT, w] of pose_fit.h.
Eigen::Isometry3d perturbPose(const Eigen::Isometry3d& pose, const Matrix6d& cov,
                              std::mt19937_64& rng);

// k distinct indices from [0, n) (k <= n).
std::vector<int> randomSubset(int n, int k, std::mt19937_64& rng);

}  // namespace mcl
}  // namespace sigma
