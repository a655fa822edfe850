// Observation density p(y_t | s_t) of thesis Eq. 5.5 (with the sign fixed, DIGEST §12):
//   P^G_oj = R P^L_oj + T,   log p(y|s) = -0.5 * sum_b d_b^2,
//   d_b^2 = (P^G_oj - P^G_i)^T C_b^{-1} (P^G_oj - P^G_i)
// where C_b is the map landmark covariance (Eq. 5.5), plus by default the view point's own
// covariance rotated into the map (C_b = C_map + R C_obs R^T: stereo depth noise grows with
// z^2 and dominates a well-observed map point). Each d_b^2 is truncated at `outlier_d2`, so a
// wrong SIFT correspondence costs a constant instead of annihilating every pose (with
// outlier_d2 = inf this is Eq. 5.5 exactly). Everything is kept in log space (underflow-safe).
#pragma once
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "mcl/correspondences.h"

namespace sigma {
namespace mcl {

struct ObservationParams {
  bool include_view_covariance = true;  // C = C_map + R C_obs R^T (false: C_map only, Eq. 5.5)
  double outlier_d2 = 12.0;             // cap on each d^2 (chi^2_3 99.3 %); inf = no cap
  double min_variance = 1e-8;           // added to C's diagonal [m^2] (guards singular C)
};

struct ObservationScore {
  double log_likelihood = 0;  // log p(y|s) up to the constant Gaussian normaliser
  int inliers = 0;            // correspondences with d^2 < outlier_d2
};

class ObservationModel {
 public:
  explicit ObservationModel(const ObservationParams& params = {}) : params_(params) {}
  const ObservationParams& params() const { return params_; }

  // Squared Mahalanobis distance of one correspondence under camera pose T_map_cam.
  double mahalanobis2(const Eigen::Isometry3d& T_map_cam, const Correspondence& c) const;
  ObservationScore score(const Eigen::Isometry3d& T_map_cam,
                         const std::vector<Correspondence>& corr) const;
  // Fast path: information matrices C_b^-1 evaluated once at rotation R_ref; scoring a pose
  // whose rotation is within a few degrees of R_ref with them changes d^2 by a negligible
  // amount (only the rotated view covariance depends on R).
  std::vector<Eigen::Matrix3d> informationAt(const Eigen::Matrix3d& R_ref,
                                             const std::vector<Correspondence>& corr) const;
  ObservationScore score(const Eigen::Isometry3d& T_map_cam, const std::vector<Correspondence>& corr,
                         const std::vector<Eigen::Matrix3d>& information) const;
  double logLikelihood(const Eigen::Isometry3d& T_map_cam,
                       const std::vector<Correspondence>& corr) const {
    return score(T_map_cam, corr).log_likelihood;
  }

 private:
  ObservationParams params_;
};

// log(sum_i exp(v_i)) without overflow/underflow; -inf for an empty list.
double logSumExp(const std::vector<double>& v);

}  // namespace mcl
}  // namespace sigma
