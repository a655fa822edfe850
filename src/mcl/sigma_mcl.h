// sigma-MCL (thesis chapter 5): a particle filter over the full 6-DoF pose of the camera (left
// optical frame) in a 3D SIFT landmark map, with the mixture proposal of §5.5:
//   q = (1 - phi) q~ + phi q,   phi = mixing_ratio = 0.8 weighting the MOTION model
// (DIGEST §12: sigma-MCL's phi is on the motion model; sigma-SLAM's is on the other side).
// Per update, round(phi * N) particles are motion samples s ~ p(s | s_{t-1}, u_t) (parents
// drawn from Bel(s_{t-1}) by low-variance resampling) and N - round(phi * N) are dual samples
// s~ ~ q~ = p(y|s~)/pi(y) (dual_proposal.h). All are weighted on one scale by the mixture
// ("balance heuristic") importance weight
//   w(s) = p(y|s) b(s) / (phi b(s) + (1 - phi) q~(s)),   b(s) = p(s | u_t, Bel(s_{t-1})),
// which is MCL's p(y|s) (up to 1/phi) for samples where the motion model dominates and the
// dual weight of Eq. 5.3, pi(y) b(s~) / (1 - phi), where q~ dominates. b is evaluated as a
// Gaussian kernel density over (up to kde_max_centers of) the particles moved by the mean
// motion, kernel covariance = motion noise + bandwidth^2 (motion_model.h); q~ is the exact
// candidate mixture density the dual samples are drawn from. (Normalising the two sets
// separately, as in [TF00], lets a wrong-but-confident motion set keep phi of the mass.)
// Then low-variance resampling. The initial belief (global localization) and the re-seed after
// a lost track both draw all particles from the dual proposal. A lost track = weight collapse:
// the best motion sample explains fewer than lost_inlier_ratio of the correspondences the best
// dual candidate explains, for lost_frames consecutive frames.
#pragma once
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "common/stage_timer.h"
#include "common/stereo_frame.h"
#include "mcl/correspondences.h"
#include "mcl/dual_proposal.h"
#include "mcl/landmark_map.h"
#include "mcl/motion_model.h"
#include "mcl/observation_model.h"
#include "mcl/ransac_localizer.h"

namespace sigma {
namespace mcl {

struct MclParams {
  int particles = 500;  // particles at the start (global localization, initial pose)
  // KLD-sampling (Fox 2003, as amcl): after each update the particle count adapts within
  // [min_particles, max_particles] to the spread of the belief, binned at kld_bin_xyz x
  // kld_bin_yaw (yaw: heading of the camera's optical axis): the number of samples for which
  // the KL divergence between the sample-based and the true posterior stays below kld_err with
  // probability 1 - kld_delta (kld_z = its upper quantile). 0 = both `particles` (fixed count).
  int min_particles = 0, max_particles = 0;
  double kld_err = 0.01, kld_z = 0.99;
  double kld_bin_xyz = 0.5, kld_bin_yaw = 10.0 * M_PI / 180.0;
  // After initializeAround (initialpose, ~initial_pose_*), the lost-track re-seed waits this
  // many updates: the given pose is honoured and the particles refine around it.
  int initial_pose_grace = 10;
  double mixing_ratio = 0.8;  // phi, share of motion samples
  uint64_t seed = 0;
  CorrespondenceParams correspondences;
  ObservationParams observation;
  DualProposalParams dual;
  MotionParams motion;
  RansacParams ransac;
  Vector6d kde_bandwidth = (Vector6d() << 0.01, 0.01, 0.01, 0.02, 0.02, 0.02).finished();
  // Samples within this angle of the predicted mean rotation are scored with information
  // matrices computed once at that rotation (observation_model.h) [rad]; 0 = always exact.
  double shared_information_angle = 0.05;
  int kde_max_centers = 64;    // kernel centres of p(s|u,Bel) (subsampled by weight)
  // Global start (and requestGlobalLocalization): the filter is seeded from the first frame
  // whose best dual candidate explains at least this many correspondences; a frame with fewer
  // (a view the map does not hold: every candidate is a fit of wrong correspondences) leaves
  // the filter uninitialized instead of seeding it at a confidently wrong pose.
  int init_min_inliers = 10;
  int lost_min_inliers = 10;         // the best candidate must explain at least this many
  double lost_inlier_ratio = 0.5;    // ... and the best particle fewer than this share of it
  // Consecutive lost frames before re-seeding (2 before 2026-12-15). Meanwhile the track
  // moves with the motion model (unsupported frames, weight_min_inliers), so a look-alike
  // place that outscores it for a few frames (office_sparse seed 2: room A 12 m from room B,
  // 2 frames) does not take the filter; a kidnapped robot is re-localized this many frames on.
  int lost_frames = 10;
  // ... and the best particle at most this many (negative = no limit): a track that still
  // explains some correspondences is not lost, it is in an ambiguous place (periodic floor or
  // ceiling texture: the best candidate can be an alias a few tiles away).
  int lost_track_max_inliers = 1;
  // ... and the best candidate must explain at least this many correspondences with landmarks
  // more than floor_band above the map's floor (z = 0; 0 = no such rule). A floor tiled with a
  // repeating texture (the office: 4 m tiles, 22 % of its floor landmarks have their nearest
  // descriptor a whole number of tiles away) gives look-alike candidates made of floor
  // landmarks only: turning in place in the corridor the track explained 0-1 correspondences
  // for 3 s, the best candidate 10+ floor ones 8 m away, and the re-seed took the filter
  // there (nav_eval goal 6, 2026-12-15). Walls and furniture are not periodic.
  int lost_min_offfloor_inliers = 6;
  double floor_band = 0.15;  // [m]
  // Unsupported frames: when no motion sample (nor a dual sample near the track, below)
  // explains at least this many correspondences, the
  // frame's observation does not reweight the particles (motion update only; 0 = always
  // reweight, the rule before 2026-12-15). In a view the map does not hold (or an aliased one)
  // every correspondence is wrong, and the few particles that happen to fit one of them
  // (d^2 below outlier_d2: a weight e^(outlier_d2/2) ~ 400 times the others) would take the
  // whole cloud there: on the office_sparse random path of seed 1 the heading drifted 8 deg in
  // 40 such frames, 0.1 deg with the wheel-bridged motion alone. The lost-track rule still
  // looks at such frames (a kidnapped track explains nothing either).
  int weight_min_inliers = 2;
  // ... dual samples count as support within this distance [m] (plus 3 sigma of the belief's
  // position spread) of the predicted mean: after a long stretch of unsupported frames the
  // cloud is wide and thin, and the candidate that explains the view near it must be able to
  // correct it (office_sparse seed 2: 0.15-0.26 m from the track, 7-9 inliers, no motion
  // sample explaining any; otherwise the estimate wandered 1.5 m off for 39 frames).
  double weight_support_radius = 0.5;
  // Defensive prior there: a dual sample within that radius (and cluster_angle) of the
  // predicted mean that explains at least lost_min_inliers correspondences has at least this share of a uniform prior density over the region, so a
  // candidate that explains the view can pull a confidently drifted belief back (the KDE prior
  // alone gave such samples ~0 weight: seed 2, 0.4-1.5 m off for 41 frames). 0 = off.
  double weight_support_floor = 0.01;
  double cluster_radius = 0.5;       // [m] particles within this and cluster_angle of the
  double cluster_angle = 0.35;       // [rad] densest particle make up the mean pose
  // Particle weights over this many threads (0 = all cores); correspondences.threads and
  // dual.threads do the same for the map search and the candidate fits.
  int threads = 0;
};

struct MclUpdateReport {
  int correspondences = 0;
  int candidates = 0;
  int best_candidate_inliers = 0;
  int best_particle_inliers = 0;   // best motion sample
  int best_supported_inliers = 0;  // ... or dual sample near the track (weight_support_radius)
  // Diagnostics (mcl_offline --log): correspondences the predicted mean pose (previous mean
  // moved by u_t) explains, and the best candidate's distance from it [m] (-1: none).
  int track_inliers = 0;
  double best_candidate_offset_m = -1;
  int motion_samples = 0, dual_samples = 0;
  int dual_accepted = 0;  // dual samples the prior b(s~) does not suppress (w factor > 1e-6)
  bool initialized_now = false;  // this frame seeded the filter (global start)
  bool lost = false;             // weight collapse seen this frame
  int best_candidate_offfloor_inliers = -1;  // of those above the floor band (-1: not computed)
  bool reseeded = false;         // particles re-drawn from the dual proposal
  bool reseed_suppressed = false;  // lost, but within initial_pose_grace of an initial pose
  bool unsupported = false;      // no motion sample explained weight_min_inliers: motion only
  int particles = 0;             // particle count after the update (KLD-sampling)
  double log_pi = 0;             // log pi(y_t)
  double ess = 0;                // effective sample size before resampling
  // Wall time of the stages [ms]: map correspondences (kd-tree), dual proposal (k LM fits),
  // sampling + weighting + resampling + estimate.
  double ms_correspondences = 0, ms_dual = 0, ms_filter = 0;
};

class SigmaMcl {
 public:
  SigmaMcl(std::shared_ptr<const LandmarkMap> map, const MclParams& params);

  const MclParams& params() const { return params_; }
  // Changes the parameters between updates (dynamic_reconfigure): models, mixing ratio,
  // KLD bounds, lost-track rule. Throws std::invalid_argument (as the constructor) and then
  // keeps the old parameters. The seed is not re-applied.
  void setParams(const MclParams& params);
  const LandmarkMap& map() const { return *map_; }
  bool initialized() const { return initialized_; }

  // Updates left in which an initial pose is protected from the lost-track re-seed.
  int initialPoseGraceLeft() const { return grace_left_; }
  // Global localization: the next update() seeds all particles from that frame's dual
  // proposal (and keeps trying on later frames until one has enough correspondences).
  void requestGlobalLocalization() { initialized_ = false; }
  // Re-initialises around pose (T_map_cam) with covariance in the tangent [dT, w] (ROS order).
  void initializeAround(const Eigen::Isometry3d& pose, const Matrix6d& covariance);
  // One filter step: motion u_t (from the previous update's frame to this frame) then the
  // observation. Throws std::runtime_error for features not in a camera optical frame.
  MclUpdateReport update(const StereoFrame& frame, const MotionInput& u);
  // Motion only (a frame without observations).
  void predict(const MotionInput& u);
  // Single-frame adaptive-RANSAC answer (§5.6); does not touch the particles.
  RansacResult localizeOnce(const StereoFrame& frame);
  // Benches: wall time per stage of update() added to *times (nullptr = off, the default):
  // "correspondences", "dual_proposal", "proposal" (motion and dual samples, the propagated
  // belief), "weights", "resample" (KLD), "estimate". The caller keeps *times alive.
  void setStageTimes(StageTimes* times) { times_ = times; }

  const std::vector<Eigen::Isometry3d>& particles() const { return particles_; }
  const std::vector<double>& weights() const { return weights_; }
  // Weighted mean of the densest cluster (T_map_cam) and its covariance in the tangent
  // [x, y, z, rot_x, rot_y, rot_z] at the mean (map frame; ROS PoseWithCovariance order).
  Eigen::Isometry3d meanPose() const { return mean_; }
  const Matrix6d& covariance() const { return cov_; }

 private:
  void seedFromDual(const DualProposal& dual);
  StageTimes* times_ = nullptr;
  void estimate();

  std::shared_ptr<const LandmarkMap> map_;
  MclParams params_;
  ObservationModel obs_;
  MotionModel motion_;
  std::mt19937_64 rng_;
  bool initialized_ = false;
  int lost_count_ = 0;
  int grace_left_ = 0;  // updates in which the lost-track re-seed is suppressed
  int minParticles() const { return params_.min_particles > 0 ? params_.min_particles : params_.particles; }
  int maxParticles() const { return params_.max_particles > 0 ? params_.max_particles : params_.particles; }
  // KLD-sampling: resampled indices of `next` by weights w, as many as the belief needs.
  std::vector<int> kldResample(const std::vector<Eigen::Isometry3d>& next,
                               const std::vector<double>& w);
  std::vector<Eigen::Isometry3d> particles_;
  std::vector<double> weights_;
  Eigen::Isometry3d mean_ = Eigen::Isometry3d::Identity();
  Matrix6d cov_ = Matrix6d::Identity();
};

}  // namespace mcl
}  // namespace sigma
