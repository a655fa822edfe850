#include "slam/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "common/atomic_file.h"

namespace sigma {
namespace slam {

OccupancyGrid::OccupancyGrid(const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                             const GridParams& p)
    : p_(p), origin_(min) {
  w_ = std::max(1, static_cast<int>(std::ceil((max.x() - min.x()) / p.resolution)));
  h_ = std::max(1, static_cast<int>(std::ceil((max.y() - min.y()) / p.resolution)));
  lo_.assign(static_cast<size_t>(w_) * h_, 0.f);
}

bool OccupancyGrid::cellOf(const Eigen::Vector2d& xy, int* cx, int* cy) const {
  *cx = static_cast<int>(std::floor((xy.x() - origin_.x()) / p_.resolution));
  *cy = static_cast<int>(std::floor((xy.y() - origin_.y()) / p_.resolution));
  return *cx >= 0 && *cy >= 0 && *cx < w_ && *cy < h_;
}

void OccupancyGrid::addRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool hit) {
  int x0, y0, x1, y1;
  cellOf(from, &x0, &y0);
  cellOf(to, &x1, &y1);
  // Bresenham from the start cell to the end cell (exclusive of the end when hit).
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy, x = x0, y = y0;
  while (true) {
    if (x == x1 && y == y1) break;
    if (x >= 0 && y >= 0 && x < w_ && y < h_) {
      float& v = lo_[y * w_ + x];
      v = std::max<float>(p_.l_min, v + p_.l_free);
    }
    const int e2 = 2 * err;
    if (e2 >= dy) { err += dy; x += sx; }
    if (e2 <= dx) { err += dx; y += sy; }
  }
  if (x1 >= 0 && y1 >= 0 && x1 < w_ && y1 < h_) {
    float& v = lo_[y1 * w_ + x1];
    v = hit ? std::min<float>(p_.l_max, v + p_.l_occ) : std::max<float>(p_.l_min, v + p_.l_free);
  }
}

OccupancyGrid::Cell OccupancyGrid::cell(int cx, int cy) const {
  const float v = lo_[cy * w_ + cx];
  if (v > p_.occupied_logodds) return kOccupied;
  if (v < -p_.free_logodds) return kFree;
  return kUnknown;
}

std::vector<int8_t> OccupancyGrid::toRos() const {
  std::vector<int8_t> d(lo_.size());
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) d[y * w_ + x] = cell(x, y);
  return d;
}

void OccupancyGrid::writeMapServer(const std::string& dir, const std::string& stem) const {
  {
    AtomicFile f(dir + "/" + stem + ".pgm");
    auto& o = f.stream();
    o << "P5\n" << w_ << " " << h_ << "\n255\n";
    for (int y = h_ - 1; y >= 0; --y)  // image row 0 is the top (largest y)
      for (int x = 0; x < w_; ++x) {
        const Cell c = cell(x, y);
        o.put(static_cast<char>(c == kOccupied ? 0 : c == kFree ? 254 : 205));
      }
    f.commit();
  }
  AtomicFile f(dir + "/" + stem + ".yaml");
  f.stream() << "image: " << stem << ".pgm\nresolution: " << p_.resolution << "\norigin: ["
             << origin_.x() << ", " << origin_.y() << ", 0.0]\nnegate: 0\n"
             << "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  f.commit();
}

OccupancyGrid OccupancyGrid::readMapServer(const std::string& yaml_path) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    throw std::runtime_error("grid map '" + yaml_path + "' is missing or not YAML: " + e.what());
  }
  if (!y["image"] || !y["resolution"] || !y["origin"])
    throw std::runtime_error("grid map '" + yaml_path + "' lacks image, resolution or origin");
  std::string image = y["image"].as<std::string>();
  if (image.empty() || image[0] != '/') {
    const auto slash = yaml_path.rfind('/');
    image = (slash == std::string::npos ? std::string(".") : yaml_path.substr(0, slash)) + "/" + image;
  }
  const double res = y["resolution"].as<double>();
  const double occ_th = y["occupied_thresh"] ? y["occupied_thresh"].as<double>() : 0.65;
  const double free_th = y["free_thresh"] ? y["free_thresh"].as<double>() : 0.196;
  const bool negate = y["negate"] ? y["negate"].as<int>() != 0 : false;
  if (!(res > 0)) throw std::runtime_error("grid map '" + yaml_path + "': resolution must be > 0");
  std::ifstream in(image, std::ios::binary);
  if (!in) throw std::runtime_error("grid image '" + image + "' (from " + yaml_path + ") is missing");
  std::string magic;
  int w = 0, h = 0, maxv = 0;
  in >> magic;
  auto skip = [&] {
    in >> std::ws;
    while (in.peek() == '#') { std::string l; std::getline(in, l); in >> std::ws; }
  };
  skip(); in >> w; skip(); in >> h; skip(); in >> maxv;
  in.get();
  if (magic != "P5" || w <= 0 || h <= 0 || maxv <= 0 || maxv > 255)
    throw std::runtime_error("grid image '" + image + "' is not an 8-bit binary PGM (P5)");
  std::vector<unsigned char> px(static_cast<size_t>(w) * h);
  if (!in.read(reinterpret_cast<char*>(px.data()), px.size()))
    throw std::runtime_error("grid image '" + image + "' is truncated");
  GridParams p;
  p.resolution = res;
  const Eigen::Vector2d o(y["origin"][0].as<double>(), y["origin"][1].as<double>());
  OccupancyGrid g(o, o + Eigen::Vector2d(w * res, h * res), p);
  g.w_ = w;
  g.h_ = h;
  g.lo_.assign(static_cast<size_t>(w) * h, 0.f);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      double v = px[r * w + c] / double(maxv);
      const double occ = negate ? v : 1.0 - v;
      float& l = g.lo_[(h - 1 - r) * w + c];
      l = occ > occ_th ? p.l_max : occ < free_th ? p.l_min : 0.f;
    }
  return g;
}

GridAgreement compareGrids(const OccupancyGrid& grid, const OccupancyGrid& ref,
                           const Eigen::Vector3d& T, int tol) {
  GridAgreement a;
  const double c = std::cos(T.z()), s = std::sin(T.z());
  for (int gy = 0; gy < grid.height(); ++gy)
    for (int gx = 0; gx < grid.width(); ++gx) {
      const OccupancyGrid::Cell mine = grid.cell(gx, gy);
      if (mine == OccupancyGrid::kUnknown) continue;
      const Eigen::Vector2d p = grid.origin() + (Eigen::Vector2d(gx, gy) + Eigen::Vector2d(0.5, 0.5)) *
                                                    grid.resolution();
      const Eigen::Vector2d q(c * p.x() - s * p.y() + T.x(), s * p.x() + c * p.y() + T.y());
      int rx, ry;
      if (!ref.cellOf(q, &rx, &ry)) continue;
      const OccupancyGrid::Cell truth = ref.cell(rx, ry);
      if (truth == OccupancyGrid::kUnknown) continue;
      // An occupied cell agrees when the reference has an occupied cell within `tol` cells
      // (the reference walls are one cell thick; stereo ranges are not more precise).
      // Free cells must match exactly.
      const int t = mine == OccupancyGrid::kOccupied ? tol : 0;
      bool same = false;
      for (int dy = -t; dy <= t && !same; ++dy)
        for (int dx = -t; dx <= t && !same; ++dx) {
          const int x = rx + dx, y = ry + dy;
          if (x >= 0 && y >= 0 && x < ref.width() && y < ref.height())
            same = ref.cell(x, y) == mine;
        }
      ++a.compared;
      a.agree += same;
      if (truth == OccupancyGrid::kFree) { ++a.ref_free; a.free_agree += same; }
      else { ++a.ref_occupied; a.occupied_agree += same; }
    }
  return a;
}

}  // namespace slam
}  // namespace sigma
