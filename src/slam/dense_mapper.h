// Occupancy grid and OctoMap from dense stereo along the most likely trajectory (thesis §6.5:
// "trivially compute 2D occupancy grids" from the dense correlation stereo, [TSM+97]).
//
// Per keyframe, OpenCV StereoSGBM gives a dense disparity image; its points are moved into
// base_link (z up). Points between obstacle_min_height and obstacle_max_height above the floor
// are obstacles, points within floor_tolerance of the floor are free floor. Per image column,
// the nearest obstacle (the column's maximum obstacle disparity) within max_range ends a ray
// (free cells along it, an occupied end cell); a column without an obstacle gives a free ray
// to its farthest floor point. The rays and a subsample of the 3D points are kept per
// keyframe in the camera frame, so the grid and the OctoMap can be rebuilt along whichever
// trajectory is the most likely one when they are published or saved.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/stereo_camera.h"
#include "common/tum_io.h"
#include "slam/occupancy_grid.h"

namespace cv {
class Mat;
}

namespace sigma {
namespace slam {

struct DenseMapperParams {
  int num_disparities = 64;       // SGBM search range (multiple of 16) [px]
  int block_size = 7;             // SGBM window
  int pixel_step = 2;             // use every n-th row/column of the disparity image
  double max_range = 5.0;         // rays end here without an obstacle [m]
  double min_range = 0.3;
  double floor_tolerance = 0.06;  // |height| below this: floor [m]
  double obstacle_min_height = 0.12, obstacle_max_height = 1.9;  // [m] above the floor
  int octomap_point_step = 4;     // every n-th used pixel goes into the OctoMap
  double octomap_resolution = 0.05;
  double keyframe_distance = 0.25, keyframe_angle = 0.2;  // new keyframe after moving [m], [rad]
  GridParams grid;
};

class DenseMapper {
 public:
  DenseMapper(const StereoCamera& cam, const Eigen::Isometry3d& base_to_cam,
              const DenseMapperParams& params = {});
  ~DenseMapper();
  // Raw cameras (features/ros/stereo_info_geometry.h): the images given to addFrame are the
  // rectified ones, but base_to_cam and the poses are of the raw left optical frame, with
  // x_rect = R1 x_raw. Keyframe points are then stored in the raw frame (R1^T P_rect).
  // Identity (default): rectified cameras.
  void setRectification(const Eigen::Matrix3d& R1) { R1t_ = R1.transpose(); }
  // Adds a keyframe from a rectified 8-bit stereo pair if the camera moved enough since the
  // last one (by `T_map_cam`, the current estimate). Returns true if it was added.
  bool addFrame(double stamp, const cv::Mat& left, const cv::Mat& right,
                const Eigen::Isometry3d& T_map_cam);
  size_t keyframes() const;
  // The grid along `trajectory` (camera poses in the map; keyframes are placed at the pose with
  // their stamp, or the nearest earlier one).
  OccupancyGrid buildGrid(const std::vector<StampedPose>& trajectory) const;
  // Writes the OctoMap (.bt) of the keyframes' points along `trajectory`.
  void writeOctomap(const std::vector<StampedPose>& trajectory, const std::string& path) const;

 private:
  struct Keyframe;
  StereoCamera cam_;
  Eigen::Matrix3d R1t_ = Eigen::Matrix3d::Identity();  // raw <- rectified left
  Eigen::Isometry3d base_to_cam_;
  DenseMapperParams p_;
  std::vector<Keyframe> keyframes_;
  bool have_last_ = false;
  Eigen::Isometry3d last_pose_;
};

}  // namespace slam
}  // namespace sigma
