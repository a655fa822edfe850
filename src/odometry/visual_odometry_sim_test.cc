// Visual odometry on simulator frames (worlds/office.yaml): accurate frame-to-frame motion
// against the renderer's ground truth, and a failure status, not a made-up motion, on black
// (lens cap, saturated) and heavily blurred frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "common/pose.h"
#include "features/sift_stereo_matcher.h"
#include "odometry/visual_odometry.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

namespace sigma {
namespace {

Eigen::Isometry3d cameraAt(double x, double y, double yaw) {
  Eigen::Isometry3d T = poseFromXYYaw(x, y, yaw);
  T.translation().z() = 1.0;
  T.linear() = T.linear() * baseToOptical();
  return T;
}

class VisualOdometrySim : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = sim::loadWorld(std::string(SIGMA_SOURCE_DIR) + "/worlds/office.yaml");
    path_ = sim::loadPath(std::string(SIGMA_SOURCE_DIR) + "/worlds/paths/office_loop50.csv");
    sim::RenderOptions opt;
    opt.seed = 5;
    renderer_ = std::make_unique<sim::StereoRenderer>(world_, cam_, opt);
  }
  StereoFrame frameAt(const Eigen::Isometry3d& T, double blur_sigma = 0, bool black = false) {
    cv::Mat l, r;
    renderer_->render(T, 0.0, &l, &r);
    if (blur_sigma > 0) {
      cv::GaussianBlur(l, l, cv::Size(), blur_sigma);
      cv::GaussianBlur(r, r, cv::Size(), blur_sigma);
    }
    if (black) {
      l.setTo(0);
      r.setTo(0);
    }
    return matcher_.match(l, r, cam_);
  }
  const StereoCamera cam_ = StereoCamera::fromFov(320, 240, 66.0 * M_PI / 180.0, 0.12);
  sim::World world_;
  std::vector<Eigen::Vector2d> path_;
  std::unique_ptr<sim::StereoRenderer> renderer_;
  const SiftStereoMatcher matcher_;
};

TEST_F(VisualOdometrySim, FrameToFrameMotionMatchesGroundTruth) {
  VisualOdometry vo(cam_);
  double worst_t = 0, worst_r = 0;
  int ok = 0, n = 0;
  for (size_t w = 0; w + 1 < path_.size(); ++w) {
    const Eigen::Vector2d d = (path_[w + 1] - path_[w]).normalized();
    const double yaw = std::atan2(d.y(), d.x());
    const Eigen::Vector2d a = path_[w] + 0.5 * d;
    const Eigen::Isometry3d T0 = cameraAt(a.x(), a.y(), yaw);
    // Driving 0.12 m forward while turning 3 degrees, and turning 8 degrees in place.
    for (const auto& [step, turn] : {std::make_pair(0.12, 0.05), std::make_pair(0.0, 0.14)}) {
      const Eigen::Vector2d b = a + step * d;
      const Eigen::Isometry3d T1 = cameraAt(b.x(), b.y(), yaw + turn);
      const MotionEstimate m = vo.estimate(frameAt(T0), frameAt(T1));
      ++n;
      if (!m.ok()) {
        std::printf("waypoint %zu: %s\n", w, m.message.c_str());
        continue;
      }
      ++ok;
      const Eigen::Isometry3d truth = T0.inverse() * T1;
      worst_t = std::max(worst_t, (m.delta.translation() - truth.translation()).norm());
      worst_r = std::max(worst_r, rotationAngle(m.delta, truth) * 180 / M_PI);
    }
  }
  std::printf("office: %d/%d frame pairs estimated, worst error %.4f m, %.3f deg\n", ok, n,
              worst_t, worst_r);
  EXPECT_GE(ok, n - 1);
  EXPECT_LT(worst_t, 0.02);
  EXPECT_LT(worst_r, 0.3);
}

TEST_F(VisualOdometrySim, FailureStatusOnBlackAndBlurredFrames) {
  const Eigen::Vector2d a = path_[0], d = (path_[1] - path_[0]).normalized();
  const double yaw = std::atan2(d.y(), d.x());
  const Eigen::Isometry3d T0 = cameraAt(a.x(), a.y(), yaw);
  const Eigen::Isometry3d T1 = cameraAt(a.x() + 0.1 * d.x(), a.y() + 0.1 * d.y(), yaw + 0.03);
  VisualOdometry vo(cam_);
  const StereoFrame good = frameAt(T0);
  ASSERT_TRUE(vo.estimate(good, frameAt(T1)).ok());

  const MotionEstimate black = vo.estimate(good, frameAt(T1, 0, true));
  EXPECT_EQ(black.status, MotionEstimate::Status::kTooFewMatches) << black.message;
  const StereoFrame blurred = frameAt(T1, 8.0);
  const MotionEstimate blur = vo.estimate(good, blurred);
  std::printf("blurred frame: %zu stereo features, status %s: %s\n", blurred.features.size(),
              statusName(blur.status), blur.message.c_str());
  EXPECT_FALSE(blur.ok());
  EXPECT_FALSE(blur.message.empty());
  EXPECT_TRUE(blur.delta.isApprox(Eigen::Isometry3d::Identity()));
  // The stateful chain bridges the bad frames: the next good frame is measured against the
  // last good one.
  VisualOdometry chain(cam_);
  chain.process(good);
  EXPECT_FALSE(chain.process(frameAt(T1, 0, true)).ok());
  EXPECT_FALSE(chain.process(blurred).ok());
  const MotionEstimate next = chain.process(frameAt(T1));
  ASSERT_TRUE(next.ok()) << next.message;
  EXPECT_LT((chain.pose().translation() - (T0.inverse() * T1).translation()).norm(), 0.02);
}

}  // namespace
}  // namespace sigma
