#include "nav/costmap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sigma {
namespace nav {

bool GridMap::cellOf(const Eigen::Vector2d& p, int* cx, int* cy) const {
  const double fx = (p.x() - origin.x()) / resolution, fy = (p.y() - origin.y()) / resolution;
  if (!(fx >= 0 && fy >= 0)) return false;
  const int x = static_cast<int>(fx), y = static_cast<int>(fy);
  if (x >= width || y >= height) return false;
  *cx = x;
  *cy = y;
  return true;
}

void GridMap::validate(const std::string& what) const {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument(what + ": empty grid (" + std::to_string(width) + " x " +
                                std::to_string(height) + " cells)");
  if (!(resolution > 0) || !std::isfinite(resolution))
    throw std::invalid_argument(what + ": resolution must be > 0, got " +
                                std::to_string(resolution));
  if (cells.size() != size_t(width) * height)
    throw std::invalid_argument(what + ": " + std::to_string(cells.size()) + " cells for a " +
                                std::to_string(width) + " x " + std::to_string(height) + " grid");
  if (!origin.allFinite()) throw std::invalid_argument(what + ": origin is not finite");
}

GridMap GridMap::fromTrinaryPgm(const std::string& path, double resolution, const Eigen::Vector2d& origin) {
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty() || img.type() != CV_8UC1) throw std::runtime_error("cannot read " + path + " as an 8-bit PGM");
  GridMap m(img.cols, img.rows, resolution, origin);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const int v = img.at<unsigned char>(img.rows - 1 - y, x);
      m.at(x, y) = v < 50 ? 100 : (v == 205 ? -1 : 0);
    }
  return m;
}

uint8_t inflationCost(double d, const CostmapParams& p) {
  const double inscribed = p.robot_radius + p.clearance;
  if (d <= 0) return Costmap::kLethal;
  if (d <= inscribed + 1e-9) return Costmap::kInscribed;
  if (d > p.inflation_radius) return Costmap::kFree;
  return static_cast<uint8_t>(
      std::lround((Costmap::kInscribed - 1) * std::exp(-p.cost_scaling_factor * (d - inscribed))));
}

Costmap::Costmap(const GridMap& map, const CostmapParams& p) : p_(p), map_(map) {
  map_.validate("costmap static map");
  const size_t n = map_.cells.size();
  static_obstacle_.assign(n, 0);
  static_unknown_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const int v = map_.cells[i];
    if (v < 0) static_unknown_[i] = 1;
    else if (v >= p_.occupied_threshold) static_obstacle_[i] = 1;
  }
  hits_.assign(n, 0);
  seen_.assign(n, -1e300);
  inflate();
  static_dist_ = dist_;  // no local obstacles yet
}

void Costmap::setParams(const CostmapParams& p) {
  *this = Costmap(map_, p);
}

uint8_t Costmap::costAt(const Eigen::Vector2d& p) const {
  int x, y;
  if (!map_.cellOf(p, &x, &y)) return kUnknown;
  return cost(x, y);
}

void Costmap::inflate() {
  const int w = map_.width, h = map_.height;
  const int need = std::max(1, p_.obstacle_hits);
  // distanceTransform: distance of every non-zero pixel to the nearest zero pixel.
  cv::Mat src(h, w, CV_8U);
  for (int y = 0; y < h; ++y) {
    unsigned char* row = src.ptr<unsigned char>(y);
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      row[x] = (static_obstacle_[i] || hits_[i] >= need) ? 0 : 1;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cost_.assign(size_t(w) * h, kFree);
  dist_.assign(size_t(w) * h, 0.f);
  const bool any_obstacle = cv::countNonZero(src) < w * h;
  for (int y = 0; y < h; ++y) {
    const float* drow = dist.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      const double d = any_obstacle ? drow[x] * map_.resolution : 1e9;
      dist_[i] = static_cast<float>(d);
      uint8_t c = inflationCost(d, p_);
      if (static_unknown_[i] && c != kLethal && p_.unknown_is_obstacle) c = kUnknown;
      cost_[i] = c;
    }
  }
}

bool Costmap::explainedByStatic(const Eigen::Vector2d& eye, const Eigen::Vector2d& q) const {
  const Eigen::Vector2d d = q - eye;
  const double r = d.norm();
  if (r < 1e-6) return false;
  const double end = r + p_.obstacle_static_margin + p_.obstacle_range_error * r * r;
  const double step = 0.5 * map_.resolution;
  for (double s = 0; s <= end; s += step) {
    int x, y;
    if (!map_.cellOf(eye + (s / r) * d, &x, &y)) return s < r;  // off the map before the point
    if (static_obstacle_[size_t(y) * map_.width + x]) return true;
  }
  return false;
}

void Costmap::updateObstacles(const std::vector<Eigen::Vector2d>& obstacles,
                              const std::vector<Eigen::Vector2d>& free_points, double now,
                              const Eigen::Vector2d* eye) {
  const size_t n = hits_.size();
  // A cell gains one hit per view however many of the view's points fall in it: obstacle_hits
  // counts views (a single frame's stereo mismatch puts dozens of points into a cell).
  std::vector<uint8_t> in_view(n, 0);
  for (const auto& q : free_points) {
    int x, y;
    if (map_.cellOf(q, &x, &y)) hits_[size_t(y) * map_.width + x] = 0;
  }
  // The line-of-sight test once per cell (at its first point): 0 untested, 1 explained, 2 not.
  std::vector<uint8_t> los;
  const bool test_los = eye && p_.obstacle_range_error >= 0;
  if (test_los) los.assign(n, 0);
  for (const auto& q : obstacles) {
    int x, y;
    if (!map_.cellOf(q, &x, &y)) continue;
    const size_t i = size_t(y) * map_.width + x;
    if (static_dist_[i] < p_.obstacle_static_margin) continue;
    if (test_los) {
      if (!los[i]) los[i] = explainedByStatic(*eye, q) ? 1 : 2;
      if (los[i] == 1) continue;
    }
    if (in_view[i]) continue;
    in_view[i] = 1;
    if (hits_[i] < 255) ++hits_[i];
    seen_[i] = now;
  }
  if (!p_.obstacle_memory)
    for (size_t i = 0; i < n; ++i)
      if (!in_view[i]) hits_[i] = 0;
  if (p_.obstacle_memory && p_.obstacle_decay > 0)
    for (size_t i = 0; i < n; ++i)
      if (hits_[i] && now - seen_[i] > p_.obstacle_decay) hits_[i] = 0;
  inflate();
}

void Costmap::decay(double now) {
  if (!(p_.obstacle_decay > 0)) return;
  bool changed = false;
  for (size_t i = 0; i < hits_.size(); ++i)
    if (hits_[i] && now - seen_[i] > p_.obstacle_decay) {
      hits_[i] = 0;
      changed = true;
    }
  if (changed) inflate();
}

void Costmap::clearObstacles() {
  std::fill(hits_.begin(), hits_.end(), 0);
  inflate();
}

int Costmap::clearObstaclesNear(const Eigen::Vector2d& p, double radius) {
  const int need = std::max(1, p_.obstacle_hits);
  const int r = static_cast<int>(std::ceil(radius / map_.resolution));
  int cx, cy, n = 0;
  if (!map_.cellOf(p, &cx, &cy)) return 0;
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x) {
      if (!map_.inside(x, y) || (map_.centre(x, y) - p).norm() > radius) continue;
      uint8_t& h = hits_[size_t(y) * map_.width + x];
      n += h >= need;
      h = 0;
    }
  if (n) inflate();
  return n;
}

int Costmap::obstacleCells() const {
  const int need = std::max(1, p_.obstacle_hits);
  return static_cast<int>(std::count_if(hits_.begin(), hits_.end(),
                                        [need](uint8_t h) { return h >= need; }));
}

std::vector<Eigen::Vector2d> Costmap::obstacleCellCentres() const {
  const int need = std::max(1, p_.obstacle_hits);
  std::vector<Eigen::Vector2d> out;
  for (int y = 0; y < map_.height; ++y)
    for (int x = 0; x < map_.width; ++x)
      if (hits_[size_t(y) * map_.width + x] >= need) out.push_back(map_.centre(x, y));
  return out;
}

std::vector<int8_t> Costmap::toOccupancy() const {
  std::vector<int8_t> out(cost_.size());
  for (size_t i = 0; i < cost_.size(); ++i) {
    const uint8_t c = cost_[i];
    if (c == kUnknown) out[i] = -1;
    else if (c == kLethal) out[i] = 100;
    else if (c == kInscribed) out[i] = 99;
    else out[i] = static_cast<int8_t>(std::lround(c * 98.0 / 252.0));
  }
  return out;
}

}  // namespace nav
}  // namespace sigma
