// σSLAM observation model (thesis §6.2.2, Eq. 6.4–6.7) and the per-landmark EKF.
//
// A camera pose s = [R, T] maps the left optical frame to the map frame. A local landmark o
// (P^L, C^L from stereo) corresponds to a map landmark l (P^G, C^G):
//   P^G_o = R P^L + T                                  (6.4)
//   S     = R C^L R^T + C^G                            (6.7)
//   log p(o | l, s) = -0.5 min(T_l, d^T S^-1 d),  d = P^G_o - P^G   (6.6), T_l = 4.0
//   log p(z | m, s) = sum over correspondences            (6.5)
// Null correspondences (features that matched no map landmark): data association is done once
// per frame by descriptor and is the same for every particle (see LandmarkCatalog), so any
// constant term for them is common to all particles and cancels in the normalisation; they
// are left out of the sum.
#pragma once
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slam/shared_landmark_map.h"

namespace sigma {
namespace slam {

constexpr double kDefaultMaxInnovation = 4.0;  // T_l of Eq. 6.6

// One correspondence between the current view and the map: a local landmark (left optical
// frame) and a map landmark id.
struct Correspondence {
  Eigen::Vector3d P_local;
  Eigen::Matrix3d C_local;
  uint32_t landmark = 0;
  int feature = -1;  // index into the frame's features
};

// Squared Mahalanobis distance d^T S^-1 d of Eq. 6.6/6.7 for pose T_map_cam.
double correspondenceMahalanobis2(const Eigen::Isometry3d& T_map_cam,
                                  const Eigen::Vector3d& P_local, const Eigen::Matrix3d& C_local,
                                  const LandmarkEstimate& l);

// Eq. 6.5–6.7 over the correspondences against `map`.
double observationLogLikelihood(const Eigen::Isometry3d& T_map_cam,
                                const std::vector<Correspondence>& z,
                                const SharedLandmarkMap& map,
                                double max_innovation = kDefaultMaxInnovation);

// Underflow-safe normalisation of log weights into weights that sum to 1. Any constant shift of
// all log weights leaves the normalised weights unchanged ([SEGL05] subtracts the least likely
// particle's value); we subtract the largest one, so every exp() is in (0, 1] and the most
// likely particle's term is exactly 1, whatever the magnitudes (no underflow of the sum, no
// overflow). Non-finite log weights get weight 0; if all are non-finite the weights are uniform.
std::vector<double> normalizeLogWeights(const std::vector<double>& log_w);

// log(exp(a) + exp(b)) without overflow or underflow.
double logAddExp(double a, double b);

// New landmark from a local observation at camera pose T_map_cam (EKF initialisation):
// P^G = R P^L + T, C^G = R C^L R^T.
LandmarkEstimate initLandmark(const Eigen::Isometry3d& T_map_cam, const Eigen::Vector3d& P_local,
                              const Eigen::Matrix3d& C_local);

// EKF update of landmark `l` with a local observation at camera pose T_map_cam. The
// measurement is the observed point in the map frame, z = R P^L + T, with noise R C^L R^T; the
// measurement model is linear (H = I):
//   S = C^G + R C^L R^T,  K = C^G S^-1,  P^G += K (z - P^G),  C^G = (I - K) C^G (symmetrised).
void updateLandmark(const Eigen::Isometry3d& T_map_cam, const Eigen::Vector3d& P_local,
                    const Eigen::Matrix3d& C_local, LandmarkEstimate* l);

}  // namespace slam
}  // namespace sigma
