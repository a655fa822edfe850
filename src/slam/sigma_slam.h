// σSLAM (thesis chapter 6, Algorithm 4): a Rao-Blackwellised particle filter over camera
// trajectories; each particle holds its own map of 3D SIFT landmarks, one EKF per landmark,
// in a SharedLandmarkMap (maps are shared between particles until they differ).
//
// Pose: the full 6-DoF pose of the left optical frame in the map frame is sampled (VO gives a
// 6-DoF motion with covariance). With `planar` the sampled pose is projected so that base_link
// stays on the plane of the first pose (z, roll, pitch of the base fixed) — an option for
// wheeled robots on flat floors; off by default.
//
// Mixing ratio φ: the probability of drawing from q_global (Eq. 6.12; see global_proposal.h).
// Per frame: share of old landmarks (unseen for > old_age s) among the landmarks matched this
// frame; mixture on when it exceeds old_share_threshold, φ = min(max_mixing_ratio, share).
#pragma once
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/landmark.h"
#include "common/stage_timer.h"
#include "common/stereo_frame.h"
#include "common/tum_io.h"
#include "slam/global_proposal.h"
#include "slam/landmark_catalog.h"
#include "slam/motion_model.h"
#include "slam/shared_landmark_map.h"

namespace sigma {
namespace slam {

struct SlamParams {
  int particles = 500;
  bool mixture = true;  // false: the standard (motion-model) proposal only
  double max_innovation = kDefaultMaxInnovation;  // T_l (Eq. 6.6)
  double old_age = 120.0;             // [s] a landmark unseen this long is "old"
  double old_share_threshold = 0.3;   // Algorithm 4: mixture when old/total > 30 %
  double max_mixing_ratio = 0.5;      // φ in [0, 0.5]
  // Addition to the thesis' rule: also use the mixture (φ = max_mixing_ratio) when fewer than
  // this share of the correspondences are inliers (d^2 < T_l) at the most likely particle's
  // motion-predicted pose, i.e. when the motion model has lost the map (0 disables).
  double lost_inlier_share = 0.3;
  // Use q_global only when its mean explains more correspondences (d^2 < T_l) than the most
  // likely particle's motion-predicted pose (off: the thesis' rule alone; issue #10 item 6).
  bool mixture_needs_better_fit = false;
  GlobalProposalParams global;        // 200 candidates etc.
  AssociationParams association;
  double resample_threshold = 0.5;    // resample when N_eff < this * N
  double ekf_gate = 11.34;            // χ²(3) 99 %: larger innovations skip the EKF update
  double max_new_depth = 8.0;         // stability: new landmarks only closer than this [m]
  double max_new_sigma = 0.8;         // stability: and with sqrt(max eigenvalue of C^L) below [m]
  int prune_window = 8;               // frames: landmarks seen once and not again are dropped
  int min_observations_to_save = 2;   // landmarks exported by bestMap()
  bool planar = false;
  Eigen::Isometry3d base_to_cam = Eigen::Isometry3d::Identity();  // left optical in base_link
  // VO covariances (J^T J)^-1 ignore model errors and biases; the motion model uses
  // motion_cov_scale * Cov(u_t) (1 = as reported).
  double motion_cov_scale = 1.0;
  // Factor on the front end's point covariances C^L. The sift_stereo model (0.5 px, 0.35 px
  // disparity) is optimistic for matched SIFT keypoints: 16 (4x the standard deviations)
  // took the office star run from 0.35 m to 0.05 m ATE (docs/slam.md); 1 = as reported.
  double observation_cov_scale = 16.0;
  WheelOdometryNoise odom_noise;      // fallback when VO fails
  double lost_sigma_rot = 0.05;       // neither VO nor odometry: identity motion with this
  double lost_sigma_trans = 0.10;     //   spread [rad], [m]
  uint64_t seed = 0;
  // Particle weights and landmark updates over this many threads (0 = all cores); the
  // particles do not depend on it (each thread writes only its own particles).
  int threads = 0;
};

// What happened in one update (for logs, tests, the progress line).
struct StepReport {
  int frame = 0;
  int features = 0, matches = 0, new_landmarks = 0, pruned = 0;
  double old_share = 0, phi = 0;
  double inlier_share = 0;  // at the most likely particle's motion-predicted pose
  double best_inlier_share = 0;  // at the most likely particle's new pose
  double global_inlier_share = 0;  // at q_global's mean (when the mixture is used)
  bool mixture_used = false, resampled = false;
  bool global_rejected = false;  // mixture_needs_better_fit turned q_global off
  double n_eff = 0;
  std::string motion_source;  // "vo" (or MotionEstimate::source: "visual", "fused", "wheel"),
                              // "odom", "none", "first"
};

class SigmaSlam {
 public:
  // T_map_cam0: pose of the first camera frame in the map frame.
  explicit SigmaSlam(const SlamParams& params,
                     const Eigen::Isometry3d& T_map_cam0 = Eigen::Isometry3d::Identity());
  ~SigmaSlam();

  // One filter update. `vo` is the camera motion since the previous frame (ignored on the
  // first frame; when !vo.ok() the wheel odometry `odom_base` — odom -> base_link at this
  // frame, if `has_odom` — gives the motion instead). Frames with no features only move the
  // particles.
  StepReport process(const StereoFrame& frame, const MotionEstimate& vo, bool has_odom = false,
                     const Eigen::Isometry3d& odom_base = Eigen::Isometry3d::Identity());

  const SlamParams& params() const { return params_; }
  // Changes the tunable parameters (dynamic_reconfigure); the particle count, the seed and
  // base_to_cam keep their values from construction.
  void setParams(const SlamParams& p);
  int frames() const { return frame_; }
  int particleCount() const { return static_cast<int>(particles_.size()); }
  size_t bestIndex() const { return best_; }
  Eigen::Isometry3d bestPose() const;
  std::vector<Eigen::Isometry3d> particlePoses() const;
  std::vector<double> weights() const;  // normalised
  // Entropy of a Gaussian fitted to the particles' [roll, pitch, yaw, x, y, z] (gmapping's
  // ~entropy, in nats).
  double poseEntropy() const;
  // The most likely particle's trajectory (camera optical frame in the map), one per frame.
  std::vector<StampedPose> bestTrajectory() const;
  // The most likely particle's live landmarks seen in >= min_observations_to_save frames.
  std::vector<Landmark> bestMap() const;
  size_t liveLandmarks() const { return catalog_.aliveCount(); }
  // Bytes held by all particles' landmark maps (shared nodes once).
  size_t mapBytes() const;
  // Benches: wall time per stage of process() added to *times (nullptr = off, the default):
  // "associate" (descriptor data association), "proposal" (mixing ratio, q_global, sampling),
  // "weights", "resample" (normalisation, best particle, resampling), "map_update" (EKFs,
  // new landmarks, pruning, trajectories). The caller keeps *times alive.
  void setStageTimes(StageTimes* times) { times_ = times; }

 private:
  StageTimes* times_ = nullptr;
  struct TrajNode;
  struct Particle {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    double log_w = 0;
    SharedLandmarkMap map;
    std::shared_ptr<TrajNode> traj;
  };
  void resample(const std::vector<double>& w);  // also remaps gate_row_ to the parents
  void updateMaps(const StereoFrame& frame, const Association& a,
                  const std::vector<Correspondence>& z, StepReport* r);
  Eigen::Isometry3d projectPlanar(const Eigen::Isometry3d& T_map_cam) const;

  SlamParams params_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  LandmarkCatalog catalog_;
  size_t best_ = 0;
  int frame_ = 0;
  double plane_z_ = 0;  // base_link height of the first pose (planar option)
  // This frame's EKF gate decisions (squared Mahalanobis distance <= ekf_gate) from the
  // distances the weights computed, particle-major (row r: one per correspondence); particle
  // i's update reuses row gate_row_[i] (its own, or after resampling its parent's: same pose,
  // same map). Empty = compute anew.
  std::vector<char> gate_pass_;
  std::vector<int> gate_row_;
  bool have_prev_odom_ = false;
  Eigen::Isometry3d prev_odom_ = Eigen::Isometry3d::Identity();
};

}  // namespace slam
}  // namespace sigma
