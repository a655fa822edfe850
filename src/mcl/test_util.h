// Helpers shared by sigma-MCL's gtests: correspondences with known truth.
#pragma once
#include <random>
#include <vector>

#include "mcl/correspondences.h"

namespace sigma {
namespace mcl {
namespace test_util {

// n_in correct correspondences (view point = T^-1 * map point + stereo-like noise) and n_out
// wrong ones (a view point paired with an unrelated map point), shuffled.
inline std::vector<Correspondence> makeCorrespondences(const Eigen::Isometry3d& T_map_cam,
                                                       int n_in, int n_out, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N01;
  std::vector<Correspondence> out;
  auto viewPoint = [&] { return Eigen::Vector3d(2.5 * U(rng), 1.5 * U(rng), 3.5 + 2.5 * U(rng)); };
  for (int i = 0; i < n_in + n_out; ++i) {
    Correspondence c;
    c.P_obs = viewPoint();
    const double z = c.P_obs.z();
    c.C_obs = Eigen::Vector3d(1e-4 * z * z, 1e-4 * z * z, 4e-4 * z * z * z * z).asDiagonal();
    c.C_map = Eigen::Matrix3d::Identity() * 1e-4;
    const Eigen::Vector3d pm = i < n_in ? Eigen::Vector3d(T_map_cam * c.P_obs)
                                        : Eigen::Vector3d(T_map_cam * viewPoint());
    c.P_map = pm;
    // Noise on the view point consistent with its covariance.
    c.P_obs += Eigen::Vector3d(std::sqrt(c.C_obs(0, 0)) * N01(rng), std::sqrt(c.C_obs(1, 1)) * N01(rng),
                               std::sqrt(c.C_obs(2, 2)) * N01(rng));
    c.feature = i;
    c.landmark = i < n_in ? i : -1;  // -1 marks the outliers for the tests
    out.push_back(c);
  }
  std::shuffle(out.begin(), out.end(), rng);
  return out;
}

}  // namespace test_util
}  // namespace mcl
}  // namespace sigma
