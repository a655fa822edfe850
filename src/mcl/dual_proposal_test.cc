#include "mcl/dual_proposal.h"

#include <cmath>

#include <gtest/gtest.h>

#include "mcl/test_util.h"

using namespace sigma;
using namespace sigma::mcl;

namespace {
Eigen::Isometry3d truePose() {
  return poseFromRpyXyz((Vector6d() << 0.3, -0.2, 2.5, 4.0, -3.0, 1.2).finished());
}
}  // namespace

// LM from identity (the thesis' start) reaches the true pose on correct correspondences even
// with a 143 deg yaw / 4 m offset.
TEST(PoseFit, LmFromIdentityFindsTruePose) {
  std::mt19937_64 rng(1);
  const auto corr = test_util::makeCorrespondences(truePose(), 20, 0, rng);
  const PoseFit fit = fitPose(corr, nullptr);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.pose.translation() - truePose().translation()).norm(), 0.05);
  EXPECT_LT(rotationAngle(fit.pose, truePose()), 0.5 * M_PI / 180);
  // From the rigid-fit start: the same answer.
  PoseFitParams p;
  p.start_from_rigid_fit = true;
  const PoseFit fit2 = fitPose(corr, nullptr, p);
  ASSERT_TRUE(fit2.ok);
  EXPECT_LT((fit2.pose.translation() - fit.pose.translation()).norm(), 1e-4);
}

// Acceptance: the dual proposal finds the true pose from correct correspondences + 50 %
// outliers (k = 100 candidates, 3-point subsets).
TEST(DualProposal, FindsTruePoseWithHalfOutliers) {
  int found = 0;
  for (int trial = 0; trial < 10; ++trial) {
    std::mt19937_64 rng(100 + trial);
    const auto corr = test_util::makeCorrespondences(truePose(), 60, 60, rng);
    ObservationModel obs;
    DualProposal dual(DualProposalParams{}, obs);
    dual.generate(corr, rng);
    ASSERT_EQ(dual.candidates().size(), 100u);
    const auto& best = dual.best();
    const double dt = (best.pose.translation() - truePose().translation()).norm();
    const double da = rotationAngle(best.pose, truePose()) * 180 / M_PI;
    if (dt < 0.05 && da < 1.0) ++found;
    EXPECT_GE(best.inliers, 50) << "trial " << trial;
    EXPECT_LE(best.inliers, 66) << "trial " << trial;
    // Dual samples concentrate on the true pose.
    int close = 0;
    for (int s = 0; s < 200; ++s) {
      const auto x = dual.sample(rng);
      close += (x.translation() - truePose().translation()).norm() < 0.1 &&
               rotationAngle(x, truePose()) < 2 * M_PI / 180;
    }
    EXPECT_GE(close, 180) << "trial " << trial;
    EXPECT_TRUE(std::isfinite(dual.logPi()));
  }
  EXPECT_EQ(found, 10);
}

TEST(DualProposal, TooFewCorrespondencesGiveNoCandidates) {
  std::mt19937_64 rng(3);
  const auto corr = test_util::makeCorrespondences(truePose(), 4, 0, rng);
  ObservationModel obs;
  DualProposal dual(DualProposalParams{}, obs);
  dual.generate(corr, rng);
  EXPECT_TRUE(dual.empty());
  EXPECT_FALSE(std::isfinite(dual.logPi()));
}
