// 2D log-odds occupancy grid (thesis §6.5 / [TSM+97]; 0.15 m cells) with ray updates, and
// map_server YAML + PGM export/import.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sigma {
namespace slam {

struct GridParams {
  double resolution = 0.15;  // [m] per cell
  double l_occ = 0.85;       // log-odds added at a ray's end point
  double l_free = -0.4;      // log-odds added along a ray
  double l_min = -5, l_max = 5;
  double occupied_logodds = 0.5;  // cell occupied above, free below -free_logodds
  double free_logodds = 0.5;
};

class OccupancyGrid {
 public:
  enum Cell : int8_t { kUnknown = -1, kFree = 0, kOccupied = 100 };

  OccupancyGrid() = default;
  // Grid covering [min, max] (map frame, metres).
  OccupancyGrid(const Eigen::Vector2d& min, const Eigen::Vector2d& max, const GridParams& p);
  int width() const { return w_; }
  int height() const { return h_; }
  double resolution() const { return p_.resolution; }
  const Eigen::Vector2d& origin() const { return origin_; }  // map coords of cell (0, 0) corner
  bool cellOf(const Eigen::Vector2d& xy, int* cx, int* cy) const;
  // Free along from -> to, occupied at `to` when `hit`.
  void addRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool hit);
  float logOdds(int cx, int cy) const { return lo_[cy * w_ + cx]; }
  Cell cell(int cx, int cy) const;
  // nav_msgs/OccupancyGrid data order: row-major from (0, 0), -1 / 0 / 100.
  std::vector<int8_t> toRos() const;

  // map_server files: `<dir>/<stem>.pgm` + `<dir>/<stem>.yaml` (trinary: 0 occupied,
  // 254 free, 205 unknown; occupied_thresh 0.65, free_thresh 0.196). Throws std::runtime_error
  // naming the file.
  void writeMapServer(const std::string& dir, const std::string& stem) const;
  // Reads a map_server YAML + PGM (P5 8-bit); cells become kOccupied/kFree/kUnknown by the
  // YAML thresholds. Throws std::runtime_error naming the file and what is wrong.
  static OccupancyGrid readMapServer(const std::string& yaml_path);

 private:
  GridParams p_;
  int w_ = 0, h_ = 0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<float> lo_;
};

// Agreement of `grid` with a reference grid on the reference's known cells that `grid` has
// seen (both known): share of those cells with the same free/occupied label; also counts.
struct GridAgreement {
  int compared = 0, agree = 0;
  int ref_free = 0, ref_occupied = 0, free_agree = 0, occupied_agree = 0;
  double share() const { return compared ? double(agree) / compared : 0.0; }
};
// `T_ref_grid` maps grid (map frame) coordinates into the reference's frame (x, y, yaw).
GridAgreement compareGrids(const OccupancyGrid& grid, const OccupancyGrid& ref,
                           const Eigen::Vector3d& T_ref_grid_xyyaw, int occupied_tolerance_cells = 1);

}  // namespace slam
}  // namespace sigma
