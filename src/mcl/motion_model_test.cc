#include "mcl/motion_model.h"

#include <gtest/gtest.h>

using namespace sigma;
using namespace sigma::mcl;

TEST(MotionModel, SamplesHaveTheVoMeanAndCovariance) {
  std::mt19937_64 rng(11);
  MotionEstimate vo;
  vo.status = MotionEstimate::Status::kOk;
  vo.delta = poseFromRpyXyz((Vector6d() << 0.01, -0.02, 0.05, 0.1, 0.0, 0.3).finished());
  vo.covariance = Matrix6d::Zero();
  vo.covariance.diagonal() << 1e-4, 4e-4, 9e-4, 1e-4, 4e-4, 1e-4;
  MotionParams p;
  p.min_rot_sigma = p.min_trans_sigma = 0;
  MotionModel m(p);
  const MotionInput u = motionFromVo(vo);
  ASSERT_EQ(u.source, MotionInput::Source::kVisual);
  const Eigen::Isometry3d s0 = poseFromRpyXyz((Vector6d() << 0, 0, 1.0, 2, 3, 1).finished());
  const Matrix6d L = Eigen::LLT<Matrix6d>(m.noiseCovariance(u)).matrixL();
  const int n = 20000;
  Vector6d mean = Vector6d::Zero();
  Matrix6d cov = Matrix6d::Zero();
  for (int i = 0; i < n; ++i) {
    const Vector6d v = rpyXyzFromPose(s0.inverse() * MotionModel::sample(s0, u, L, rng));
    mean += v / n;
    cov += v * v.transpose() / n;
  }
  cov -= mean * mean.transpose();
  const Vector6d truth = rpyXyzFromPose(vo.delta);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(mean[k], truth[k], 4 * std::sqrt(vo.covariance(k, k) / n) + 1e-4) << k;
    EXPECT_NEAR(cov(k, k), vo.covariance(k, k), 0.05 * vo.covariance(k, k)) << k;
  }
}

TEST(MotionModel, WheelOdometryIsMovedIntoTheCameraFrame) {
  Eigen::Isometry3d T_base_cam = Eigen::Isometry3d::Identity();
  T_base_cam.linear() = baseToOptical();
  T_base_cam.translation() << 0.1, 0, 1.0;
  const auto o0 = poseFromXYYaw(1, 2, 0.3), o1 = poseFromXYYaw(1.2, 2.1, 0.4);
  const auto u = motionFromWheel(o0, o1, T_base_cam, MotionParams{});
  EXPECT_EQ(u.source, MotionInput::Source::kWheel);
  // Camera motion = what the base motion does to a camera riding on it.
  const Eigen::Isometry3d cam0 = o0 * T_base_cam, cam1 = o1 * T_base_cam;
  EXPECT_TRUE((u.delta.matrix() - (cam0.inverse() * cam1).matrix()).norm() < 1e-12);
  EXPECT_GT(u.covariance(3, 3), 0);
}

TEST(PropagatedBelief, DensityPeaksAtThePropagatedParticles) {
  std::mt19937_64 rng(2);
  std::vector<Eigen::Isometry3d> ps(50, poseFromXYYaw(1, 1, 0));
  std::vector<double> w(50, 1.0);
  MotionInput u;
  u.source = MotionInput::Source::kVisual;
  u.delta = poseFromXYYaw(0.5, 0, 0);
  Matrix6d S = Matrix6d::Identity() * 1e-4;
  PropagatedBelief b(ps, w, u, S, Vector6d::Constant(0.01), 200, rng);
  const auto at = ps[0] * u.delta;
  const auto off = poseFromXYYaw(1.5, 1.1, 0);
  EXPECT_GT(b.logDensity(at), b.logDensity(off) + 10);
  EXPECT_NEAR(b.minMahalanobis2(at), 0.0, 1e-9);
  // A normalised 6-D Gaussian with sigma^2 = 2e-4 in every axis at its mean.
  EXPECT_NEAR(b.logDensity(at), -0.5 * (6 * std::log(2 * M_PI) + 6 * std::log(2e-4)), 1e-6);
}
