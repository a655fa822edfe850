// Map <-> view correspondences y_t = {l_i <-> o_j} (thesis §5.3): each stereo feature of the
// current frame is matched by SIFT key against the map's kd-tree (Lowe ratio test). Some of
// them are wrong; the observation density truncates their influence (observation_model.h).
#pragma once
#include <vector>

#include <Eigen/Core>

#include "common/stereo_frame.h"
#include "mcl/landmark_map.h"

namespace sigma {
namespace mcl {

struct Correspondence {
  int feature = -1;   // index into StereoFrame::features
  int landmark = -1;  // index into LandmarkMap::landmarks()
  Eigen::Vector3d P_obs = Eigen::Vector3d::Zero();  // camera (left optical) frame [m]
  Eigen::Matrix3d C_obs = Eigen::Matrix3d::Identity();
  Eigen::Vector3d P_map = Eigen::Vector3d::Zero();  // map frame [m]
  Eigen::Matrix3d C_map = Eigen::Matrix3d::Identity();
  float distance = 0;  // SIFT key distance
};

struct CorrespondenceParams {
  float ratio = 0.8f;           // Lowe ratio: best < ratio * second best
  float max_distance = 0;       // absolute SIFT distance cap (0 = none)
  double max_depth = 20.0;      // ignore features farther than this [m] (unreliable depth)
  int max_correspondences = 400;  // keep the best (smallest distance) ones
  int threads = 0;  // kd-tree queries split over this many threads (0 = all cores)
};

// Throws std::runtime_error if the frame is not in a camera optical frame: more than half of
// its features have non-finite points or z <= 0 (optical frames have z forward, so every
// triangulated point has z > 0; a base_link-frame cloud fails this).
std::vector<Correspondence> findCorrespondences(const LandmarkMap& map, const StereoFrame& frame,
                                                const CorrespondenceParams& params = {});

}  // namespace mcl
}  // namespace sigma
