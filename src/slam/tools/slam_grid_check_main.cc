// slam_grid_check: does a saved σSLAM map reload, and does its grid agree with the world's?
//
//   rosrun sigma_robot slam_grid_check --map DIR (--truth GRID.yaml | --world office)
//       [--tolerance CELLS] [--world-from-map x,y,yaw]
//
// Loads the map directory (landmarks.bin, grid.yaml/.pgm, octomap.bt: any problem is an error
// naming the file) and compares its grid with the true grid: a map_server YAML, or the world
// file's obstacle footprints rasterised at the map's resolution (occupied where a footprint
// spans the obstacle height band 0.12-1.9 m, free elsewhere on the floor). Only cells that both
// grids know are compared. Prints one JSON line:
//   {"landmarks","grid_w","grid_h","compared","agree","share","free_share","occupied_share"}
#include <cmath>
#include <cstdio>
#include <string>

#include "common/cli_args.h"
#include "sim/world.h"
#include "slam/map_io.h"
#include "slam/occupancy_grid.h"

namespace {

const char* kUsage =
    "usage: slam_grid_check --map DIR (--truth GRID.yaml | --world NAME|FILE.yaml)\n"
    "       [--tolerance CELLS] [--world-from-map x,y,yaw]\n";

sigma::slam::OccupancyGrid rasterise(const sigma::sim::World& w, double res) {
  sigma::slam::GridParams p;
  p.resolution = res;
  sigma::slam::OccupancyGrid g(Eigen::Vector2d(w.min_x, w.min_y), Eigen::Vector2d(w.max_x, w.max_y), p);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const Eigen::Vector2d c = g.origin() + (Eigen::Vector2d(x, y) + Eigen::Vector2d(0.5, 0.5)) * res;
      bool occ = false;
      for (const auto& f : w.footprints) {
        if (f.z_min > 1.9 || f.z_max < 0.12) continue;
        const double cs = std::cos(f.yaw), sn = std::sin(f.yaw);
        const Eigen::Vector2d d = c - f.center;
        const Eigen::Vector2d l(cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y());
        // A cell is occupied if the footprint overlaps it (half a cell of slack).
        if (std::fabs(l.x()) <= f.half_size.x() + res / 2 && std::fabs(l.y()) <= f.half_size.y() + res / 2) {
          occ = true;
          break;
        }
      }
      const Eigen::Vector2d from = c, to = c;  // single-cell ray: sets the cell
      for (int k = 0; k < 10; ++k) g.addRay(from, to, occ);
    }
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_dir, truth, world;
  int tol = 1;
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto value = [&] { return args.value(); };
      if (a == "--map") map_dir = value();
      else if (a == "--truth") truth = value();
      else if (a == "--world") world = value();
      else if (a == "--tolerance") tol = std::stoi(value());
      else if (a == "--world-from-map") {
        const std::string v = value();
        if (std::sscanf(v.c_str(), "%lf,%lf,%lf", &T.x(), &T.y(), &T.z()) != 3)
          throw std::invalid_argument("--world-from-map needs x,y,yaw");
      } else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (map_dir.empty() || (truth.empty() == world.empty()))
      throw std::invalid_argument("--map and one of --truth / --world are required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam_grid_check: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    const sigma::slam::SavedMap m = sigma::slam::loadMapDirectory(map_dir);
    sigma::slam::OccupancyGrid ref;
    if (!truth.empty()) {
      ref = sigma::slam::OccupancyGrid::readMapServer(truth);
    } else {
      std::string path = world;
      if (path.find('/') == std::string::npos && path.find(".yaml") == std::string::npos)
        path = std::string(SIGMA_SOURCE_DIR) + "/worlds/" + world + ".yaml";
      ref = rasterise(sigma::sim::loadWorld(path), m.grid.resolution());
    }
    const sigma::slam::GridAgreement a = sigma::slam::compareGrids(m.grid, ref, T, tol);
    std::printf("{\"landmarks\":%zu,\"octomap\":%s,\"grid_w\":%d,\"grid_h\":%d,\"compared\":%d,"
                "\"agree\":%d,\"share\":%.4f,\"free_share\":%.4f,\"occupied_share\":%.4f,"
                "\"ref_free\":%d,\"ref_occupied\":%d}\n",
                m.landmarks.size(), m.has_octomap ? "true" : "false", m.grid.width(),
                m.grid.height(), a.compared, a.agree, a.share(),
                a.ref_free ? double(a.free_agree) / a.ref_free : 0.0,
                a.ref_occupied ? double(a.occupied_agree) / a.ref_occupied : 0.0, a.ref_free,
                a.ref_occupied);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam_grid_check: %s\n", e.what());
    return 1;
  }
  return 0;
}
