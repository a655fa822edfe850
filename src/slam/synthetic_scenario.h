// Synthetic landmark worlds for testing and benchmarking the filter without images: random 3D
// points on the walls of a room, a known camera trajectory, stereo observations with the
// covariance a real stereo camera would give them, SIFT-like descriptors (a random 128-byte
// vector per point plus noise per view), a share of wrong descriptor matches, and noisy VO.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "common/stereo_camera.h"
#include "common/stereo_frame.h"
#include "common/tum_io.h"

namespace sigma {
namespace slam {

struct SyntheticParams {
  double room_x = 10, room_y = 8, room_z = 2.5;  // room [0,x] x [0,y] x [0,z] (z up) [m]
  int landmarks = 3000;                           // on the four walls
  double cam_height = 1.0;                        // [m]
  int frames_per_loop = 200;                      // frames per circuit of the rectangle
  int loops = 2;
  double margin = 2.0;                            // rectangle inset from the walls [m]
  double dt = 0.1;                                // [s] per frame
  double pixel_sigma = 0.5;                       // stereo pixel noise [px]
  int descriptor_noise = 6;                       // uniform ± per byte and view
  double wrong_share = 0.05;  // features whose descriptor is another landmark's (bad match)
  double max_range = 7.0;     // features only closer than this [m]
  int max_features = 250;     // per frame
  double vo_sigma_rot = 0.003, vo_sigma_trans = 0.01;   // actual VO noise per frame
  double vo_bias_yaw = 0.0;   // systematic VO yaw error per frame [rad] (drift)
  uint64_t seed = 1;
};

struct SyntheticFrame {
  StereoFrame frame;
  MotionEstimate vo;                       // noisy delta, with its covariance
  Eigen::Isometry3d T_world_cam;           // ground truth
  std::vector<int> true_landmark;          // per feature (the descriptor's owner)
};

struct SyntheticScenario {
  StereoCamera camera;
  std::vector<Eigen::Vector3d> landmarks;  // world frame
  std::vector<SyntheticFrame> frames;
  std::vector<StampedPose> groundTruth() const;
  // VO dead reckoning from the first true pose.
  std::vector<StampedPose> deadReckoning() const;
};

SyntheticScenario makeSyntheticScenario(const SyntheticParams& p);

// ATE RMSE [m] of `est` against `gt` matched by index after aligning the first poses
// (no fitting: the filter starts at the true first pose).
double ateRmse(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est);

}  // namespace slam
}  // namespace sigma
