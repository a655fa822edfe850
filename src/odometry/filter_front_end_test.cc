#include "odometry/filter_front_end.h"

#include <gtest/gtest.h>

namespace sigma {
namespace {

const Eigen::Isometry3d kStep = poseFromXYYaw(0.02, 0, 0.01);

VoSample sampleAt(double t, const Eigen::Isometry3d& pose, const std::string& source = "fused") {
  VoSample s;
  s.stamp = t;
  s.published = true;
  s.pose = pose;
  s.twist_covariance = Matrix6d::Identity() * 1e-6 * 225;  // at 15 Hz: 1e-6 a step
  s.source = source;
  return s;
}

StereoFrame frameAt(double t) {
  StereoFrame f;
  f.stamp = t;
  return f;
}

TEST(FilterFrontEnd, PairsFramesWithVoAndFallsBackToTheWheels) {
  FilterFrontEnd fe;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::vector<FilterStep> steps;
  for (int k = 0; k < 10; ++k) {
    const double t = 1.0 + k / 15.0;
    if (k > 0) pose = pose * kStep;
    if (k != 4 && k != 5) fe.addVo(sampleAt(t, pose));  // two frames without vo/odom
    const Eigen::Isometry3d odom = pose;
    fe.addFrame(frameAt(t), &odom, Eigen::Isometry3d::Identity());
    for (auto& s : fe.poll(t)) steps.push_back(std::move(s));
  }
  // k = 4, 5 wait for vo/odom until k = 6's arrives ("a later one did").
  ASSERT_EQ(steps.size(), 10u);
  EXPECT_EQ(steps[0].motion.status, MotionEstimate::Status::kNoPrevious);
  Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
  for (int k = 1; k < 10; ++k) {
    ASSERT_TRUE(steps[k].motion.ok()) << k;
    // 4, 5: no vo/odom -> wheels; 6: the previous frame had no vo/odom -> wheels too.
    EXPECT_EQ(steps[k].motion.source, (k >= 4 && k <= 6) ? "wheel" : "fused") << k;
    acc = acc * steps[k].motion.delta;
  }
  EXPECT_LT((acc.translation() - pose.translation()).norm(), 1e-9);
  EXPECT_EQ(fe.droppedFrames(), 0);
  EXPECT_EQ(fe.sources().at("wheel"), 3);
}

TEST(FilterFrontEnd, WaitsForVoThenGivesUp) {
  FilterFrontEndParams p;
  p.vo_wait = 0.5;
  FilterFrontEnd fe(p);
  fe.addFrame(frameAt(1.0), nullptr, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(fe.poll(1.2).empty());
  const auto s = fe.poll(1.6);
  ASSERT_EQ(s.size(), 1u);
  fe.addFrame(frameAt(1.1), nullptr, Eigen::Isometry3d::Identity());
  const auto s2 = fe.poll(-1);  // end of the bag: everything
  ASSERT_EQ(s2.size(), 1u);
  EXPECT_FALSE(s2[0].motion.ok());  // neither VO nor wheels
  EXPECT_EQ(s2[0].motion.source, "none");
}

TEST(FilterFrontEnd, CountsDroppedFramesFromTheFramePeriod) {
  FilterFrontEnd fe;
  int k = 0;
  for (; k < 10; ++k) fe.addFrame(frameAt(k / 15.0), nullptr, Eigen::Isometry3d::Identity());
  k += 3;  // three frames never arrive
  fe.addFrame(frameAt(k / 15.0), nullptr, Eigen::Isometry3d::Identity());
  EXPECT_NEAR(fe.framePeriod(), 1 / 15.0, 1e-9);
  EXPECT_EQ(fe.droppedFrames(), 3);
  EXPECT_FALSE(fe.addFrame(frameAt(0.1), nullptr, Eigen::Isometry3d::Identity()));  // backwards
  EXPECT_EQ(fe.droppedFrames(), 4);
  const auto steps = fe.poll(-1);
  ASSERT_EQ(steps.size(), 11u);
  EXPECT_EQ(steps.back().dropped_before, 3);
}

TEST(FilterFrontEnd, GatesUpdatesAndAccumulatesTheMotion) {
  FilterFrontEndParams p;
  p.update_min_d = 0.05;  // 2 cm a frame: every third frame updates
  FilterFrontEnd fe(p);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::vector<FilterStep> updates;
  for (int k = 0; k < 10; ++k) {
    const double t = k / 15.0;
    if (k > 0) pose = pose * poseFromXYYaw(0.02, 0, 0);
    fe.addVo(sampleAt(t, pose, "visual"));
    fe.addFrame(frameAt(t), nullptr, Eigen::Isometry3d::Identity());
    for (auto& s : fe.poll(t))
      if (s.update) updates.push_back(std::move(s));
  }
  ASSERT_EQ(updates.size(), 4u);  // k = 0, 3, 6, 9
  EXPECT_NEAR(updates[1].motion.delta.translation().x(), 0.06, 1e-9);
  EXPECT_NEAR(updates[1].motion.covariance(0, 0), 3e-6, 1e-15);
  EXPECT_EQ(updates[1].frame.stamp, 3 / 15.0);
}

TEST(FilterFrontEnd, TemporalUpdateWhileStandingStill) {
  FilterFrontEndParams p;
  p.update_min_d = 0.5;      // never reached: the robot stands still ...
  p.update_period = 0.3;     // ... so only the clock updates the filter (gmapping's temporalUpdate)
  FilterFrontEnd fe(p);
  std::vector<double> stamps;
  int gated = 0;
  for (int k = 0; k < 15; ++k) {
    const double t = k * 0.1;
    fe.addVo(sampleAt(t, Eigen::Isometry3d::Identity(), "visual"));
    fe.addFrame(frameAt(t), nullptr, Eigen::Isometry3d::Identity());
    for (auto& s : fe.poll(t)) {
      if (s.update) stamps.push_back(s.frame.stamp);
      else ++gated;
    }
  }
  // t = 0 (first), then every 0.3 s: 0.3, 0.6, 0.9, 1.2 (within float: k * 0.1).
  ASSERT_EQ(stamps.size(), 5u) << gated;
  EXPECT_EQ(gated, 10);
  for (size_t i = 1; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i] - stamps[i - 1], 0.3, 0.11);
  p.update_period = 0;  // off: standing still never updates
  fe.setParams(p);
  int more = 0;
  for (int k = 15; k < 25; ++k) {
    const double t = k * 0.1;
    fe.addVo(sampleAt(t, Eigen::Isometry3d::Identity(), "visual"));
    fe.addFrame(frameAt(t), nullptr, Eigen::Isometry3d::Identity());
    for (auto& s : fe.poll(t)) more += s.update;
  }
  EXPECT_EQ(more, 0);
}

}  // namespace
}  // namespace sigma
