#include "slam/observation_model.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "common/pose.h"

namespace sigma {
namespace slam {
namespace {

Eigen::Matrix3d randomSpd(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n;
  Eigen::Matrix3d A;
  for (int i = 0; i < 9; ++i) A(i) = n(rng);
  return scale * (A * A.transpose() + 0.5 * Eigen::Matrix3d::Identity());
}

TEST(LandmarkEkf, InitTransformsPointAndCovariance) {
  Vector6d v;
  v << 0.1, -0.2, 0.7, 1.0, 2.0, 0.5;
  const Eigen::Isometry3d T = poseFromRpyXyz(v);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C.diagonal() << 0.01, 0.02, 0.3;
  const LandmarkEstimate l = initLandmark(T, Eigen::Vector3d(0.5, -0.1, 3.0), C);
  EXPECT_TRUE(l.P.isApprox(T * Eigen::Vector3d(0.5, -0.1, 3.0), 1e-12));
  EXPECT_TRUE(l.C.isApprox(T.linear() * C * T.linear().transpose(), 1e-12));
}

// The EKF update with H = I equals the closed-form product of two Gaussians:
// C' = (C^-1 + Q^-1)^-1, P' = C' (C^-1 P + Q^-1 z).
TEST(LandmarkEkf, UpdateMatchesClosedForm) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    Vector6d v;
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 6; ++i) v[i] = u(rng) * (i < 3 ? 3.0 : 5.0);
    const Eigen::Isometry3d T = poseFromRpyXyz(v);
    LandmarkEstimate l;
    l.P = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 4;
    l.C = randomSpd(rng, 0.05);
    const Eigen::Vector3d Pl(u(rng), u(rng), 2 + u(rng));
    const Eigen::Matrix3d Cl = randomSpd(rng, 0.02);
    const Eigen::Vector3d z = T * Pl;
    const Eigen::Matrix3d Q = T.linear() * Cl * T.linear().transpose();
    const Eigen::Matrix3d C_post = (l.C.inverse() + Q.inverse()).inverse();
    const Eigen::Vector3d P_post = C_post * (l.C.inverse() * l.P + Q.inverse() * z);
    LandmarkEstimate e = l;
    updateLandmark(T, Pl, Cl, &e);
    EXPECT_LT((e.P - P_post).norm(), 1e-9);
    EXPECT_LT((e.C - C_post).norm(), 1e-9);
    EXPECT_LT((e.C - e.C.transpose()).norm(), 1e-15);
  }
  // A 1-D-like case by hand: equal variances -> the midpoint with half the variance.
  LandmarkEstimate l;
  l.P = Eigen::Vector3d(1, 0, 0);
  l.C = Eigen::Matrix3d::Identity() * 0.04;
  updateLandmark(Eigen::Isometry3d::Identity(), Eigen::Vector3d(2, 0, 0),
                 Eigen::Matrix3d::Identity() * 0.04, &l);
  EXPECT_NEAR(l.P.x(), 1.5, 1e-12);
  EXPECT_NEAR(l.C(0, 0), 0.02, 1e-12);
}

TEST(ObservationModel, MahalanobisAndCap) {
  SharedLandmarkMap map;
  LandmarkEstimate l;
  l.P = Eigen::Vector3d(1, 2, 3);
  l.C = Eigen::Matrix3d::Identity() * 0.01;
  map.push_back(l);
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // d = (0.1, 0, 0), S = 0.02 I -> d^T S^-1 d = 0.5, log p = -0.25.
  std::vector<Correspondence> z{{Eigen::Vector3d(1.1, 2, 3), Eigen::Matrix3d::Identity() * 0.01, 0, 0}};
  EXPECT_NEAR(correspondenceMahalanobis2(T, z[0].P_local, z[0].C_local, l), 0.5, 1e-12);
  EXPECT_NEAR(observationLogLikelihood(T, z, map), -0.25, 1e-12);
  // A gross outlier costs exactly -0.5 T_l.
  z[0].P_local = Eigen::Vector3d(10, 2, 3);
  EXPECT_NEAR(observationLogLikelihood(T, z, map), -0.5 * 4.0, 1e-12);
}

// 1,000 correspondences: log-likelihoods of order -1000 to -2000 underflow exp() to 0 for
// every particle, yet the normalised weights are finite, sum to 1 and have the right ratios.
TEST(ObservationModel, UnderflowSafeWith1000Correspondences) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n;
  SharedLandmarkMap map;
  std::vector<Correspondence> z;
  for (int i = 0; i < 1000; ++i) {
    LandmarkEstimate l;
    l.P = Eigen::Vector3d(n(rng) * 3, n(rng), 4 + n(rng));
    l.C = Eigen::Matrix3d::Identity() * 1e-4;
    map.push_back(l);
    z.push_back({l.P + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.012,
                 Eigen::Matrix3d::Identity() * 1e-4, static_cast<uint32_t>(i), i});
  }
  std::vector<double> ll;
  for (int k = 0; k < 20; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = 0.002 * k;  // particle k is 2k mm off
    ll.push_back(observationLogLikelihood(T, z, map));
  }
  EXPECT_LT(ll[0], -745);  // exp() of it underflows to 0 ...
  EXPECT_EQ(std::exp(ll[0]), 0.0);
  EXPECT_LT(ll[19], ll[0] - 300);
  const std::vector<double> w = normalizeLogWeights(ll);  // ... but the weights do not
  double sum = 0;
  for (double v : w) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0);
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GT(w[0], 0.5);
  EXPECT_NEAR(std::log(w[1] / w[0]), ll[1] - ll[0], 1e-9);
  // Same weights whatever the common offset (the [SEGL05] invariance).
  std::vector<double> shifted = ll;
  for (double& v : shifted) v -= 1e6;
  const std::vector<double> w2 = normalizeLogWeights(shifted);
  for (size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(w[i], w2[i], 1e-12);
  // Non-finite entries get zero weight.
  shifted[3] = -std::numeric_limits<double>::infinity();
  shifted[4] = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> w3 = normalizeLogWeights(shifted);
  EXPECT_EQ(w3[3], 0.0);
  EXPECT_EQ(w3[4], 0.0);
}

}  // namespace
}  // namespace slam
}  // namespace sigma
