#include "perception/people_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "common/pose.h"
#include "common/timing.h"
#include "sim/stereo_renderer.h"
#include "sim/true_grid.h"
#include "sim/world.h"

namespace sigma {
namespace perception {

std::string PeopleEvalResult::json(const PeopleEvalOptions& o) const {
  std::ostringstream s;
  s.precision(4);
  s << "{\"world\": \"" << o.world << "\", \"frames\": " << frames << ", \"seed\": " << o.seed
    << ", \"groups\": " << groups << ", \"clusters\": " << clusters
    << ", \"clusters_on_obstacles\": " << clusters_on_obstacles
    << ", \"max_group_error_m\": " << max_group_error_m
    << ", \"mean_group_error_m\": " << mean_group_error_m
    << ", \"ms_per_update\": " << ms_per_update << ", \"cluster_positions\": [";
  for (size_t i = 0; i < cluster_positions.size(); ++i)
    s << (i ? ", " : "") << "[" << cluster_positions[i].x() << ", " << cluster_positions[i].y() << "]";
  s << "]}";
  return s.str();
}

PeopleEvalResult evaluatePeopleMap(const PeopleEvalOptions& o) {
  const sim::World world = sim::loadWorld(o.world);
  const sim::TrueGrid tg = sim::trueGrid(world);
  Grid g;
  g.width = tg.width;
  g.height = tg.height;
  g.resolution = tg.resolution;
  g.origin_x = tg.origin_x;
  g.origin_y = tg.origin_y;
  g.cells = tg.cells;
  PeopleMap map(g, SkinModel(), o.params);

  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  sim::RenderOptions ro;
  ro.seed = o.seed;
  sim::StereoRenderer renderer(world, cam, ro);
  const Intrinsics K{cam.fx, cam.fy, cam.cx, cam.cy};
  std::vector<Eigen::Vector2d> stations = o.stations;
  if (stations.empty()) {
    const double w = world.max_x - world.min_x, h = world.max_y - world.min_y;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        stations.emplace_back(world.min_x + w * (0.25 + 0.25 * i), world.min_y + h * (0.25 + 0.25 * j));
  }
  PeopleEvalResult r;
  double ms = 0, t = 0;
  for (const Eigen::Vector2d& st : stations) {
    if (world.collides(st.x(), st.y(), 0.25)) continue;
    for (int k = 0; k < o.headings; ++k, t += 0.5) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = Eigen::AngleAxisd(2 * M_PI * k / o.headings, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                   baseToOptical();
      T.translation() = Eigen::Vector3d(st.x(), st.y(), 1.0);
      cv::Mat left, right, depth, color;
      renderer.render(T, t, &left, &right, &depth, &color);
      if (o.stereo) depth = stereoDepth(left, right, cam.fx, cam.baseline);
      const auto t0 = std::chrono::steady_clock::now();
      map.update(t, color, depth, K, T);
      ms += msSince(t0);
      ++r.frames;
    }
  }
  // Groups of standing people (single linkage < 1.5 m).
  std::vector<std::vector<Eigen::Vector2d>> groups;
  for (const sim::Person& p : world.people) {
    if (!p.path.empty()) continue;
    std::vector<size_t> near;
    for (size_t i = 0; i < groups.size(); ++i)
      for (const Eigen::Vector2d& q : groups[i])
        if ((q - p.position).norm() < 1.5) {
          near.push_back(i);
          break;
        }
    if (near.empty()) {
      groups.push_back({p.position});
    } else {
      for (size_t k = near.size(); k-- > 1;) {
        groups[near[0]].insert(groups[near[0]].end(), groups[near[k]].begin(), groups[near[k]].end());
        groups.erase(groups.begin() + near[k]);
      }
      groups[near[0]].push_back(p.position);
    }
  }
  const std::vector<PersonCluster> cl = map.clusters();
  for (const PersonCluster& c : cl) {
    r.cluster_positions.push_back(c.position);
    // On an obstacle: the cluster centre within 0.15 m of an occupied cell of the true grid.
    bool bad = false;
    for (double dx = -0.15; dx <= 0.151; dx += 0.075)
      for (double dy = -0.15; dy <= 0.151; dy += 0.075) {
        int cx, cy;
        if (!tg.cellOf(c.position.x() + dx, c.position.y() + dy, &cx, &cy) || tg.at(cx, cy) != 0)
          bad = true;
      }
    r.clusters_on_obstacles += bad;
  }
  double sum = 0;
  for (const auto& gr : groups) {
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& q : gr) m += q;
    m /= static_cast<double>(gr.size());
    r.group_positions.push_back(m);
    double best = 1e9;
    for (const PersonCluster& c : cl) best = std::min(best, (c.position - m).norm());
    r.max_group_error_m = std::max(r.max_group_error_m, best);
    sum += best;
  }
  r.groups = static_cast<int>(groups.size());
  r.clusters = static_cast<int>(cl.size());
  r.mean_group_error_m = groups.empty() ? 0 : sum / groups.size();
  r.ms_per_update = r.frames ? ms / r.frames : 0;
  if (!o.grid_out.empty()) {
    const Grid pg = map.toGrid();
    cv::Mat img(pg.height, pg.width, CV_8UC1);
    for (int y = 0; y < pg.height; ++y)
      for (int x = 0; x < pg.width; ++x) {
        const signed char v = pg.at(x, y);
        img.at<uchar>(pg.height - 1 - y, x) = v < 0 ? 128 : static_cast<uchar>(255 - 2.55 * v);
      }
    cv::imwrite(o.grid_out, img);
  }
  return r;
}

}  // namespace perception
}  // namespace sigma
