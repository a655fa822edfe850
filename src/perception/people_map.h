// People map P_p(x, t) (thesis §2.4, DIGEST §2.4), ROS-free:
//   1. skin pixels (the face detector's colour model, threshold, majority filter) are lifted to
//      3-D with the stereo depth and moved into the map frame (z up, z = 0 the floor);
//   2. each is projected to the floor (its x, y) and rejected where the static map says no
//      person can be (the map was made with nobody present): occupied cells and cells within
//      ~wall_margin of them (walls, furniture, posters on walls), unknown cells and cells off the
//      map; with a live obstacle grid also the cells it currently sees free;
//   3. the remaining evidence per cell is integrated with exponential decay:
//        P <- P exp(-dt / decay_time);  P <- P + (1 - P) gain min(1, n / saturation)
//   4. clusters: cells of the (Gaussian-smoothed) P above cluster_threshold, 8-connected, then
//      merged when their centres are closer than merge_distance (a group is one cluster);
//      position = mean of the merged blobs' P-weighted centres, weight = sum of P.
#pragma once
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "perception/face_detector.h"

namespace sigma {
namespace perception {

// An occupancy grid as nav_msgs/OccupancyGrid holds it: row-major from the lower-left cell,
// -1 unknown, 0..100 occupancy.
struct Grid {
  int width = 0, height = 0;
  double resolution = 0.1;
  double origin_x = 0, origin_y = 0;  // map position of cell (0, 0)'s lower-left corner
  std::vector<signed char> cells;
  bool cellOf(double x, double y, int* cx, int* cy) const;
  signed char at(int x, int y) const { return cells[static_cast<size_t>(y) * width + x]; }
};

struct PeopleMapParams {
  double skin_threshold = 0.1;     // as the face detector's (shares its SkinModel)
  int majority_window = 7;
  int pixel_step = 2;              // use every n-th row and column
  double min_range = 0.5, max_range = 5.0;      // depth of used pixels [m]
  double min_height = 0.5, max_height = 2.1;    // height of used skin points [m]
  int occupied_threshold = 50;     // static map cells >= this are obstacles
  double wall_margin = 0.25;       // [m] evidence this close to an obstacle cell is rejected
  double decay_time = 60.0;        // [s] time constant of the decay
  double gain = 0.3;               // evidence weight per frame
  double saturation = 4;           // points per cell for full evidence
  double smooth_sigma = 0.2;       // [m] Gaussian for clustering
  double cluster_threshold = 0.2;  // smoothed P above this belongs to a cluster
  double merge_distance = 1.5;     // [m] clusters closer than this are one group
};

struct PersonCluster {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double weight = 0;
  int cells = 0;
};

struct PeopleMapStats {
  int skin_points = 0, rejected_static = 0, rejected_live = 0, rejected_range = 0, used = 0;
};

class PeopleMap {
 public:
  // `static_map` sets the people map's geometry (same cells). Throws std::runtime_error on an
  // empty map.
  PeopleMap(const Grid& static_map, const SkinModel& skin = {}, const PeopleMapParams& p = {});

  // One frame at time t [s]: bgr CV_8UC3 + depth CV_32FC1 [m] of the same size, intrinsics,
  // T_map_cam the camera optical frame in the map. `live` (optional): current obstacle grid
  // (any geometry; its free cells reject evidence). Throws on bad input (as the face detector).
  PeopleMapStats update(double t, const cv::Mat& bgr, const cv::Mat& depth, const Intrinsics& K,
                        const Eigen::Isometry3d& T_map_cam, const Grid* live = nullptr);
  // Decays to time t without evidence.
  void decayTo(double t);

  // P_p as a grid (0..100, -1 where the static map rules people out).
  Grid toGrid() const;
  std::vector<PersonCluster> clusters() const;
  const cv::Mat& probability() const { return p_; }  // CV_32FC1, row 0 = lowest y
  void setParams(const PeopleMapParams& p) { params_ = p; }
  void setSkinModel(const SkinModel& s) { skin_ = s; }
  const PeopleMapParams& params() const { return params_; }

 private:
  Grid map_;
  SkinModel skin_;
  PeopleMapParams params_;
  cv::Mat allowed_;  // CV_8UC1: 1 where people can be
  cv::Mat p_;
  double t_ = 0;
  bool have_t_ = false;
};

}  // namespace perception
}  // namespace sigma
