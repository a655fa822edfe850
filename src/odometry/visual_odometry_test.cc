// Visual odometry on synthetic stereo frames (known 3D points, SIFT-like descriptors, pixel
// noise, wrong matches): motion accuracy, failure statuses and the stateful chain.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cstdio>
#include <random>

#include "common/descriptor_index.h"
#include "odometry/visual_odometry.h"

namespace sigma {
namespace {

struct SyntheticWorld {
  std::vector<Eigen::Vector3d> points;
  std::vector<Descriptor> descs;
};

SyntheticWorld makeWorld(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-4, 4), uy(-1.5, 1.5), uz(1, 10);
  std::uniform_int_distribution<int> byte(0, 40);
  SyntheticWorld w;
  for (int i = 0; i < n; ++i) {
    w.points.emplace_back(ux(rng), uy(rng), uz(rng));
    Descriptor d;
    for (auto& b : d) b = static_cast<uint8_t>(byte(rng) * (byte(rng) > 30 ? 6 : 1));
    w.descs.push_back(d);
  }
  return w;
}

// Frame seen by a camera at T_world_cam; pixel noise sigma_px, descriptor jitter.
StereoFrame observe(const SyntheticWorld& w, const StereoCamera& cam,
                    const Eigen::Isometry3d& T_world_cam, double sigma_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma_px);
  std::uniform_int_distribution<int> jitter(-3, 3);
  StereoFrame f;
  for (size_t i = 0; i < w.points.size(); ++i) {
    const Eigen::Vector3d P = T_world_cam.inverse() * w.points[i];
    double u, v, d;
    if (!cam.project(P, &u, &v, &d) || u < 0 || v < 0 || u >= cam.width || v >= cam.height)
      continue;
    StereoFeature s;
    s.u_left = static_cast<float>(u + noise(rng));
    s.v_left = static_cast<float>(v + noise(rng));
    s.u_right = static_cast<float>(u - d + noise(rng));
    s.v_right = s.v_left;
    s.P = cam.triangulate(s.u_left, s.v_left, s.u_left - s.u_right);
    s.descriptor = w.descs[i];
    for (auto& b : s.descriptor) b = static_cast<uint8_t>(std::max(0, std::min(255, b + jitter(rng))));
    f.features.push_back(s);
  }
  return f;
}

const StereoCamera kCam = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180, 0.12);

TEST(VisualOdometry, RecoversMotionWithWrongDepthsAndMatches) {
  const SyntheticWorld w = makeWorld(400, 1);
  const Eigen::Isometry3d T0 = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d delta =
      poseFromRpyXyz((Vector6d() << 0.005, 0.05, -0.01, 0.02, 0.01, 0.12).finished());
  StereoFrame a = observe(w, kCam, T0, 0.3, 2), b = observe(w, kCam, T0 * delta, 0.3, 3);
  // 10 % of the current features get a wrong 3D point and pixel (bad stereo match): their
  // descriptors still match, so they must be rejected geometrically.
  for (size_t i = 0; i < b.features.size(); i += 10) {
    b.features[i].u_left += 25;
    b.features[i].u_right += 5;
    b.features[i].P = kCam.triangulate(b.features[i].u_left, b.features[i].v_left,
                                       b.features[i].u_left - b.features[i].u_right);
  }
  ASSERT_GT(a.features.size(), 100u);
  VisualOdometry vo(kCam);
  const MotionEstimate m = vo.estimate(a, b);
  ASSERT_TRUE(m.ok()) << m.message;
  EXPECT_LT((m.delta.translation() - delta.translation()).norm(), 0.01);
  EXPECT_LT(rotationAngle(m.delta, delta) * 180 / M_PI, 0.1);
  EXPECT_GT(m.inliers, 0.8 * m.matches);
  EXPECT_LT(m.inliers, m.matches);  // the corrupted ones are out
  // Covariance: positive definite, and the actual error within a few sigma.
  const Vector6d e = rpyXyzFromPose(m.delta) - rpyXyzFromPose(delta);
  EXPECT_GT(m.covariance.llt().matrixL().determinant(), 0);
  EXPECT_LT(e.dot(m.covariance.inverse() * e), 40.0);
}

// Raw camera: pixels rectified, 3D points in the raw left frame (x_rect = R1 x_raw). With
// setRectification(R1) the motion is the rectified one conjugated into the raw frame, with the
// covariance rotated accordingly; without it, the points and pixels disagree.
TEST(VisualOdometry, RawFramePointsGiveTheMotionInTheRawFrame) {
  const SyntheticWorld w = makeWorld(400, 5);
  const Eigen::Matrix3d R1 = (Eigen::AngleAxisd(1.0 * M_PI / 180, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(1.5 * M_PI / 180, Eigen::Vector3d::UnitY()))
                                 .toRotationMatrix();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R1;  // x_rect = X x_raw
  const Eigen::Isometry3d delta_rect =
      poseFromRpyXyz((Vector6d() << 0.01, 0.06, -0.02, 0.05, 0.01, 0.15).finished());
  const Eigen::Isometry3d delta_raw = X.inverse() * delta_rect * X;
  const StereoFrame a = observe(w, kCam, Eigen::Isometry3d::Identity(), 0.3, 2);
  const StereoFrame b = observe(w, kCam, delta_rect, 0.3, 3);
  StereoFrame a_raw = a, b_raw = b;
  for (StereoFrame* f : {&a_raw, &b_raw})
    for (StereoFeature& s : f->features) s.P = R1.transpose() * s.P;
  VisualOdometry rect(kCam), raw(kCam);
  raw.setRectification(R1);
  const MotionEstimate mr = rect.estimate(a, b), mw = raw.estimate(a_raw, b_raw);
  ASSERT_TRUE(mr.ok()) << mr.message;
  ASSERT_TRUE(mw.ok()) << mw.message;
  EXPECT_EQ(mw.inliers, mr.inliers);
  const Eigen::Isometry3d conj = X.inverse() * mr.delta * X;
  EXPECT_LT((mw.delta.matrix() - conj.matrix()).norm(), 1e-9);
  EXPECT_LT((mw.delta.translation() - delta_raw.translation()).norm(), 0.01);
  EXPECT_LT(rotationAngle(mw.delta, delta_raw) * 180 / M_PI, 0.1);
  // Translation block: exactly R1^T C_t R1 (t_raw = R1^T t_rect).
  const Eigen::Matrix3d Ct = R1.transpose() * mr.covariance.block<3, 3>(3, 3) * R1;
  EXPECT_LT((mw.covariance.block<3, 3>(3, 3) - Ct).norm(), 1e-6 * Ct.norm());
  // Rotation block near identity: R1^T C_r R1 to first order.
  const Eigen::Matrix3d Cr = R1.transpose() * mr.covariance.block<3, 3>(0, 0) * R1;
  EXPECT_LT((mw.covariance.block<3, 3>(0, 0) - Cr).norm(), 0.1 * Cr.norm());
  const Vector6d e = rpyXyzFromPose(mw.delta) - rpyXyzFromPose(delta_raw);
  EXPECT_LT(e.dot(mw.covariance.inverse() * e), 40.0);
  // Stateful chain: pose() in the raw frame.
  raw.process(a_raw);
  ASSERT_TRUE(raw.process(b_raw).ok());
  EXPECT_LT((raw.pose().matrix() - conj.matrix()).norm(), 1e-9);
  // Without the rotation the raw points do not fit the rectified pixels.
  const MotionEstimate wrong = rect.estimate(a_raw, b_raw);
  const double wrong_t = wrong.ok() ? (wrong.delta.translation() - delta_raw.translation()).norm() : -1;
  std::printf("raw-frame motion error %.4f m / %.4f deg; without setRectification: %s, %.4f m\n",
              (mw.delta.translation() - delta_raw.translation()).norm(),
              rotationAngle(mw.delta, delta_raw) * 180 / M_PI, statusName(wrong.status), wrong_t);
  EXPECT_TRUE(!wrong.ok() || wrong.inliers < mw.inliers / 2 || wrong_t > 0.02);
}

TEST(VisualOdometry, SlamModeWithoutEssentialStepAlsoWorks) {
  const SyntheticWorld w = makeWorld(300, 8);
  const Eigen::Isometry3d delta =
      poseFromRpyXyz((Vector6d() << 0, 0.03, 0, 0.0, 0.0, 0.08).finished());
  VisualOdometryParams p;
  p.essential_init = false;
  VisualOdometry vo(kCam, p);
  const MotionEstimate m = vo.estimate(observe(w, kCam, Eigen::Isometry3d::Identity(), 0.3, 1),
                                       observe(w, kCam, delta, 0.3, 2));
  ASSERT_TRUE(m.ok()) << m.message;
  EXPECT_LT((m.delta.translation() - delta.translation()).norm(), 0.01);
}

TEST(VisualOdometry, FailureStatusOnEmptyOrUnrelatedFrames) {
  const SyntheticWorld w = makeWorld(300, 3), other = makeWorld(300, 99);
  const StereoFrame a = observe(w, kCam, Eigen::Isometry3d::Identity(), 0.3, 1);
  VisualOdometry vo(kCam);
  const MotionEstimate empty = vo.estimate(a, StereoFrame());
  EXPECT_EQ(empty.status, MotionEstimate::Status::kTooFewMatches);
  EXPECT_FALSE(empty.message.empty());
  const MotionEstimate unrelated =
      vo.estimate(a, observe(other, kCam, Eigen::Isometry3d::Identity(), 0.3, 2));
  EXPECT_FALSE(unrelated.ok());
  EXPECT_TRUE(unrelated.delta.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(VisualOdometry, ChainAccumulatesAndBridgesAnEmptyFrame) {
  const SyntheticWorld w = makeWorld(600, 5);
  const Eigen::Isometry3d step =
      poseFromRpyXyz((Vector6d() << 0, 0.02, 0, 0.01, 0, 0.06).finished());
  VisualOdometry vo(kCam);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  EXPECT_EQ(vo.process(observe(w, kCam, T, 0.3, 0)).status, MotionEstimate::Status::kNoPrevious);
  for (int k = 1; k <= 8; ++k) {
    T = T * step;
    if (k == 4) {  // a black frame: failure, the previous frame stays the reference
      EXPECT_EQ(vo.process(StereoFrame()).status, MotionEstimate::Status::kTooFewMatches);
      continue;
    }
    const MotionEstimate m = vo.process(observe(w, kCam, T, 0.3, k));
    EXPECT_TRUE(m.ok()) << k << ": " << m.message;
  }
  EXPECT_LT((vo.pose().translation() - T.translation()).norm(), 0.03);
  EXPECT_LT(rotationAngle(vo.pose(), T) * 180 / M_PI, 0.3);
}

}  // namespace
}  // namespace sigma

namespace sigma {
namespace {

// Plausibility limits follow from the platform (max_speed, max_angular_speed) and the frames'
// interval, not a fixed 1 m: a car's 1.24 m in 0.1 s is fine at 30 m/s, a robot's is not.
TEST(VisualOdometry, PlausibilityLimitsFollowThePlatform) {
  VisualOdometryParams p;
  double t = 0, a = 0;
  plausibleMotionLimits(p, 0.0, 1.0 / 15, &t, &a);  // defaults at 15 Hz: the historical limits
  EXPECT_NEAR(t, 1.0, 1e-9);
  EXPECT_NEAR(a, 0.6, 1e-9);
  p.frame_rate = 10;
  plausibleMotionLimits(p, 5.0, 5.0, &t, &a);  // stamps not increasing: 1 / frame_rate
  EXPECT_NEAR(t, 1.5, 1e-9);
  p.max_translation = 0.2;  // a fixed limit overrides
  plausibleMotionLimits(p, 0.0, 1.0, &t, &a);
  EXPECT_NEAR(t, 0.2, 1e-12);

  const SyntheticWorld w = makeWorld(500, 7);
  const Eigen::Isometry3d delta =
      poseFromRpyXyz((Vector6d() << 0.0, 0.01, 0.0, 0.0, 0.0, 1.24).finished());
  StereoFrame f0 = observe(w, kCam, Eigen::Isometry3d::Identity(), 0.2, 8);
  StereoFrame f1 = observe(w, kCam, delta, 0.2, 9);
  f0.stamp = 100.0;
  f1.stamp = 100.1;
  VisualOdometryParams car;
  car.max_speed = 30;
  car.frame_rate = 10;
  const MotionEstimate ok = VisualOdometry(kCam, car).estimate(f0, f1);
  ASSERT_TRUE(ok.ok()) << ok.message;
  EXPECT_NEAR(ok.delta.translation().norm(), 1.24, 0.03);
  VisualOdometryParams robot;
  robot.max_speed = 1.0;  // 0.1 m in 0.1 s
  const MotionEstimate bad = VisualOdometry(kCam, robot).estimate(f0, f1);
  EXPECT_EQ(bad.status, MotionEstimate::Status::kDiverged);
  EXPECT_NE(bad.message.find("max_speed 1.0"), std::string::npos) << bad.message;
}

}  // namespace
}  // namespace sigma
