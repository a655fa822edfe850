// sim_export_grid: writes the true occupancy grid of a world in map_server format.
//   sim_export_grid WORLD.yaml [OUT_PREFIX] [--resolution 0.15] [--z-max 1.5]
// Default OUT_PREFIX: the world file without ".yaml" + "_grid" (worlds/office_grid.{yaml,pgm}).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/true_grid.h"

int main(int argc, char** argv) {
  using namespace sigma::sim;
  std::string world, out;
  double res = 0.15, zmax = 1.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--resolution" || a == "--z-max") && i + 1 < argc) {
      (a == "--resolution" ? res : zmax) = std::atof(argv[++i]);
    } else if (a[0] == '-') {
      std::fprintf(stderr, "usage: sim_export_grid WORLD.yaml [OUT_PREFIX] [--resolution 0.15] "
                           "[--z-max 1.5]\n");
      return 2;
    } else if (world.empty()) {
      world = a;
    } else {
      out = a;
    }
  }
  if (world.empty() || !(res > 0)) {
    std::fprintf(stderr, "usage: sim_export_grid WORLD.yaml [OUT_PREFIX] [--resolution 0.15]\n");
    return 2;
  }
  if (out.empty())
    out = (world.size() > 5 && world.substr(world.size() - 5) == ".yaml"
               ? world.substr(0, world.size() - 5) : world) + "_grid";
  try {
    const World w = loadWorld(world);
    const TrueGrid g = trueGrid(w, res, zmax);
    writeMapServer(g, out);
    size_t occ = 0;
    for (signed char c : g.cells) occ += c == 100;
    std::printf("{\"world\": \"%s\", \"grid\": \"%s.yaml\", \"width\": %d, \"height\": %d, "
                "\"resolution\": %g, \"occupied_cells\": %zu}\n",
                w.name.c_str(), out.c_str(), g.width, g.height, res, occ);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_export_grid: %s\n", e.what());
    return 1;
  }
  return 0;
}
