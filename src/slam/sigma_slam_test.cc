#include "slam/sigma_slam.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "slam/synthetic_scenario.h"

namespace sigma {
namespace slam {
namespace {

std::vector<StampedPose> run(const SyntheticScenario& sc, SlamParams p, SigmaSlam** out = nullptr) {
  static std::unique_ptr<SigmaSlam> keep;
  keep.reset(new SigmaSlam(p, sc.frames[0].T_world_cam));
  for (const auto& f : sc.frames) keep->process(f.frame, f.vo);
  if (out) *out = keep.get();
  return keep->bestTrajectory();
}

// On a synthetic room with noisy, yaw-biased VO and 5 % wrong descriptor matches, the filter's
// trajectory is far better than VO dead reckoning and the map's landmarks are where the true
// points are.
TEST(SigmaSlam, BeatsDeadReckoningOnSyntheticLoops) {
  SyntheticParams sp;
  sp.room_x = 8;
  sp.room_y = 6;
  sp.margin = 1.5;
  sp.vo_bias_yaw = 0.001;  // ~0.06 deg/frame of systematic drift
  const SyntheticScenario sc = makeSyntheticScenario(sp);
  SlamParams p;
  p.particles = 50;
  p.old_age = 5.0;  // the synthetic loop takes 20 s
  p.observation_cov_scale = 1.0;  // synthetic covariances are exact
  p.seed = 3;
  SigmaSlam* slam = nullptr;
  const auto traj = run(sc, p, &slam);
  ASSERT_EQ(traj.size(), sc.frames.size());
  const double dr = ateRmse(sc.groundTruth(), sc.deadReckoning());
  const double ate = ateRmse(sc.groundTruth(), traj);
  std::printf("dead reckoning ATE %.3f m, sigma-SLAM ATE %.3f m, %zu live landmarks\n", dr, ate,
              slam->liveLandmarks());
  EXPECT_GT(dr, 0.4);
  EXPECT_LT(ate, 0.7 * dr);
  const auto map = slam->bestMap();
  ASSERT_GT(map.size(), 500u);
  // Landmarks lie on the walls of the room (x or y at 0 or the room size).
  std::vector<double> wall_dist;
  for (const auto& l : map) {
    const double dx = std::min(std::fabs(l.P.x()), std::fabs(l.P.x() - sp.room_x));
    const double dy = std::min(std::fabs(l.P.y()), std::fabs(l.P.y() - sp.room_y));
    wall_dist.push_back(std::min(dx, dy));
  }
  std::sort(wall_dist.begin(), wall_dist.end());
  const double median = wall_dist[wall_dist.size() / 2];
  std::printf("median landmark distance to its wall %.3f m\n", median);
  EXPECT_LT(median, 0.2);
}

// One loop of the synthetic room in 60 frames (the determinism tests).
SyntheticScenario oneShortLoop() {
  SyntheticParams sp;
  sp.frames_per_loop = 60;
  sp.loops = 1;
  return makeSyntheticScenario(sp);
}

TEST(SigmaSlam, SameSeedSameTrajectory) {
  const SyntheticScenario sc = oneShortLoop();
  SlamParams p;
  p.particles = 20;
  p.seed = 7;
  const auto a = run(sc, p);
  const auto b = run(sc, p);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(a[i].pose.isApprox(b[i].pose, 1e-12)) << i;
}

// The particles (poses, weights, maps) do not depend on the thread count: bit-identical with
// 1 and 2 threads (each thread writes only its own particles; sampling is sequential).
TEST(SigmaSlam, OneAndTwoThreadsGiveBitIdenticalParticles) {
  const SyntheticScenario sc = oneShortLoop();
  SlamParams p;
  p.particles = 64;  // several particles per thread
  p.seed = 11;
  p.mixture = true;
  p.threads = 1;
  SigmaSlam one(p, sc.frames[0].T_world_cam);
  p.threads = 2;
  SigmaSlam two(p, sc.frames[0].T_world_cam);
  int resampled = 0;
  for (const auto& f : sc.frames) {
    resampled += one.process(f.frame, f.vo).resampled;
    two.process(f.frame, f.vo);
  }
  ASSERT_GT(resampled, 0);  // the comparison covers resampling too
  const auto pa = one.particlePoses(), pb = two.particlePoses();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i)
    EXPECT_TRUE((pa[i].matrix().array() == pb[i].matrix().array()).all()) << "particle " << i;
  EXPECT_EQ(one.weights(), two.weights());
  const auto ma = one.bestMap(), mb = two.bestMap();
  ASSERT_EQ(ma.size(), mb.size());
  ASSERT_GT(ma.size(), 100u);
  for (size_t i = 0; i < ma.size(); ++i) {
    EXPECT_TRUE((ma[i].P.array() == mb[i].P.array()).all()) << "landmark " << i;
    EXPECT_TRUE((ma[i].C.array() == mb[i].C.array()).all()) << "landmark " << i;
  }
}

// Frames without features, VO failures with and without wheel odometry: no crash, the filter
// keeps one pose per frame and moves with the odometry.
TEST(SigmaSlam, EmptyFramesAndVoFailures) {
  SlamParams p;
  p.particles = 30;
  SigmaSlam slam(p);
  StereoFrame empty;
  MotionEstimate failed;
  failed.status = MotionEstimate::Status::kTooFewMatches;
  for (int k = 0; k < 5; ++k) {
    empty.stamp = k * 0.1;
    Eigen::Isometry3d odom = Eigen::Isometry3d::Identity();
    odom.translation().x() = 0.1 * k;  // base moves 10 cm per frame along x
    const StepReport r = slam.process(empty, failed, true, odom);
    EXPECT_EQ(r.matches, 0);
    if (k > 0) {
      EXPECT_EQ(r.motion_source, "odom");
    }
  }
  // base_to_cam is identity here: the camera moved 0.4 m along x.
  EXPECT_NEAR(slam.bestPose().translation().x(), 0.4, 0.15);
  const StepReport r = slam.process(empty, failed, false);
  EXPECT_EQ(r.motion_source, "none");
  EXPECT_EQ(slam.bestTrajectory().size(), 6u);
  EXPECT_TRUE(slam.bestMap().empty());
}

}  // namespace
}  // namespace slam
}  // namespace sigma
