// The true occupancy grid of a world (what a perfect 2D map of it looks like), and its export
// in map_server format (YAML + PGM), for tests that compare mapped or planned grids.
#pragma once
#include <string>
#include <vector>

#include "sim/world.h"

namespace sigma {
namespace sim {

struct TrueGrid {
  int width = 0, height = 0;            // cells
  double resolution = 0.15;             // [m / cell]
  double origin_x = 0, origin_y = 0;    // world position of cell (0, 0)'s lower-left corner
  std::vector<signed char> cells;       // row-major from the lower-left: 0 free, 100 occupied,
                                        // -1 unknown (off the floor)
  signed char at(int x, int y) const { return cells[static_cast<size_t>(y) * width + x]; }
  // Cell containing world point (x, y); false if outside the grid.
  bool cellOf(double x, double y, int* cx, int* cy) const;
};

// A cell is occupied when any part of an obstacle footprint lower than z_max (walls, boxes;
// not people) lies inside it (tested on a 5 x 5 sub-grid per cell), unknown when its centre is
// off the floor, free otherwise.
TrueGrid trueGrid(const World& world, double resolution = 0.15, double z_max = 1.5);

// Writes <prefix>.pgm (254 free, 0 occupied, 205 unknown; first row = highest y) and
// <prefix>.yaml (image, resolution, origin, negate 0, occupied_thresh 0.65,
// free_thresh 0.196), each atomically. Throws std::runtime_error naming the file.
void writeMapServer(const TrueGrid& grid, const std::string& prefix);

}  // namespace sim
}  // namespace sigma
