// Synthetic landmark worlds and stereo views for sigma-MCL's tests and benchmark (no images):
// random 3D SIFT landmarks on the walls and furniture of a room with random descriptors, and
// views from a known camera pose with stereo-triangulation noise (sigma_z ~ z^2), descriptor
// noise, wrong correspondences (features carrying another landmark's key) and unmatched
// clutter. Also VO motion with a known covariance, and trajectories (planar and full 3-D).
#pragma once
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "common/landmark.h"
#include "common/pose.h"
#include "common/stereo_frame.h"
#include "common/tum_io.h"

namespace sigma {
namespace mcl {

struct SyntheticRoom {
  double size_x = 10, size_y = 8, height = 2.6;  // room [0,size_x] x [0,size_y] x [0,height]
  int wall_landmarks = 3000, furniture_landmarks = 600;
  double map_sigma = 0.01;  // landmark position std in the map [m]
};
std::vector<Landmark> makeRoomLandmarks(const SyntheticRoom& room, std::mt19937_64& rng);

struct SyntheticView {
  double fx = 400, cx = 320, cy = 240, width = 640, height = 480, baseline = 0.12;
  double pixel_sigma = 0.5;     // [px] on u, v and disparity
  double min_depth = 0.4, max_depth = 8.0;
  int max_features = 250;
  double descriptor_sigma = 6;  // per-bin noise on the landmark's key
  double wrong_fraction = 0.2;  // features with another landmark's key (wrong correspondences)
  int clutter = 30;             // extra features with random keys (no map landmark)
};
StereoFrame renderSyntheticView(const std::vector<Landmark>& world,
                                const Eigen::Isometry3d& T_world_cam, const SyntheticView& view,
                                double stamp, std::mt19937_64& rng);

// VO between two true camera poses, corrupted by N(0, cov) on [roll,pitch,yaw,x,y,z].
MotionEstimate noisyVo(const Eigen::Isometry3d& T_prev, const Eigen::Isometry3d& T_cur,
                       const Matrix6d& cov, std::mt19937_64& rng);

// Camera (left optical) poses along an ellipse in the room at 1.1 m height looking along the
// direction of travel (planar), `frames` poses, about 5 cm apart.
std::vector<StampedPose> planarLoop(const SyntheticRoom& room, int frames);
// Same path with the camera tilting (pitch +-20 deg, roll +-10 deg) and changing height
// (0.6 .. 1.6 m): the thesis' hand-held run.
std::vector<StampedPose> handHeld3d(const SyntheticRoom& room, int frames);

}  // namespace mcl
}  // namespace sigma
