// End-to-end sigma-MCL on synthetic worlds (no images): global localization, kidnapping,
// hand-held 3-D motion, VO failure with the wheel-odometry fallback. The same numbers on the
// simulator's office world come from test/test_mcl_sim.py (mcl_offline on rendered bags).
#include "mcl/sigma_mcl.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "mcl/synthetic_scene.h"

using namespace sigma;
using namespace sigma::mcl;

namespace {

struct FilterRun {
  std::vector<double> pos_err, rot_err_deg;
  int reseeds = 0;
};

Matrix6d voCov() {
  Matrix6d S = Matrix6d::Zero();
  const double r = std::pow(0.3 * M_PI / 180, 2), t = 0.01 * 0.01;
  S.diagonal() << r, r, r, t, t, t;
  return S;
}

// Runs the filter along `traj`, teleporting the camera to `kidnap_to` at frame `kidnap_at`.
FilterRun runFilter(const std::vector<StampedPose>& traj, uint64_t seed, int particles,
              int kidnap_at = -1, int kidnap_shift = 0, int vo_fail_from = -1,
              int vo_fail_to = -1, bool wheel_fallback = false) {
  std::mt19937_64 rng(seed);
  SyntheticRoom room;
  auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  MclParams p;
  p.particles = particles;
  p.seed = seed;
  SigmaMcl mcl(map, p);
  SyntheticView view;
  FilterRun run;
  Eigen::Isometry3d prev = traj[0].pose;
  for (size_t k = 0; k < traj.size(); ++k) {
    // After the kidnap the camera continues along the path `kidnap_shift` frames further on,
    // while VO reports the ordinary small step.
    const size_t src = (kidnap_at >= 0 && static_cast<int>(k) >= kidnap_at)
                           ? (k + kidnap_shift) % traj.size() : k;
    const Eigen::Isometry3d T = traj[src].pose;
    const size_t src_prev = (kidnap_at >= 0 && static_cast<int>(k) > kidnap_at)
                                ? (k - 1 + kidnap_shift) % traj.size() : (k ? k - 1 : 0);
    const StereoFrame f = renderSyntheticView(lms, T, view, traj[k].t, rng);
    MotionInput u;
    const bool vo_ok = !(static_cast<int>(k) >= vo_fail_from && static_cast<int>(k) < vo_fail_to);
    if (vo_ok) {
      u = motionFromVo(noisyVo(traj[src_prev].pose, T, voCov(), rng));
    } else if (wheel_fallback) {
      // Wheel odometry of a base carrying the camera (T_base_cam = the optical rotation).
      Eigen::Isometry3d T_base_cam = Eigen::Isometry3d::Identity();
      T_base_cam.linear() = baseToOptical();
      const Eigen::Isometry3d o0 = traj[src_prev].pose * T_base_cam.inverse();
      const Eigen::Isometry3d o1 = T * T_base_cam.inverse();
      u = motionFromWheel(o0, o1, T_base_cam, p.motion);
    } else {
      u = unknownMotion(p.motion);  // no VO and no wheels: the filter must still hold on
    }
    if (static_cast<int>(k) == kidnap_at) u = motionFromVo(noisyVo(prev, prev, voCov(), rng));
    const auto rep = mcl.update(f, u);
    run.reseeds += rep.reseeded;
    run.pos_err.push_back((mcl.meanPose().translation() - T.translation()).norm());
    run.rot_err_deg.push_back(rotationAngle(mcl.meanPose(), T) * 180 / M_PI);
    if (std::getenv("MCL_TEST_VERBOSE"))
      std::printf("frame %zu corr %d cand %d best_cand_in %d best_part_in %d dual_acc %d lost %d "
                  "reseed %d ess %.1f err %.3f m %.2f deg\n", k, rep.correspondences,
                  rep.candidates, rep.best_candidate_inliers, rep.best_particle_inliers,
                  rep.dual_accepted, rep.lost, rep.reseeded, rep.ess, run.pos_err.back(),
                  run.rot_err_deg.back());
    prev = T;
  }
  return run;
}

// First frame from which the error stays below the bounds until `until` (exclusive), or
// kNever (larger than any frame: EXPECT_LE(convergedAt(..), N) fails when it never converges).
constexpr int kNever = 1 << 30;
int convergedAt(const FilterRun& r, double pos, double deg, size_t from = 0, size_t until = 0) {
  if (!until) until = r.pos_err.size();
  int first = -1;
  for (size_t k = from; k < until; ++k) {
    const bool ok = r.pos_err[k] < pos && r.rot_err_deg[k] < deg;
    if (ok && first < 0) first = static_cast<int>(k);
    if (!ok) first = -1;
  }
  return first < 0 ? kNever : first;
}

// A place the map does not hold: the same descriptors at shuffled positions.
std::vector<Landmark> shuffledPositions(const std::vector<Landmark>& lms, std::mt19937_64& rng) {
  std::vector<Landmark> alien = lms;
  std::vector<Eigen::Vector3d> pos;
  for (const auto& l : lms) pos.push_back(l.P);
  std::shuffle(pos.begin(), pos.end(), rng);
  for (size_t i = 0; i < alien.size(); ++i) alien[i].P = pos[i];
  return alien;
}

}  // namespace

TEST(SigmaMcl, GlobalLocalizationConvergesAndStays) {
  SyntheticRoom room;
  const auto traj = planarLoop(room, 80);
  for (uint64_t seed : {1, 2, 3}) {
    const FilterRun r = runFilter(traj, seed, 500);
    const int k = convergedAt(r, 0.10, 2.0);
    ASSERT_LT(k, kNever) << "seed " << seed;
    EXPECT_LE(k, 15) << "seed " << seed << " (aim: 0.10 m / 2 deg within 15 frames)";
    EXPECT_EQ(r.reseeds, 0) << "seed " << seed;
    double mean = 0;
    for (size_t i = 15; i < r.pos_err.size(); ++i) mean += r.pos_err[i] / (r.pos_err.size() - 15);
    EXPECT_LT(mean, 0.05) << "seed " << seed;
  }
}

TEST(SigmaMcl, RecoversFromKidnapping) {
  SyntheticRoom room;
  const auto traj = planarLoop(room, 110);
  for (uint64_t seed : {4, 5}) {
    const FilterRun r = runFilter(traj, seed, 500, /*kidnap_at=*/40, /*kidnap_shift=*/200);
    EXPECT_LE(convergedAt(r, 0.10, 2.0, 0, 40), 15) << "seed " << seed;
    EXPECT_GE(r.reseeds, 1) << "seed " << seed;
    const int k = convergedAt(r, 0.20, 6.0, 40);
    ASSERT_GE(k, 40) << "seed " << seed;
    EXPECT_LE(k - 40, 30) << "seed " << seed << ": re-localized " << k - 40 << " frames after";
    // Immediately after the kidnap the estimate is wrong (the test can fail).
    EXPECT_GT(r.pos_err[40], 0.5) << "seed " << seed;
  }
}

TEST(SigmaMcl, TracksHandHeld3dMotion) {
  SyntheticRoom room;
  const auto traj = handHeld3d(room, 120);
  // The trajectory really leaves the plane.
  double zmin = 1e9, zmax = -1e9;
  for (const auto& s : traj) {
    zmin = std::min(zmin, s.pose.translation().z());
    zmax = std::max(zmax, s.pose.translation().z());
  }
  ASSERT_GT(zmax - zmin, 0.8);
  const FilterRun r = runFilter(traj, 6, 500);
  const int k = convergedAt(r, 0.10, 2.0);
  ASSERT_LT(k, kNever);
  EXPECT_LE(k, 15);
}

TEST(SigmaMcl, FallsBackToWheelOdometryWhenVoFails) {
  SyntheticRoom room;
  const auto traj = planarLoop(room, 70);
  const FilterRun r =
      runFilter(traj, 7, 500, -1, 0, /*vo_fail_from=*/30, /*vo_fail_to=*/45, /*wheel=*/true);
  const int k = convergedAt(r, 0.10, 2.0);
  ASSERT_LT(k, kNever);
  EXPECT_LE(k, 15);
  EXPECT_EQ(r.reseeds, 0);
}

TEST(SigmaMcl, HoldsOnWithoutAnyMotionInformation) {
  SyntheticRoom room;
  const auto traj = planarLoop(room, 70);
  const FilterRun r = runFilter(traj, 8, 500, -1, 0, /*vo_fail_from=*/30, /*vo_fail_to=*/40);
  // Within the acceptance bounds throughout (lost-track re-seeding may kick in), back to
  // 0.10 m / 2 deg right after the outage.
  const int k = convergedAt(r, 0.20, 6.0);
  ASSERT_LT(k, kNever);
  EXPECT_LE(k, 15);
  EXPECT_LE(convergedAt(r, 0.10, 2.0, 40), 42);
}

TEST(SigmaMcl, InitialPoseAndSingleFrameLocalization) {
  std::mt19937_64 rng(9);
  SyntheticRoom room;
  auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  MclParams p;
  p.particles = 200;
  SigmaMcl mcl(map, p);
  const auto traj = planarLoop(room, 10);
  Matrix6d cov = Matrix6d::Zero();
  cov.diagonal() << 0.04, 0.04, 0.01, 0.003, 0.003, 0.01;
  mcl.initializeAround(traj[0].pose, cov);
  EXPECT_TRUE(mcl.initialized());
  EXPECT_EQ(mcl.particles().size(), 200u);
  EXPECT_LT((mcl.meanPose().translation() - traj[0].pose.translation()).norm(), 0.1);
  const auto f = renderSyntheticView(lms, traj[5].pose, SyntheticView{}, 0.5, rng);
  const auto r = mcl.localizeOnce(f);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_LT((r.pose.translation() - traj[5].pose.translation()).norm(), 0.10);
  EXPECT_LT(rotationAngle(r.pose, traj[5].pose) * 180 / M_PI, 2.0);
  EXPECT_GT(r.support, 50);
}

// KLD-sampling (amcl's ~min_particles / ~max_particles): the global start uses the largest
// count, a converged belief needs few particles, accuracy unchanged.
TEST(SigmaMcl, KldSamplingShrinksTheConvergedFilter) {
  std::mt19937_64 rng(11);
  SyntheticRoom room;
  auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  MclParams p;
  p.particles = 2000;
  p.min_particles = 100;
  p.max_particles = 2000;
  p.seed = 11;
  SigmaMcl mcl(map, p);
  const auto traj = planarLoop(room, 40);
  std::vector<int> counts;
  double last_err = 1e9, last_deg = 1e9;
  for (size_t k = 0; k < traj.size(); ++k) {
    const StereoFrame f = renderSyntheticView(lms, traj[k].pose, SyntheticView{}, traj[k].t, rng);
    const MotionInput u = k ? motionFromVo(noisyVo(traj[k - 1].pose, traj[k].pose, voCov(), rng))
                            : unknownMotion(p.motion);
    const auto rep = mcl.update(f, u);
    counts.push_back(rep.particles);
    EXPECT_EQ(rep.particles, static_cast<int>(mcl.particles().size()));
    last_err = (mcl.meanPose().translation() - traj[k].pose.translation()).norm();
    last_deg = rotationAngle(mcl.meanPose(), traj[k].pose) * 180 / M_PI;
  }
  EXPECT_EQ(counts.front(), 2000);  // global start: max_particles
  int late_max = 0;
  for (size_t k = 20; k < counts.size(); ++k) late_max = std::max(late_max, counts[k]);
  std::printf("KLD: start %d, frames 20..%zu at most %d particles, end error %.3f m %.2f deg\n",
              counts.front(), counts.size() - 1, late_max, last_err, last_deg);
  EXPECT_GE(late_max, 100);
  EXPECT_LE(late_max, 600);
  EXPECT_LT(last_err, 0.10);
  EXPECT_LT(last_deg, 2.0);
  MclParams bad = p;
  bad.min_particles = 3000;
  EXPECT_THROW(SigmaMcl(map, bad), std::invalid_argument);
}

// An initial pose (initialpose / ~initial_pose_*) is honoured: the lost-track re-seed waits
// initial_pose_grace updates even when the observations disagree, then recovers.
TEST(SigmaMcl, InitialPoseIsHonouredForTheGraceWindow) {
  std::mt19937_64 rng(12);
  SyntheticRoom room;
  auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  MclParams p;
  p.particles = 300;
  p.seed = 12;
  p.initial_pose_grace = 6;
  p.lost_frames = 2;  // shorter than the grace window: the grace, not the lost count, is tested
  SigmaMcl mcl(map, p);
  const auto traj = planarLoop(room, 30);
  Eigen::Isometry3d wrong = traj[0].pose;
  wrong.translation().x() += 1.5;
  Matrix6d cov = Matrix6d::Zero();
  cov.diagonal() << 0.01, 0.01, 0.001, 0.001, 0.001, 0.003;
  mcl.initializeAround(wrong, cov);
  EXPECT_EQ(mcl.initialPoseGraceLeft(), 6);
  int suppressed = 0, reseeded_at = -1;
  for (size_t k = 1; k < traj.size(); ++k) {
    const StereoFrame f = renderSyntheticView(lms, traj[k].pose, SyntheticView{}, traj[k].t, rng);
    const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k - 1].pose, traj[k].pose, voCov(), rng)));
    suppressed += rep.reseed_suppressed;
    if (rep.reseeded && reseeded_at < 0) reseeded_at = static_cast<int>(k);
    if (k <= 6) {
      EXPECT_FALSE(rep.reseeded) << "frame " << k << ": the initial pose was overridden";
      // still where the user put it (moved along with the motion)
      EXPECT_GT((mcl.meanPose().translation() - traj[k].pose.translation()).norm(), 0.8) << k;
    }
  }
  EXPECT_GE(suppressed, 1);
  ASSERT_GT(reseeded_at, 6);
  EXPECT_LT((mcl.meanPose().translation() - traj.back().pose.translation()).norm(), 0.10);
}

// The particles do not depend on the thread count (map search, candidate fits and weights run
// in parallel, sampling is sequential): bit-identical with 1 and 2 threads.
TEST(SigmaMcl, OneAndTwoThreadsGiveBitIdenticalParticles) {
  std::mt19937_64 rng(21);
  SyntheticRoom room;
  const auto lms = makeRoomLandmarks(room, rng);
  const auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  const auto traj = planarLoop(room, 12);
  std::vector<StereoFrame> frames;
  std::vector<MotionInput> us;
  for (size_t k = 0; k < traj.size(); ++k) {
    frames.push_back(renderSyntheticView(lms, traj[k].pose, SyntheticView{}, traj[k].t, rng));
    us.push_back(motionFromVo(noisyVo(traj[k ? k - 1 : 0].pose, traj[k].pose, voCov(), rng)));
  }
  MclParams p;
  p.particles = 400;
  p.seed = 21;
  std::vector<std::unique_ptr<SigmaMcl>> filters;
  for (const int threads : {1, 2}) {
    p.threads = p.correspondences.threads = p.dual.threads = threads;
    filters.emplace_back(new SigmaMcl(map, p));
    for (size_t k = 0; k < frames.size(); ++k) filters.back()->update(frames[k], us[k]);
  }
  const auto& a = filters[0]->particles();
  const auto& b = filters[1]->particles();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 10u);
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE((a[i].matrix().array() == b[i].matrix().array()).all()) << "particle " << i;
  EXPECT_EQ(filters[0]->weights(), filters[1]->weights());
  EXPECT_LT((filters[0]->meanPose().translation() - traj.back().pose.translation()).norm(), 0.2);
}

// A random path can start where the map has nothing (a view the mapping tour never saw): the
// frame's map correspondences are all wrong, yet numerous. Measured on the office_sparse
// random path of seed 2 with the curated loop's map (docs/robustness.md): the global start
// seeded the filter on frame 0 from a candidate explaining 1 correspondence, 16.9 m off, and
// the filter held that pose for 95 frames. Now it waits for a frame whose best candidate
// explains init_min_inliers, and then starts right.
TEST(SigmaMcl, GlobalStartWaitsForAViewTheMapHolds) {
  std::mt19937_64 rng(11);
  SyntheticRoom room;
  const auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  // The unmapped place: the same keys at shuffled positions (every correspondence is wrong).
  const std::vector<Landmark> alien = shuffledPositions(lms, rng);
  const auto traj = planarLoop(room, 30);
  MclParams p;
  p.particles = 300;
  p.seed = 11;
  SigmaMcl mcl(map, p);
  SyntheticView view;
  const int kAlienFrames = 8;
  int alien_correspondences = 0;
  for (int k = 0; k < kAlienFrames; ++k) {
    const StereoFrame f = renderSyntheticView(alien, traj[k].pose, view, traj[k].t, rng);
    const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k].pose, traj[k].pose, voCov(), rng)));
    alien_correspondences += rep.correspondences;
    EXPECT_LT(rep.best_candidate_inliers, 10) << "frame " << k;
    EXPECT_FALSE(mcl.initialized()) << "frame " << k << ": seeded from wrong correspondences";
  }
  // The frames had enough correspondences for candidates (>= 6): the old rule seeded on them.
  EXPECT_GE(alien_correspondences, kAlienFrames * p.dual.min_correspondences);
  for (int k = kAlienFrames; k < 30; ++k) {
    const StereoFrame f = renderSyntheticView(lms, traj[k].pose, view, traj[k].t, rng);
    const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k - 1].pose, traj[k].pose, voCov(), rng)));
    ASSERT_TRUE(mcl.initialized()) << "frame " << k;
    if (k == kAlienFrames) {
      EXPECT_TRUE(rep.initialized_now);
    }
    EXPECT_LT((mcl.meanPose().translation() - traj[k].pose.translation()).norm(), 0.10) << "frame " << k;
    EXPECT_LT(rotationAngle(mcl.meanPose(), traj[k].pose) * 180 / M_PI, 2.0) << "frame " << k;
  }
}

// Periodic floor and ceiling texture (office_sparse: floor tiles every 4 m, ceiling every
// 2.4 m, plain walls) make places a few tiles apart look alike: for a few frames most
// correspondences fit a pose metres away and the true pose explains only a handful. Measured
// on the office_sparse random path of seed 2 (coverage map, docs/robustness.md): the old
// lost-track rule re-seeded onto such aliases 4.0 m and 5.7 m away while the track still
// explained 4-5 correspondences. A track that explains some correspondences is kept
// (lost_track_max_inliers = 1); one that explains none is still re-seeded (kidnap test above).
TEST(SigmaMcl, KeepsATrackThroughAFewFramesOfAliasedViews) {
  std::mt19937_64 rng(21);
  SyntheticRoom room;
  const auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  const auto traj = planarLoop(room, 40);
  MclParams p;
  p.particles = 300;
  p.seed = 21;
  SigmaMcl mcl(map, p);
  SyntheticView view, few = view, alias_view = view;
  few.max_features = 6, few.wrong_fraction = 0, few.clutter = 0;
  alias_view.max_features = 40, alias_view.wrong_fraction = 0, alias_view.clutter = 0;
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() << 0, 1.5, 0;  // the look-alike place
  int lost = 0;
  for (int k = 0; k < 40; ++k) {
    const Eigen::Isometry3d T = traj[k].pose;
    StereoFrame f;
    if (k >= 15 && k < 21) {  // 6 frames: 6 true features and 40 of the place 1.5 m away
      f = renderSyntheticView(lms, T, few, traj[k].t, rng);
      const StereoFrame a = renderSyntheticView(lms, shift * T, alias_view, traj[k].t, rng);
      f.features.insert(f.features.end(), a.features.begin(), a.features.end());
    } else {
      f = renderSyntheticView(lms, T, view, traj[k].t, rng);
    }
    const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k ? k - 1 : 0].pose, T, voCov(), rng)));
    if (k >= 15 && k < 21) {
      lost += rep.best_particle_inliers < p.lost_inlier_ratio * rep.best_candidate_inliers;
      EXPECT_FALSE(rep.reseeded) << "frame " << k;
    }
    if (k >= 3) {
      EXPECT_LT((mcl.meanPose().translation() - T.translation()).norm(), 0.2) << "frame " << k;
    }
  }
  EXPECT_GE(lost, 2);  // the old rule (any weight collapse) would have re-seeded onto the alias
}

// A floor with a periodic texture (the office's 4 m tiles): the map holds the same floor
// landmarks 4 m apart. For 20 frames (twice lost_frames) the camera sees one true wall feature
// and 40 floor features that match the copy 4 m away best: the track explains <= 1, the best
// candidate (the alias) all 40, but none of them above the floor, so the track is not lost and
// the filter stays (the old rule, lost_min_offfloor_inliers 0, re-seeds onto the alias).
int floorAliasRun(int offfloor_min, int* reseeds) {
  std::mt19937_64 rng(31);
  SyntheticRoom room;
  auto lms = makeRoomLandmarks(room, rng);
  std::vector<Landmark> floor;  // floor landmarks (z = 1 cm) in and around the room
  std::uniform_real_distribution<double> U(0, 1);
  for (int i = 0; i < 1500; ++i) {
    Landmark l = lms[i];
    l.P << -2 + 16 * U(rng), -1 + 10 * U(rng), 0.01;
    for (auto& b : l.descriptor) b = static_cast<uint8_t>(U(rng) * 255);
    floor.push_back(l);
  }
  lms.insert(lms.end(), floor.begin(), floor.end());
  auto map = LandmarkMap::fromLandmarks(lms, "room with a tiled floor");
  const auto traj = planarLoop(room, 50);
  MclParams p;
  p.particles = 300;
  p.seed = 31;
  p.lost_min_offfloor_inliers = offfloor_min;
  SigmaMcl mcl(map, p);
  SyntheticView view, one = view, floor_view = view;
  one.max_features = 1, one.wrong_fraction = 0, one.clutter = 0;
  floor_view.max_features = 40, floor_view.wrong_fraction = 0, floor_view.clutter = 0;
  floor_view.cy = 40;  // the floor fills the image
  double worst = 0;
  *reseeds = 0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Isometry3d T = traj[k].pose;
    StereoFrame f;
    if (k >= 15 && k < 35) {  // one true feature + the floor as seen from one tile (4 m) on
      f = renderSyntheticView(lms, T, one, traj[k].t, rng);
      Eigen::Isometry3d tile_on = T;
      tile_on.translation().x() += 4.0;
      const StereoFrame a = renderSyntheticView(floor, tile_on, floor_view, traj[k].t, rng);
      f.features.insert(f.features.end(), a.features.begin(), a.features.end());
    } else {
      f = renderSyntheticView(lms, T, view, traj[k].t, rng);
    }
    const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k ? k - 1 : 0].pose, T, voCov(), rng)));
    *reseeds += rep.reseeded;
    if (k >= 3) worst = std::max(worst, (mcl.meanPose().translation() - T.translation()).norm());
  }
  return static_cast<int>(std::lround(100 * worst));
}

TEST(SigmaMcl, AFloorOnlyLookAlikeIsNotALostTrack) {
  int reseeds = 0, old_reseeds = 0;
  EXPECT_LT(floorAliasRun(6, &reseeds), 20) << "the filter stayed on the track (cm)";
  EXPECT_EQ(reseeds, 0);
  EXPECT_GT(floorAliasRun(0, &old_reseeds), 300) << "the old rule jumps onto the alias (cm)";
  EXPECT_GE(old_reseeds, 1);
}

// A view the map does not hold (a wall the mapping tour never faced): every correspondence is
// wrong, the best candidate explains a few of them by coincidence, and so does the odd motion
// sample. Measured on the office_sparse random path of seed 1 (coverage map,
// docs/robustness.md): 100 such frames, the truth explains 0-1, the filter's heading drifted
// to 8-9 deg as the cloud followed coincidental fits (83 frames beyond 0.2 m / 6 deg). Such
// frames now only move the particles (weight_min_inliers = 2): the track follows the motion.
TEST(SigmaMcl, UnsupportedFramesMoveTheParticlesButDoNotReweightThem) {
  std::mt19937_64 rng(31);
  SyntheticRoom room;
  const auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  // The unmapped view: the room's keys at shuffled positions (all correspondences wrong).
  const std::vector<Landmark> alien = shuffledPositions(lms, rng);
  const auto traj = planarLoop(room, 70);
  const int kFrom = 10, kTo = 60;  // 50 frames of unmapped views
  auto runWith = [&](int weight_min_inliers, int* unsupported) {
    MclParams p;
    p.particles = 300;
    p.seed = 31;
    p.weight_min_inliers = weight_min_inliers;
    SigmaMcl mcl(map, p);
    SyntheticView view;
    std::mt19937_64 r(32);
    double worst = 0;
    *unsupported = 0;
    for (int k = 0; k < 70; ++k) {
      const bool unmapped = k >= kFrom && k < kTo;
      const StereoFrame f = renderSyntheticView(unmapped ? alien : lms, traj[k].pose, view, traj[k].t, r);
      // Accurate VO (a tenth of the usual variance): dead reckoning alone drifts a few cm.
      const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k ? k - 1 : 0].pose, traj[k].pose, voCov() * 0.1, r)));
      EXPECT_FALSE(rep.reseeded) << "frame " << k;
      *unsupported += rep.unsupported;
      if (unmapped) worst = std::max(worst, (mcl.meanPose().translation() - traj[k].pose.translation()).norm());
    }
    return worst;
  };
  int unsupported = 0, unsupported_old = 0;
  const double worst = runWith(2, &unsupported);
  const double worst_old = runWith(0, &unsupported_old);
  std::printf("unmapped frames: worst error %.3f m (%d unsupported), weight_min_inliers 0: %.3f m\n",
              worst, unsupported, worst_old);
  EXPECT_GE(unsupported, (kTo - kFrom) / 2);
  EXPECT_EQ(unsupported_old, 0);
  EXPECT_LT(worst, 0.10);
  EXPECT_GT(worst_old, worst + 0.04);  // the old rule let coincidental fits move the cloud
}

// Two identical places (office_sparse: room B looks like room A 12 m away when only floor
// tiles are in view): for 8 frames the camera sees only what the look-alike place 3 m away
// shows (the track explains nothing, the best candidate everything: "lost" on each). The
// re-seed waits lost_frames (10) consecutive lost frames while the track follows the motion,
// so the filter stays; with the old lost_frames = 2 it jumps to the look-alike place. A real
// kidnap (RecoversFromKidnapping) is still re-localized within 30 frames.
TEST(SigmaMcl, DoesNotJumpToALookAlikePlaceOnAFewAmbiguousFrames) {
  std::mt19937_64 rng(41);
  SyntheticRoom room;
  const auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  const auto traj = planarLoop(room, 40);
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() << 3.0, 0, 0;
  auto runWith = [&](int lost_frames, int* lost, int* reseeds) {
    MclParams p;
    p.particles = 300;
    p.seed = 41;
    p.lost_frames = lost_frames;
    SigmaMcl mcl(map, p);
    SyntheticView view;
    std::mt19937_64 r(42);
    double worst = 0;
    *lost = *reseeds = 0;
    for (int k = 0; k < 40; ++k) {
      const Eigen::Isometry3d T = traj[k].pose;
      const bool ambiguous = k >= 15 && k < 23;
      const StereoFrame f = renderSyntheticView(lms, ambiguous ? shift * T : T, view, traj[k].t, r);
      const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k ? k - 1 : 0].pose, T, voCov(), r)));
      *lost += ambiguous && rep.lost;
      *reseeds += rep.reseeded;
      if (k >= 3) worst = std::max(worst, (mcl.meanPose().translation() - T.translation()).norm());
    }
    return worst;
  };
  int lost = 0, reseeds = 0, lost_old = 0, reseeds_old = 0;
  const double worst = runWith(MclParams().lost_frames, &lost, &reseeds);
  const double worst_old = runWith(2, &lost_old, &reseeds_old);
  std::printf("look-alike frames: worst error %.3f m (%d lost, %d re-seeds); lost_frames 2: %.3f m "
              "(%d re-seeds)\n", worst, lost, reseeds, worst_old, reseeds_old);
  EXPECT_GE(lost, 6);  // the frames really look like the other place
  EXPECT_EQ(reseeds, 0);
  EXPECT_LT(worst, 0.2);
  EXPECT_GE(reseeds_old, 1);
  EXPECT_GT(worst_old, 2.0);  // the old rule jumped to the look-alike place
}

// A confidently drifted belief (0.4 m off, 1 cm spread: what a long stretch of unsupported
// frames leaves, office_sparse seed 2) next to a view the map holds: the dual samples near the
// track explain it, and the defensive prior (weight_support_floor) lets them pull the belief
// back within a few frames without a re-seed. Without it the KDE prior gives them ~0 weight
// and the belief stays off until the lost-track re-seed (lost_frames later).
TEST(SigmaMcl, DefensivePriorPullsADriftedBeliefBack) {
  std::mt19937_64 rng(51);
  SyntheticRoom room;
  const auto lms = makeRoomLandmarks(room, rng);
  auto map = LandmarkMap::fromLandmarks(lms, "synthetic room");
  const auto traj = planarLoop(room, 20);
  auto runWith = [&](double floor, int* reseeds) {
    MclParams p;
    p.particles = 300;
    p.seed = 51;
    p.initial_pose_grace = 0;
    p.weight_support_floor = floor;
    SigmaMcl mcl(map, p);
    Eigen::Isometry3d off = traj[0].pose;
    off.translation() += Eigen::Vector3d(0.3, 0.25, 0);
    Matrix6d cov = Matrix6d::Zero();
    cov.diagonal() << 1e-4, 1e-4, 1e-6, 1e-6, 1e-6, 1e-5;
    mcl.initializeAround(off, cov);
    SyntheticView view;  // a weak view, as in the sparse world: 12 features, 2-3 of them wrong
    view.max_features = 12;
    view.clutter = 0;
    std::mt19937_64 r(52);
    *reseeds = 0;
    int corrected_at = -1;
    for (int k = 1; k < 20; ++k) {
      const StereoFrame f = renderSyntheticView(lms, traj[k].pose, view, traj[k].t, r);
      const auto rep = mcl.update(f, motionFromVo(noisyVo(traj[k - 1].pose, traj[k].pose, voCov(), r)));
      *reseeds += rep.reseeded;
      const double e = (mcl.meanPose().translation() - traj[k].pose.translation()).norm();
      if (e < 0.1 && corrected_at < 0) corrected_at = k;
      if (e >= 0.1) corrected_at = -1;
    }
    return corrected_at;
  };
  int reseeds = 0, reseeds_off = 0;
  const int k = runWith(MclParams().weight_support_floor, &reseeds);
  const int k_off = runWith(0, &reseeds_off);
  std::printf("drifted belief: within 0.1 m from frame %d (%d re-seeds); floor 0: frame %d (%d re-seeds)\n",
              k, reseeds, k_off, reseeds_off);
  ASSERT_GT(k, 0);
  EXPECT_LE(k, 3);
  EXPECT_EQ(reseeds, 0);
  EXPECT_TRUE(k_off < 0 || k_off > 5);  // without it: not corrected, or only by the re-seed
}
