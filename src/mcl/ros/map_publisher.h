// The occupancy grid of a saved map directory (grid.yaml + grid.pgm, map_server format:
// docs/map_format.md) as nav_msgs/OccupancyGrid, for sigma_mcl's latched `map` and
// `map_metadata` (Debian has no map_server). ROS messages only; no nodelet code.
#pragma once
#include <string>

#include <nav_msgs/OccupancyGrid.h>

namespace sigma {

// Reads `yaml_path` (map_server keys image, resolution, origin, negate, occupied_thresh,
// free_thresh; mode trinary/scale) and its image. Cells: 100 occupied, 0 free, -1 unknown;
// row 0 of the message is the smallest y (image rows flipped). Throws std::runtime_error
// naming the file and the key for a missing/unreadable file or a bad value.
nav_msgs::OccupancyGrid loadOccupancyGridYaml(const std::string& yaml_path,
                                              const std::string& frame_id);

}  // namespace sigma
