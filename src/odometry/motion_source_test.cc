#include "odometry/motion_source.h"

#include <gtest/gtest.h>

#include "odometry/vo_param_table.h"

namespace sigma {
namespace {

MotionEstimate voStep(const Eigen::Isometry3d& delta, double ref_stamp, double sigma = 0.002) {
  MotionEstimate m;
  m.status = MotionEstimate::Status::kOk;
  m.delta = delta;
  m.covariance = Matrix6d::Identity() * sigma * sigma;
  m.reference_stamp = ref_stamp;
  return m;
}

MotionEstimate failed() {
  MotionEstimate m;
  m.status = MotionEstimate::Status::kTooFewMatches;
  m.message = "only 9 frame-to-frame descriptor matches (need 12)";
  return m;
}

// Camera = base here (identity base_to_cam): a base moving 2 cm forward and turning 1 deg a frame.
const Eigen::Isometry3d kStep = poseFromXYYaw(0.02, 0, M_PI / 180);

TEST(MotionSource, WheelModelGrowsWithMotion) {
  const WheelOdometryModel w;
  const MotionEstimate still = wheelMotion(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), w);
  const MotionEstimate moving = wheelMotion(poseFromXYYaw(0.5, 0, 0.3), Eigen::Isometry3d::Identity(), w);
  EXPECT_NEAR(std::sqrt(still.covariance(3, 3)), w.min_trans_sigma, 1e-12);
  EXPECT_NEAR(moving.covariance(3, 3), w.alpha3 * 0.25 + w.alpha4 * 0.09 + 4e-6, 1e-9);
  EXPECT_NEAR(moving.covariance(2, 2), w.alpha1 * 0.09 + w.alpha2 * 0.25 + 4e-6, 1e-9);
  // Moved into the camera axes (optical frame of a forward-looking camera).
  Eigen::Isometry3d base_cam = Eigen::Isometry3d::Identity();
  base_cam.linear() = baseToOptical();
  const MotionEstimate cam = wheelMotion(poseFromXYYaw(0.5, 0, 0), base_cam, w);
  EXPECT_NEAR(cam.delta.translation().z(), 0.5, 1e-12);  // forward = optical z
}

TEST(MotionSource, BridgesAVoGapWithTheWheelsAndReportsTheSource) {
  MotionSource src;
  Eigen::Isometry3d odom = Eigen::Isometry3d::Identity(), truth = odom;
  EXPECT_EQ(src.add(0.0, nullptr, &odom).source, MotionSourceKind::kFirst);
  for (int k = 1; k <= 20; ++k) {
    truth = truth * kStep;
    odom = truth;  // perfect wheels
    const bool gap = k >= 5 && k < 15;
    const MotionEstimate vo = gap ? failed() : voStep(kStep, (k - 1) * 0.1);
    const SourcedMotion m = src.add(k * 0.1, &vo, &odom);
    ASSERT_TRUE(m.ok()) << k;
    EXPECT_EQ(m.source, gap ? MotionSourceKind::kWheel : MotionSourceKind::kFused) << k;
    EXPECT_EQ(m.motion.source, gap ? "wheel" : "fused");
    if (gap) {
      EXPECT_NE(m.note.find("only 9"), std::string::npos) << m.note;
    }
  }
  EXPECT_LT((src.pose().translation() - truth.translation()).norm(), 1e-6);
  EXPECT_EQ(src.counts().at("wheel"), 10);
  EXPECT_EQ(src.counts().at("fused"), 10);
}

TEST(MotionSource, WithoutWheelsAGapIsReportedAsNone) {
  MotionSource src;
  src.add(0.0, nullptr, nullptr);
  const MotionEstimate vo = failed();
  const SourcedMotion m = src.add(0.1, &vo, nullptr);
  EXPECT_FALSE(m.ok());
  EXPECT_EQ(m.source, MotionSourceKind::kNone);
  EXPECT_NE(m.note.find("no wheel odometry"), std::string::npos) << m.note;
  const MotionEstimate ok = voStep(kStep, 0.1);
  EXPECT_EQ(src.add(0.2, &ok, nullptr).source, MotionSourceKind::kVisual);
}

TEST(MotionSource, KeyframeReMatchRemovesTheWheelDriftOfTheGap) {
  MotionSource src;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity(), odom = truth;
  src.add(0.0, nullptr, &odom);
  const Eigen::Isometry3d bias = poseFromXYYaw(0.002, 0.001, 0.01);  // wheels drift each frame
  Eigen::Isometry3d keyframe = truth;
  double key_stamp = 0;
  for (int k = 1; k <= 12; ++k) {
    truth = truth * kStep;
    odom = odom * kStep * (k > 2 ? bias : Eigen::Isometry3d::Identity());
    MotionEstimate vo;
    if (k <= 2 || k == 12) {
      vo = voStep(keyframe.inverse() * truth, key_stamp);  // k = 12: against the keyframe of k = 2
    } else {
      vo = failed();
    }
    const SourcedMotion m = src.add(k * 0.1, &vo, &odom);
    ASSERT_TRUE(m.ok());
    if (k <= 2) {
      keyframe = truth;
      key_stamp = k * 0.1;
    }
    if (k == 12) {
      EXPECT_EQ(m.source, MotionSourceKind::kVisual);
      EXPECT_NE(m.note.find("re-matched"), std::string::npos) << m.note;
    }
    if (k == 11) {  // the wheels drifted during the gap
      EXPECT_GT((src.pose().translation() - truth.translation()).norm(), 0.01);
    }
  }
  EXPECT_LT((src.pose().translation() - truth.translation()).norm(), 1e-9);
  EXPECT_LT(rotationAngle(src.pose(), truth), 1e-9);
}

TEST(MotionSource, GateRejectsVoThatDisagreesWithTheWheels) {
  MotionSource src;
  Eigen::Isometry3d odom = Eigen::Isometry3d::Identity();
  src.add(0.0, nullptr, &odom);
  odom = kStep;
  const MotionEstimate wrong = voStep(poseFromXYYaw(0.3, 0.0, 0.2), 0.0);  // repetitive tiles
  const SourcedMotion m = src.add(0.1, &wrong, &odom);
  EXPECT_EQ(m.source, MotionSourceKind::kWheel);
  EXPECT_NE(m.note.find("disagrees"), std::string::npos) << m.note;
  EXPECT_LT((m.motion.delta.translation() - kStep.translation()).norm(), 1e-12);
}

TEST(MotionSource, FusionWeighsByInformation) {
  Eigen::Isometry3d f;
  Matrix6d C;
  const Eigen::Isometry3d a = poseFromXYYaw(0.10, 0, 0), b = poseFromXYYaw(0.12, 0, 0);
  const double m2 = fuseMotions(a, Matrix6d::Identity() * 1e-4, b, Matrix6d::Identity() * 3e-4, &f, &C);
  EXPECT_NEAR(f.translation().x(), 0.105, 1e-6);  // 3:1 toward the tighter a
  EXPECT_NEAR(C(3, 3), 0.75e-4, 1e-9);
  EXPECT_NEAR(m2, 0.02 * 0.02 / 4e-4, 1e-6);
}

}  // namespace
// The platform file the robot's launch and the offline tools load sets the wheel model the
// nodelet reads from ~odom_alpha1..4; a 6-degree step is then trusted to ~0.6 degrees, not
// amcl's 2.7 (the σSLAM random walk through VO gaps, docs/robustness.md).
TEST(MotionSource, PlatformFileSetsTheWheelModel) {
  VisualOdometryParams vp;
  MotionSourceParams msp;
  const ParamTable t = visualOdometryParamTable(&vp, &msp);
  EXPECT_EQ(applyParamFile(std::string(SIGMA_SOURCE_DIR) + "/params/wheel_odometry.yaml", {&t}), 4);
  EXPECT_DOUBLE_EQ(msp.wheel.alpha1, 0.01);
  EXPECT_DOUBLE_EQ(msp.wheel.alpha4, 0.001);
  const Eigen::Isometry3d turn = poseFromXYYaw(0.0, 0, 6 * M_PI / 180);
  const double tight = std::sqrt(wheelMotion(turn, Eigen::Isometry3d::Identity(), msp.wheel).covariance(2, 2));
  const double amcl = std::sqrt(wheelMotion(turn, Eigen::Isometry3d::Identity(), WheelOdometryModel()).covariance(2, 2));
  EXPECT_NEAR(tight * 180 / M_PI, 0.63, 0.05);
  EXPECT_NEAR(amcl * 180 / M_PI, 2.7, 0.1);
  EXPECT_FALSE(visualOdometryParamTable(&vp).has("odom_alpha1"));  // VO alone: no wheel keys
}

}  // namespace sigma
