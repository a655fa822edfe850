// nav_view_phantoms: what the navigator's local layer marks from simulator views at given
// poses, judged against the world's true grid. At each pose the robot stands still for
// `--frames` frames (pixel noise changes per frame, as in the simulator at 10 Hz); every
// frame goes through the navigator's chain (SGBM, floor mask, median, projection, costmap
// update with line of sight). Prints one JSON line per pose: cells marked, phantom cells
// (farther than --phantom-dist from every true obstacle), and per-view points per marked cell.
//   nav_view_phantoms --world worlds/office.yaml --map maps/office/grid.pgm --res 0.15
//       --origin -0.6,-0.45 --truth worlds/office_grid.pgm --truth-origin -0.1,-0.1
//       --pose 17.4,13.3,-114 [--pose ...] [--frames 20] [--seed 1] [--tilt 0.5]
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <Eigen/Geometry>
#include <algorithm>

#include "common/cli_args.h"
#include "nav/costmap.h"
#include "nav/floor_model.h"
#include "nav/obstacle_view.h"
#include "nav/sim_view.h"
#include "sim/sim_robot.h"

using namespace sigma;
using namespace sigma::nav;

static std::vector<double> numbers(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) v.push_back(std::stod(t));
  return v;
}

int main(int argc, char** argv) {
  std::string world_path, map_path, truth_path, floor_path;
  double res = 0.15, tilt = 0.5, phantom_dist = 0.3;
  Eigen::Vector2d origin(0, 0), truth_origin(0, 0);
  std::vector<Eigen::Vector3d> poses;
  int frames = 20, min_points = 1, left_extra = 0, lr = -1;
  std::pair<int, int> speckle(50, 2);  // --speckle WINDOW,RANGE
  Eigen::Vector3d pose_error(0, 0, 0);  // added to the pose the views are projected with
  bool empty_map = false;  // the static layer all free (every view point can be marked)
  double drive = 0;                     // [m/s] forward while viewing
  Eigen::Vector2d jitter(0, 0);         // per-frame random pose error: std [m], [rad]
  double spin = 0;                      // [deg / frame] rotation in place while viewing
  unsigned seed = 1;
  ProjectionParams proj;
  std::string pair_prefix, overlay;
  std::vector<double> pair_T;  // map -> left optical: x y z qx qy qz qw
  try {
    for (ArgCursor a(argc, argv); a.next();) {
      const std::string f = a.flag();
      if (f == "--world") world_path = a.value();
      else if (f == "--map") map_path = a.value();
      else if (f == "--truth") truth_path = a.value();
      else if (f == "--floor") floor_path = a.value();
      else if (f == "--res") res = std::stod(a.value());
      else if (f == "--origin") { auto v = numbers(a.value()); origin = {v.at(0), v.at(1)}; }
      else if (f == "--truth-origin") { auto v = numbers(a.value()); truth_origin = {v.at(0), v.at(1)}; }
      else if (f == "--pose") { auto v = numbers(a.value()); poses.emplace_back(v.at(0), v.at(1), v.at(2) * M_PI / 180); }
      else if (f == "--pose-error") { auto v = numbers(a.value()); pose_error = {v.at(0), v.at(1), v.at(2) * M_PI / 180}; }
      else if (f == "--empty-map") empty_map = true;
      else if (f == "--pair") pair_prefix = a.value();
      else if (f == "--T") pair_T = numbers(a.value());
      else if (f == "--overlay") overlay = a.value();
      else if (f == "--drive") drive = std::stod(a.value());
      else if (f == "--jitter") { auto v = numbers(a.value()); jitter = {v.at(0), v.at(1) * M_PI / 180}; }
      else if (f == "--spin") spin = std::stod(a.value());
      else if (f == "--frames") frames = std::stoi(a.value());
      else if (f == "--seed") seed = std::stoul(a.value());
      else if (f == "--tilt") tilt = std::stod(a.value());
      else if (f == "--min-points") min_points = std::stoi(a.value());
      else if (f == "--left-extra") left_extra = std::stoi(a.value());
      else if (f == "--lr") lr = std::stoi(a.value());
      else if (f == "--speckle") { auto v = numbers(a.value()); speckle = {int(v.at(0)), int(v.at(1))}; }
      else if (f == "--margin") proj.floor_disparity_margin = std::stod(a.value());
      else if (f == "--obstacle-range") proj.obstacle_range = std::stod(a.value());
      else throw std::invalid_argument("unknown flag " + f);
    }
    if (!pair_prefix.empty() && pair_T.size() != 7) throw std::invalid_argument("--pair needs --T x,y,z,qx,qy,qz,qw");
    if (world_path.empty() || map_path.empty() || truth_path.empty() || (poses.empty() && pair_prefix.empty()))
      throw std::invalid_argument("need --world, --map, --truth and at least one --pose");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nav_view_phantoms: %s\n", e.what());
    return 2;
  }
  const std::string src = SIGMA_SOURCE_DIR;
  if (floor_path.empty()) floor_path = src + "/models/floor_sim.yaml";
  const sim::World world = sim::loadWorld(world_path);
  const FloorModel floor = FloorModel::read(floor_path);
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  const Costmap truth(GridMap::fromTrinaryPgm(truth_path, res, truth_origin), CostmapParams());
  DisparityParams dp;
  dp.lr_max_diff = lr;
  dp.speckle_window = speckle.first;
  dp.speckle_range = speckle.second;
  proj.left_margin = dp.num_disparities + left_extra;
  if (!pair_prefix.empty()) {
    // One captured stereo pair (PREFIX_left.png, PREFIX_right.png) with its map -> camera pose:
    // the obstacle pixels, red where their floor point is farther than --phantom-dist from the
    // true obstacles, written to --overlay; heights and ranges of those on stdout.
    const cv::Mat l = cv::imread(pair_prefix + "_left.png", cv::IMREAD_GRAYSCALE);
    const cv::Mat r = cv::imread(pair_prefix + "_right.png", cv::IMREAD_GRAYSCALE);
    if (l.empty() || r.empty()) throw std::runtime_error("cannot read " + pair_prefix + "_{left,right}.png");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << pair_T[0], pair_T[1], pair_T[2];
    T.linear() = Eigen::Quaterniond(pair_T[6], pair_T[3], pair_T[4], pair_T[5]).normalized().toRotationMatrix();
    const Eigen::Vector3d z = T.linear().col(2);
    const double t = std::asin(std::clamp(-z.z(), -1.0, 1.0));
    cv::Mat disp, mask;
    floorView(l, r, dp, floor, t, 5, &disp, &mask);
    cv::Mat vis;
    cv::cvtColor(l, vis, cv::COLOR_GRAY2BGR);
    int far = 0, near = 0;
    const double cam_h = T.translation().z();
    std::vector<Eigen::Vector2d> obst, fr;
    std::vector<Eigen::Vector2i> px;
    projectView(disp, mask, cam, T, proj, &obst, &fr, &px);
    for (size_t i = 0; i < obst.size(); ++i) {
      const int u = px[i].x(), v = px[i].y();
      int cx, cy;
      const bool ph = !truth.cellOf(obst[i], &cx, &cy) || truth.staticObstacleDistance(cx, cy) > phantom_dist;
      (ph ? far : near)++;
      vis.at<cv::Vec3b>(v, u) = ph ? cv::Vec3b(0, 0, 255) : cv::Vec3b(0, 255, 0);
      if (ph && far % 10 == 1) {
        const float d = disp.at<float>(v, u);
        const Eigen::Vector3d P = T * cam.triangulate(u, v, d);
        std::printf("phantom px (%d, %d) d %.2f P (%.2f, %.2f, %.3f) range %.2f\n", u, v, d, P.x(), P.y(), P.z(),
                    (P.head<2>() - T.translation().head<2>()).norm());
      }
    }
    std::printf("{\"pair\": \"%s\", \"tilt_deg\": %.2f, \"cam_h\": %.3f, \"phantom_px\": %d, \"near_static_px\": %d}\n",
                pair_prefix.c_str(), t * 180 / M_PI, cam_h, far, near);
    if (!overlay.empty()) cv::imwrite(overlay, vis);
    return 0;
  }
  for (const auto& pose : poses) {
    GridMap gm = GridMap::fromTrinaryPgm(map_path, res, origin);
    if (empty_map) std::fill(gm.cells.begin(), gm.cells.end(), 0);
    Costmap cm(gm, CostmapParams());
    sim::RenderOptions ro;
    ro.seed = seed;
    sim::SimRobot robot(world, cam, pose, sim::SimRobotParams(), ro);
    robot.setTilt(tilt);
    robot.setCommand(drive, spin * M_PI / 180 / 0.1);
    std::mt19937 rng(seed);
    std::normal_distribution<double> nd(0, 1);
    std::map<size_t, std::vector<int>> per_view;  // cell -> points in each view it was hit
    double occ_sum[3] = {0, 0, 0};
    for (int k = 0; k < frames; ++k) {
      cv::Mat l, r, disp, mask;
      stepAndView(&robot, 0.1, dp, floor, &disp, &mask, &l, &r);
      std::vector<Eigen::Vector2d> obst, fr;
      WindowParams wpar;
      wpar.left_margin = dp.num_disparities;
      const WindowOccupancy wo = windowOccupancy(mask, wpar);
      occ_sum[0] += wo.left / frames;
      occ_sum[1] += wo.centre / frames;
      occ_sum[2] += wo.right / frames;
      Eigen::Isometry3d E = Eigen::Isometry3d::Identity();  // the localization's error
      E.translation() << pose_error.x() + jitter.x() * nd(rng), pose_error.y() + jitter.x() * nd(rng), 0;
      E.linear() = Eigen::AngleAxisd(pose_error.z() + jitter.y() * nd(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Isometry3d Tb = robot.worldToBase();
      const Eigen::Isometry3d T = Tb * E * Tb.inverse() * robot.worldToLeftOptical();
      projectView(disp, mask, cam, T, proj, &obst, &fr);
      std::map<size_t, int> n;
      for (const auto& q : obst) {
        int x, y;
        if (cm.cellOf(q, &x, &y)) ++n[size_t(y) * cm.width() + x];
      }
      std::vector<Eigen::Vector2d> kept;
      for (const auto& q : obst) {
        int x, y;
        if (cm.cellOf(q, &x, &y) && n[size_t(y) * cm.width() + x] >= min_points) kept.push_back(q);
      }
      for (auto& [c, m] : n) per_view[c].push_back(m);
      const Eigen::Vector2d eye = T.translation().head<2>();
      cm.updateObstacles(kept, fr, robot.time(), &eye);
      if (!overlay.empty() && k == 0) {  // the first frame's pair, for --pair
        cv::imwrite(overlay + "_left.png", l);
        cv::imwrite(overlay + "_right.png", r);
        const Eigen::Quaterniond q(T.linear());
        std::printf("pair %s --T %.6f,%.6f,%.6f,%.8f,%.8f,%.8f,%.8f\n", overlay.c_str(), T.translation().x(),
                    T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w());
      }
    }
    int phantoms = 0, real = 0;
    std::string cells;
    for (const auto& c : cm.obstacleCellCentres()) {
      int x, y, cx, cy;
      cm.cellOf(c, &x, &y);
      const bool ph = !truth.cellOf(c, &cx, &cy) || truth.staticObstacleDistance(cx, cy) > phantom_dist;
      (ph ? phantoms : real)++;
      const auto& v = per_view[size_t(y) * cm.width() + x];
      int mx = 0;
      for (int m : v) mx = std::max(mx, m);
      char buf[120];
      std::snprintf(buf, sizeof buf, "%s{\"x\": %.2f, \"y\": %.2f, \"phantom\": %s, \"views\": %zu, \"max_points\": %d}",
                    cells.empty() ? "" : ", ", c.x(), c.y(), ph ? "true" : "false", v.size(), mx);
      cells += buf;
    }
    std::printf("{\"pose\": [%.2f, %.2f, %.0f], \"frames\": %d, \"windows\": [%.2f, %.2f, %.2f], \"marked\": %d, \"phantoms\": %d, \"real\": %d, \"cells\": [%s]}\n",
                pose.x(), pose.y(), pose.z() * 180 / M_PI, frames, occ_sum[0], occ_sum[1], occ_sum[2], phantoms + real,
                phantoms, real, cells.c_str());
  }
  return 0;
}
