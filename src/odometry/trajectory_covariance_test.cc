// First-order trajectory covariance against a Monte-Carlo composition of noisy motions.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>

#include "odometry/trajectory_covariance.h"

namespace sigma {
namespace {

TEST(TrajectoryCovariance, StraightLineAddsUp) {
  TrajectoryCovariance tc;
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << 1e-6, 2e-6, 3e-6, 1e-4, 2e-4, 3e-4;  // roll pitch yaw x y z
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() << 0, 0, 0.1;
  for (int k = 0; k < 10; ++k) tc.add(step, c);
  const Matrix6d body = tc.body();
  EXPECT_NEAR(body(2, 2), 10 * 3e-4, 1e-12);  // z variance: sum of the steps'
  EXPECT_NEAR(body(5, 5), 10 * 3e-6, 1e-12);  // rotation about z
  // Heading noise about x (roll) turns into y error that grows with the lever arm.
  EXPECT_GT(body(1, 1), 10 * 2e-4);
}

TEST(TrajectoryCovariance, MatchesMonteCarlo) {
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << 4e-6, 9e-6, 4e-6, 1e-5, 1e-5, 4e-5;
  const Eigen::Isometry3d step = poseFromRpyXyz((Vector6d() << 0, 0.05, 0, 0.01, 0, 0.1).finished());
  const int steps = 15;
  TrajectoryCovariance tc;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 0; k < steps; ++k) {
    tc.add(step, c);
    T = T * step;
  }
  const Matrix6d predicted = tc.inParent(T);
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  const Eigen::Matrix<double, 6, 6> L = c.llt().matrixL();
  const int runs = 4000;
  Eigen::Matrix3d emp = Eigen::Matrix3d::Zero();
  for (int r = 0; r < runs; ++r) {
    Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
    for (int k = 0; k < steps; ++k) {
      Vector6d z;
      for (int i = 0; i < 6; ++i) z[i] = n01(rng);
      S = S * poseFromRpyXyz(rpyXyzFromPose(step) + L * z);
    }
    const Eigen::Vector3d e = S.translation() - T.translation();
    emp += e * e.transpose() / runs;
  }
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(predicted(i, i), emp(i, i), 0.15 * emp(i, i)) << "axis " << i;
}

}  // namespace
}  // namespace sigma
