#include "mcl/observation_model.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mcl/resampling.h"

using namespace sigma;
using namespace sigma::mcl;

namespace {
Correspondence corr(const Eigen::Vector3d& obs, const Eigen::Vector3d& map,
                    const Eigen::Matrix3d& Cmap) {
  Correspondence c;
  c.P_obs = obs;
  c.P_map = map;
  c.C_map = Cmap;
  c.C_obs.setZero();
  return c;
}
}  // namespace

// Eq. 5.5 on a hand-computed case: camera translated by (1,2,3), rotated 90 deg about z.
TEST(ObservationModel, Eq55MahalanobisOnConstructedCase) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << 1, 2, 3;
  // R * (1,0,0) + T = (1, 3, 3). Map point off by (0.1, -0.2, 0.3) with anisotropic C.
  Eigen::Matrix3d C = Eigen::Vector3d(0.01, 0.04, 0.09).asDiagonal();
  auto a = corr({1, 0, 0}, Eigen::Vector3d(1, 3, 3) - Eigen::Vector3d(0.1, -0.2, 0.3), C);
  // Second correspondence: a full (non-diagonal) covariance.
  Eigen::Matrix3d C2;
  C2 << 0.02, 0.01, 0, 0.01, 0.02, 0, 0, 0, 0.05;
  // R * (0, 2, 1) + T = (-2, 0, 1) + (1, 2, 3) = (-1, 2, 4); error e = (0.1, 0.1, 0).
  auto b = corr({0, 2, 1}, Eigen::Vector3d(-1.1, 1.9, 4), C2);
  ObservationParams p;
  p.outlier_d2 = std::numeric_limits<double>::infinity();
  p.include_view_covariance = false;
  p.min_variance = 0;
  ObservationModel m(p);
  const double d2a = 0.01 / 0.01 + 0.04 / 0.04 + 0.09 / 0.09;  // = 3
  // e^T C2^-1 e with e = (0.1, 0.1, 0): C2 block [[.02,.01],[.01,.02]] -> e^T C^-1 e =
  // 2 * 0.01 / (0.02 + 0.01) = 0.6667 (e along the eigenvector of eigenvalue 0.03).
  const double d2b = 0.02 / 0.03;
  EXPECT_NEAR(m.mahalanobis2(T, a), d2a, 1e-9);
  EXPECT_NEAR(m.mahalanobis2(T, b), d2b, 1e-9);
  const auto s = m.score(T, {a, b});
  EXPECT_NEAR(s.log_likelihood, -0.5 * (d2a + d2b), 1e-9);
  EXPECT_EQ(s.inliers, 2);
  // The true pose (zero errors) is more likely than this one.
  auto a0 = corr({1, 0, 0}, {1, 3, 3}, C);
  EXPECT_NEAR(m.logLikelihood(T, {a0}), 0.0, 1e-12);
}

TEST(ObservationModel, ViewCovarianceIsRotatedIntoTheMap) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Correspondence c;
  c.P_obs << 0, 0, 2;                 // optical z -> map x after the rotation
  c.C_obs = Eigen::Vector3d(0.0001, 0.0001, 0.04).asDiagonal();  // depth noise 0.2 m
  c.C_map = Eigen::Matrix3d::Identity() * 0.0001;
  c.P_map = T * c.P_obs + Eigen::Vector3d(0.2, 0, 0);  // off along the depth direction
  ObservationParams p;
  p.outlier_d2 = std::numeric_limits<double>::infinity();
  p.min_variance = 0;
  ObservationModel m(p);
  EXPECT_NEAR(m.mahalanobis2(T, c), 0.04 / (0.04 + 0.0001), 1e-9);
  p.include_view_covariance = false;
  EXPECT_NEAR(ObservationModel(p).mahalanobis2(T, c), 0.04 / 0.0001, 1e-6);
}

TEST(ObservationModel, OutliersAreTruncatedAndLogSpaceDoesNotUnderflow) {
  ObservationParams p;
  p.outlier_d2 = 12;
  ObservationModel m(p);
  std::vector<Correspondence> cs;
  for (int i = 0; i < 2000; ++i)  // 2000 gross outliers: exp() would underflow to 0
    cs.push_back(corr({0, 0, 1}, {5.0 + i, 0, 1}, Eigen::Matrix3d::Identity() * 1e-4));
  const auto s = m.score(Eigen::Isometry3d::Identity(), cs);
  EXPECT_EQ(s.inliers, 0);
  EXPECT_DOUBLE_EQ(s.log_likelihood, -0.5 * 12 * 2000);
  // Normalising such log weights stays finite.
  const auto w = normalizeLogWeights({s.log_likelihood, s.log_likelihood - 3, s.log_likelihood});
  EXPECT_NEAR(w[0], 1.0 / (2 + std::exp(-3.0)), 1e-12);
  EXPECT_NEAR(logSumExp({-1e5, -1e5}), -1e5 + std::log(2.0), 1e-9);
}
