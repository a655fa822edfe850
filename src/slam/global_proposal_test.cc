#include "slam/global_proposal.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace sigma {
namespace slam {
namespace {

double logNormal(double x, double mu, double sigma) {
  return -0.5 * std::log(2 * M_PI * sigma * sigma) - 0.5 * (x - mu) * (x - mu) / (sigma * sigma);
}

// Eq. 6.14 on a 1-D case: motion prior N(0, 1), q_global N(1.5, 0.5^2), likelihood of z = 1
// with noise 0.7. Samples from the mixture weighted by Eq. 6.14 must reproduce the target
// p(z|x) p(x|u), whose mean and variance are known in closed form.
TEST(MixtureWeights, OneDimensionalCaseMatchesTarget) {
  const double phi = 0.4, z = 1.0, sl = 0.7, mg = 1.5, sg = 0.5;
  // Hand-computed single weight at x = 0.5.
  {
    const double x = 0.5;
    const double L = std::exp(logNormal(z, x, sl)), m = std::exp(logNormal(x, 0, 1)),
                 g = std::exp(logNormal(x, mg, sg));
    const double w = L * m / (phi * g + (1 - phi) * m);
    EXPECT_NEAR(std::exp(mixtureLogWeight(std::log(L), std::log(m), std::log(g), phi)), w, 1e-12);
    EXPECT_NEAR(mixtureLogWeight(std::log(L), std::log(m), std::log(g), 0.0), std::log(L), 1e-12);
  }
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01(0, 1);
  double sw = 0, swx = 0, swxx = 0;
  int from_global = 0;
  const int N = 200000;
  for (int i = 0; i < N; ++i) {
    const bool g = u01(rng) < phi;  // φ = probability of q_global (the one convention)
    from_global += g;
    const double x = g ? mg + sg * n01(rng) : n01(rng);
    const double w = std::exp(mixtureLogWeight(logNormal(z, x, sl), logNormal(x, 0, 1),
                                               logNormal(x, mg, sg), phi));
    sw += w;
    swx += w * x;
    swxx += w * x * x;
  }
  const double post_var = 1.0 / (1.0 + 1.0 / (sl * sl));
  const double post_mean = post_var * (z / (sl * sl));
  const double mean = swx / sw, var = swxx / sw - mean * mean;
  EXPECT_NEAR(double(from_global) / N, phi, 0.01);
  EXPECT_NEAR(mean, post_mean, 0.01);
  EXPECT_NEAR(var, post_var, 0.01);
  // Weighting the mixture samples by the likelihood alone (the inconsistency Eq. 6.14 fixes)
  // is biased towards q_global.
  double sw2 = 0, swx2 = 0;
  std::mt19937_64 rng2(5);
  for (int i = 0; i < N; ++i) {
    const bool g = u01(rng2) < phi;
    const double x = g ? mg + sg * n01(rng2) : n01(rng2);
    const double w = std::exp(logNormal(z, x, sl));
    sw2 += w;
    swx2 += w * x;
  }
  EXPECT_GT(swx2 / sw2 - post_mean, 0.05);
}

TEST(MixingRatio, ThresholdAndCap) {
  EXPECT_EQ(mixingRatio(0.0), 0.0);
  EXPECT_EQ(mixingRatio(0.3), 0.0);
  EXPECT_DOUBLE_EQ(mixingRatio(0.4), 0.4);
  EXPECT_DOUBLE_EQ(mixingRatio(0.9), 0.5);
}

// q_global from correct correspondences plus 30 % wrong ones is centred on the true pose.
TEST(GlobalProposal, CentredOnTruePoseDespiteOutliers) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(-1, 1);
  Vector6d tv;
  tv << 0.05, -0.3, 0.02, 1.5, -0.2, 3.0;
  const Eigen::Isometry3d T = poseFromRpyXyz(tv);
  SharedLandmarkMap map;
  std::vector<Correspondence> z;
  for (int i = 0; i < 120; ++i) {
    const Eigen::Vector3d Pl(u(rng) * 2, u(rng), 2 + 3 * (u(rng) + 1));
    const Eigen::Matrix3d Cl = Eigen::Matrix3d::Identity() * 1e-4 * Pl.z() * Pl.z();
    LandmarkEstimate l;
    l.C = Eigen::Matrix3d::Identity() * 1e-4;
    l.P = T * Pl;
    if (i % 10 < 3) l.P += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3;  // wrong match
    map.push_back(l);
    z.push_back({Pl + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.005, Cl,
                 static_cast<uint32_t>(i), i});
  }
  GlobalProposal g;
  ASSERT_TRUE(g.build(z, map, GlobalProposalParams(), rng));
  EXPECT_EQ(g.candidates().size(), 200u);
  EXPECT_LT((g.mean().translation() - T.translation()).norm(), 0.03);
  EXPECT_LT(rotationAngle(g.mean(), T), 0.01);
  // The density peaks at the mean and its samples stay near it.
  EXPECT_GT(g.logDensity(g.mean()), g.logDensity(T * poseFromRpyXyz(Vector6d::Constant(0.05))));
  for (int k = 0; k < 50; ++k)
    EXPECT_LT((g.sample(rng).translation() - T.translation()).norm(), 0.3);
  // Too few correspondences: no proposal.
  std::vector<Correspondence> few(z.begin(), z.begin() + 5);
  GlobalProposal g2;
  EXPECT_FALSE(g2.build(few, map, GlobalProposalParams(), rng));
  EXPECT_FALSE(g2.valid());
}

}  // namespace
}  // namespace slam
}  // namespace sigma
