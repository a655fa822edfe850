// From a rectified stereo pair to what the navigator sees: the dense disparity (OpenCV
// StereoSGBM, as the σSLAM grid uses), the floor mask (FloorModel), the floor projections of
// obstacle and floor pixels for the costmap's local layer, and the occupancy of the three
// windows (left, centre, right) the path-following POMDP observes (thesis Fig B.3).
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "common/stereo_camera.h"

namespace cv {
class Mat;
}

namespace sigma {
namespace nav {

struct DisparityParams {
  int num_disparities = 64;  // multiple of 16 [px]
  int block_size = 7;
  // Left-right consistency (SGBM's disp12MaxDiff, px; < 0 off): pixels half-occluded beside a
  // near edge (reception's counter corner against the wall) otherwise take random matches,
  // 30 px too large, and became obstacles 0.6 m in front of the home base.
  int lr_max_diff = -1;
  // SGBM's speckle filter: disparity blobs of fewer pixels (varying by <= speckle_range px) are
  // dropped. At 50 a 4 x 20 px strip of half-occluded pixels beside reception's counter corner
  // (a 57 px match, 0.6 m in front of the home base) survived and held docks 0.2 m short; 200
  // removes it, halves the phantoms in front of people and keeps 98 % of the office's wall cells
  // (nav_view_phantoms --speckle W,R on seeded random poses).
  int speckle_window = 200;  // [px]
  int speckle_range = 2;     // [px]
};
// CV_32F disparity [px] of a rectified 8-bit pair (<= 0 where SGBM has none).
void computeDisparity(const cv::Mat& left, const cv::Mat& right, const DisparityParams& p,
                      cv::Mat* disparity);

class FloorModel;
// The navigator's view of one rectified pair: the disparity (computeDisparity) and the floor
// mask at head `tilt` (rad below the horizontal, FloorModel::floorMask) median-cleaned with
// `mask_median` (cleanMask), as the nodelet runs it on every frame.
void floorView(const cv::Mat& left, const cv::Mat& right, const DisparityParams& dp, const FloorModel& floor,
               double tilt, int mask_median, cv::Mat* disparity, cv::Mat* floor_mask);

// Median filter of the floor mask (ksize odd, <= 1: none): fills single-pixel holes that
// disparity noise leaves in the floor and removes isolated floor pixels on obstacles.
void cleanMask(cv::Mat* mask, int ksize);

struct ProjectionParams {
  int pixel_step = 2;            // every n-th row / column
  double max_range = 4.0;        // [m] ignore pixels farther than this (along the floor)
  // Obstacle pixels farther than this are not marked (costmap_2d's obstacle_range; floor pixels
  // still clear up to max_range). Depth error grows with range^2: with f*b = 30 px m (320 px,
  // 0.12 m baseline) one px of disparity is 0.2 m at 2.5 m but 0.5 m at 4 m, and a far wall's
  // few-px mismatch lands as a phantom at the end of the range [m].
  double obstacle_range = 2.5;
  double min_height = 0.05;      // [m] obstacle pixels between min and max height above floor
  double max_height = 1.6;
  // A floor pixel whose disparity reads delta px too large triangulates H * delta / d above the
  // floor (H: camera height, d: the disparity read): 7 cm per px at 2 m, 14 cm at 4 m. Obstacle
  // pixels must stand higher than a floor pixel `floor_disparity_margin` px off would [px].
  double floor_disparity_margin = 1.5;
  int left_margin = 64;          // SGBM's left border without a full search range [px]
};
// Projects pixels into the map frame (z up, floor at z = 0): floor-mask pixels to
// `free_points`, non-floor pixels with a disparity, a height in range and within obstacle_range to
// `obstacles` (and, when given, their pixels (u, v) to `obstacle_pixels`, in the same order).
// `T_map_cam` = the left optical frame in the map.
void projectView(const cv::Mat& disparity, const cv::Mat& floor_mask, const StereoCamera& cam,
                 const Eigen::Isometry3d& T_map_cam, const ProjectionParams& p,
                 std::vector<Eigen::Vector2d>* obstacles, std::vector<Eigen::Vector2d>* free_points,
                 std::vector<Eigen::Vector2i>* obstacle_pixels = nullptr);

// The camera pose for projecting a view onto a planar floor: the robot's planar pose in the map
// (x, y, yaw of map -> base, from T_map_cam and T_base_cam) composed with the exact base ->
// camera transform. The localization's z, roll and pitch (a 6-DoF sigma-MCL: +-3 cm, +-0.7 deg)
// are noise for a wheeled base on a floor, and raised the near floor above min_height.
Eigen::Isometry3d planarCameraPose(const Eigen::Isometry3d& T_map_cam, const Eigen::Isometry3d& T_base_cam);

struct WindowParams {
  double top = 0.5;      // windows span rows [top, bottom) as fractions of the height
  double bottom = 1.0;
  double side = 1.0 / 3;  // left window: columns [0, side); right: [1 - side, 1); centre between
  int left_margin = 64;   // columns without disparity on the left, excluded from the left window
};
struct WindowOccupancy {
  double left = 0, centre = 0, right = 0;  // share of non-floor pixels, 0..1
};
WindowOccupancy windowOccupancy(const cv::Mat& floor_mask, const WindowParams& p);

}  // namespace nav
}  // namespace sigma
