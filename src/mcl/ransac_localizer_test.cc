#include "mcl/ransac_localizer.h"

#include <gtest/gtest.h>

#include "mcl/test_util.h"

using namespace sigma;
using namespace sigma::mcl;

TEST(RansacLocalizer, SingleFrameFindsThePoseAndReportsSupport) {
  const auto T = poseFromRpyXyz((Vector6d() << -0.1, 0.2, -1.0, 2.0, 5.0, 0.8).finished());
  ObservationModel obs;
  for (int trial = 0; trial < 5; ++trial) {
    std::mt19937_64 rng(40 + trial);
    const auto corr = test_util::makeCorrespondences(T, 50, 50, rng);
    const auto r = localizeSingleFrame(corr, obs, RansacParams{}, rng);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_LT((r.pose.translation() - T.translation()).norm(), 0.10);
    EXPECT_LT(rotationAngle(r.pose, T), 2.0 * M_PI / 180);
    EXPECT_GE(r.support, 45);
    EXPECT_LE(r.support, 56);
    // Adaptive: far fewer than the cap; at least the expected number for eps = 0.5, m = 3
    // (log 0.01 / log(1 - 0.125) = 35) unless a hypothesis was accepted early (it cannot
    // reach 70 % support here).
    EXPECT_LT(r.iterations, 200);
    EXPECT_GE(r.iterations, 20);
  }
}

TEST(RansacLocalizer, NoAnswerWithoutSupport) {
  std::mt19937_64 rng(5);
  const auto corr = test_util::makeCorrespondences(Eigen::Isometry3d::Identity(), 0, 40, rng);
  const auto r = localizeSingleFrame(corr, ObservationModel{}, RansacParams{}, rng);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("no pose hypothesis"), std::string::npos) << r.message;
}
