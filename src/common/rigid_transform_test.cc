#include <gtest/gtest.h>

#include <random>

#include "common/pose.h"
#include "common/rigid_transform.h"

namespace sigma {
namespace {

TEST(RigidTransform, RecoversPoseAndHonoursWeights) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  Vector6d v;
  v << 0.2, -0.1, 1.3, 2.0, -1.0, 0.5;
  const Eigen::Isometry3d truth = poseFromRpyXyz(v);
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<double> w;
  for (int i = 0; i < 40; ++i) {
    Eigen::Vector3d p(n(rng) * 3, n(rng) * 3, n(rng) * 3);
    src.push_back(p);
    dst.push_back(truth * p);
    w.push_back(1.0);
  }
  // Gross outliers with zero weight must not matter.
  for (int i = 0; i < 10; ++i) {
    src.emplace_back(n(rng), n(rng), n(rng));
    dst.emplace_back(n(rng) * 10, n(rng) * 10, n(rng) * 10);
    w.push_back(0.0);
  }
  Eigen::Isometry3d T;
  ASSERT_TRUE(fitRigidTransform(src, dst, &w, &T));
  EXPECT_LT((T.translation() - truth.translation()).norm(), 1e-9);
  EXPECT_LT(rotationAngle(T, truth), 1e-9);
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  // Unweighted, the outliers pull the fit away.
  ASSERT_TRUE(fitRigidTransform(src, dst, nullptr, &T));
  EXPECT_GT((T.translation() - truth.translation()).norm(), 0.05);
}

TEST(RigidTransform, RejectsDegenerateInput) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_FALSE(fitRigidTransform(line, line, nullptr, &T));
  std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(fitRigidTransform(two, two, nullptr, &T));
}

}  // namespace
}  // namespace sigma
