// The saved map directory maps/<name>/ (docs/map_format.md):
//   landmarks.bin   3D SIFT landmarks, common/landmark.h format (σMCL loads it)
//   grid.yaml/.pgm  2D occupancy grid, map_server format
//   octomap.bt      3D OctoMap (binary)
//   trajectory.tum  the most likely camera trajectory that built it
// Saving writes everything into a staging directory beside the target and then swaps it in
// (common/atomic_file.h replaceDirectory), so a failed save never leaves a partial map over a
// good one.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "common/landmark.h"
#include "common/tum_io.h"
#include "slam/occupancy_grid.h"

namespace sigma {
namespace slam {

struct SavedMap {
  std::vector<Landmark> landmarks;
  OccupancyGrid grid;
  std::vector<StampedPose> trajectory;
  bool has_octomap = false;
};

// `write_octomap(path)` writes the .bt file (may be empty: then no octomap.bt is written).
// Throws std::runtime_error naming the directory or file; the old directory is then intact.
void saveMapDirectory(const std::string& dir, const std::vector<Landmark>& landmarks,
                      const OccupancyGrid& grid, const std::vector<StampedPose>& trajectory,
                      const std::function<void(const std::string&)>& write_octomap);
// Throws std::runtime_error naming the file and what is wrong (missing, corrupt, version).
SavedMap loadMapDirectory(const std::string& dir);

}  // namespace slam
}  // namespace sigma
