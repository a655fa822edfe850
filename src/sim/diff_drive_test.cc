// Differential-drive integration against closed forms, and the odometry noise statistics
// against the documented random-walk model.
#include "sim/diff_drive.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace sigma {
namespace sim {
namespace {

DiffDriveParams noiseless() {
  DiffDriveParams p;
  p.odom_noise_lin = p.odom_noise_ang = p.odom_noise_drift = 0;
  p.max_lin_acc = p.max_ang_acc = 0;
  return p;
}

TEST(DiffDrive, ConstantCommandFollowsACircle) {
  DiffDriveBase b(Eigen::Vector3d(1, 2, 0.3), noiseless());
  const double v = 0.5, w = 0.25, dt = 0.01;
  b.setCommand(v, w);
  for (int k = 0; k < 1000; ++k) b.step(dt);
  const double t = 10, r = v / w;
  // In the start frame the arc is (r sin wt, r (1 - cos wt)); rotate by 0.3 and shift.
  const double lx = r * std::sin(w * t), ly = r * (1 - std::cos(w * t));
  const double c = std::cos(0.3), s = std::sin(0.3);
  EXPECT_NEAR(b.truePose().x(), 1 + c * lx - s * ly, 1e-9);
  EXPECT_NEAR(b.truePose().y(), 2 + s * lx + c * ly, 1e-9);
  EXPECT_NEAR(b.truePose().z(), wrapAngle(0.3 + w * t), 1e-12);
  // Noise-free odometry is the same motion expressed from the odom origin.
  EXPECT_NEAR(b.odomPose().x(), lx, 1e-6);
  EXPECT_NEAR(b.odomPose().y(), ly, 1e-6);
  EXPECT_NEAR(b.odomPose().z(), wrapAngle(w * t), 1e-12);
}

TEST(DiffDrive, LimitsVelocityAndAcceleration) {
  DiffDriveParams p = noiseless();
  p.max_lin_acc = 0.8;
  p.max_ang_acc = 2.0;
  p.max_lin_vel = 0.5;
  DiffDriveBase b(Eigen::Vector3d::Zero(), p);
  b.setCommand(3.0, 1.0);
  for (int k = 0; k < 10; ++k) b.step(0.01);
  EXPECT_NEAR(b.linearVelocity(), 0.08, 1e-12);
  EXPECT_NEAR(b.angularVelocity(), 0.2, 1e-12);
  for (int k = 0; k < 200; ++k) b.step(0.01);
  EXPECT_NEAR(b.linearVelocity(), 0.5, 1e-12);  // clamped to max_lin_vel
  // Distance covered while accelerating at 0.8 m/s^2 to 0.5 m/s, then cruising, 2.1 s total.
  const double t_acc = 0.5 / 0.8;
  const double expected = 0.5 * 0.8 * t_acc * t_acc + 0.5 * (2.1 - t_acc);
  // Yaw accelerates too, so compare the path length via a noiseless straight run instead.
  DiffDriveBase s(Eigen::Vector3d::Zero(), p);
  s.setCommand(3.0, 0.0);
  for (int k = 0; k < 210; ++k) s.step(0.01);
  EXPECT_NEAR(s.truePose().x(), expected, 0.005);
}

struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (v.size() - 1));
  return s;
}

TEST(DiffDrive, OdometryNoiseGrowsAsDocumented) {
  DiffDriveParams p;
  p.odom_noise_lin = 0.02;
  p.odom_noise_ang = 0.03;
  p.odom_noise_drift = 0.01;
  p.max_lin_acc = p.max_ang_acc = 0;
  const int N = 600;
  std::vector<double> dist_err, yaw_err_straight, yaw_err_turn;
  for (int seed = 0; seed < N; ++seed) {
    p.seed = seed;
    DiffDriveBase b(Eigen::Vector3d::Zero(), p);
    b.setCommand(1.0, 0);  // 4 m straight
    for (int k = 0; k < 400; ++k) b.step(0.01);
    dist_err.push_back(b.odomPose().x() - b.truePose().x());
    yaw_err_straight.push_back(b.odomPose().z() - b.truePose().z());
    DiffDriveBase t(Eigen::Vector3d::Zero(), p);
    t.setCommand(0, M_PI / 4);  // turn pi in place
    for (int k = 0; k < 400; ++k) t.step(0.01);
    yaw_err_turn.push_back(wrapAngle(t.odomPose().z() - t.truePose().z()));
  }
  const Stats d = stats(dist_err), ys = stats(yaw_err_straight), yt = stats(yaw_err_turn);
  const double rel = 0.12;  // about 3 standard errors of a std estimated from 600 samples
  EXPECT_NEAR(d.sd, 0.02 * 2.0, rel * 0.04);
  EXPECT_NEAR(ys.sd, 0.01 * 2.0, rel * 0.02);
  EXPECT_NEAR(yt.sd, 0.03 * std::sqrt(M_PI), rel * 0.03 * std::sqrt(M_PI));
  EXPECT_NEAR(d.mean, 0, 4 * 0.04 / std::sqrt(N));
  EXPECT_NEAR(yt.mean, 0, 4 * 0.053 / std::sqrt(N));
  // Seeded: the same seed repeats, another seed differs.
  p.seed = 5;
  DiffDriveBase a(Eigen::Vector3d::Zero(), p), a2(Eigen::Vector3d::Zero(), p);
  p.seed = 6;
  DiffDriveBase c(Eigen::Vector3d::Zero(), p);
  for (DiffDriveBase* x : {&a, &a2, &c}) {
    x->setCommand(0.5, 0.2);
    for (int k = 0; k < 100; ++k) x->step(0.01);
  }
  EXPECT_EQ(a.odomPose(), a2.odomPose());
  EXPECT_NE(a.odomPose(), c.odomPose());
  EXPECT_EQ(a.truePose(), c.truePose());
}

TEST(DiffDrive, SystematicOdometryErrorsScaleDistanceAndTurns) {
  DiffDriveParams p = noiseless();
  p.odom_scale_error = 0.01;
  p.odom_turn_error = 0.02;
  DiffDriveBase b(Eigen::Vector3d::Zero(), p);
  b.setCommand(1.0, 0);  // 4 m straight: odometry reads 4.04 m
  for (int k = 0; k < 400; ++k) b.step(0.01);
  EXPECT_NEAR(b.odomPose().x(), 4.04, 1e-9);
  EXPECT_NEAR(b.truePose().x(), 4.0, 1e-9);
  DiffDriveBase t(Eigen::Vector3d::Zero(), p);
  t.setCommand(0, M_PI / 4);  // a quarter turn... reads 2 % more
  for (int k = 0; k < 200; ++k) t.step(0.01);
  EXPECT_NEAR(t.odomPose().z(), M_PI / 2 * 1.02, 1e-9);
}

}  // namespace
}  // namespace sim
}  // namespace sigma
