#include "sim/true_grid.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/atomic_file.h"

namespace sigma {
namespace sim {

bool TrueGrid::cellOf(double x, double y, int* cx, int* cy) const {
  *cx = static_cast<int>(std::floor((x - origin_x) / resolution));
  *cy = static_cast<int>(std::floor((y - origin_y) / resolution));
  return *cx >= 0 && *cy >= 0 && *cx < width && *cy < height;
}

TrueGrid trueGrid(const World& world, double resolution, double z_max) {
  if (!(resolution > 0)) throw std::runtime_error("trueGrid: resolution must be > 0");
  TrueGrid g;
  g.resolution = resolution;
  g.origin_x = world.min_x;
  g.origin_y = world.min_y;
  g.width = static_cast<int>(std::ceil((world.max_x - world.min_x) / resolution - 1e-9));
  g.height = static_cast<int>(std::ceil((world.max_y - world.min_y) / resolution - 1e-9));
  g.cells.assign(static_cast<size_t>(g.width) * g.height, 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const double cx = g.origin_x + (x + 0.5) * resolution, cy = g.origin_y + (y + 0.5) * resolution;
      if (cx > world.max_x || cy > world.max_y) g.cells[static_cast<size_t>(y) * g.width + x] = -1;
    }
  const int sub = 5;
  for (const Footprint& f : world.footprints) {
    if (f.z_min >= z_max) continue;
    const double c = std::cos(f.yaw), s = std::sin(f.yaw);
    const double ex = std::abs(c) * f.half_size.x() + std::abs(s) * f.half_size.y();
    const double ey = std::abs(s) * f.half_size.x() + std::abs(c) * f.half_size.y();
    int x0, y0, x1, y1;
    g.cellOf(f.center.x() - ex, f.center.y() - ey, &x0, &y0);
    g.cellOf(f.center.x() + ex, f.center.y() + ey, &x1, &y1);
    for (int y = std::max(0, y0); y <= std::min(g.height - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(g.width - 1, x1); ++x) {
        bool hit = false;
        for (int j = 0; j < sub && !hit; ++j)
          for (int i = 0; i < sub && !hit; ++i) {
            const double px = g.origin_x + (x + (i + 0.5) / sub) * resolution - f.center.x();
            const double py = g.origin_y + (y + (j + 0.5) / sub) * resolution - f.center.y();
            const double lx = c * px + s * py, ly = -s * px + c * py;
            hit = std::abs(lx) <= f.half_size.x() && std::abs(ly) <= f.half_size.y();
          }
        if (hit) g.cells[static_cast<size_t>(y) * g.width + x] = 100;
      }
  }
  return g;
}

void writeMapServer(const TrueGrid& g, const std::string& prefix) {
  const std::string pgm = prefix + ".pgm", yaml = prefix + ".yaml";
  {
    AtomicFile f(pgm);
    f.stream() << "P5\n# true occupancy grid, " << g.resolution << " m/cell\n"
               << g.width << " " << g.height << "\n255\n";
    std::string row(static_cast<size_t>(g.width), '\0');
    for (int y = g.height - 1; y >= 0; --y) {
      for (int x = 0; x < g.width; ++x) {
        const signed char v = g.at(x, y);
        row[x] = static_cast<char>(v < 0 ? 205 : v >= 50 ? 0 : 254);
      }
      f.stream().write(row.data(), row.size());
    }
    f.commit();
  }
  const size_t slash = pgm.find_last_of('/');
  AtomicFile f(yaml);
  f.stream() << std::setprecision(10) << "image: "
             << (slash == std::string::npos ? pgm : pgm.substr(slash + 1)) << "\n"
             << "resolution: " << g.resolution << "\n"
             << "origin: [" << g.origin_x << ", " << g.origin_y << ", 0.0]\n"
             << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  f.commit();
}

}  // namespace sim
}  // namespace sigma
