// Navigator benchmark, one JSON object per line:
//   costmap inflation, A* and BFS corner to corner on a 2000 x 2000 grid (5 cm cells, 100 m:
//   a 10 x 10 lattice of rooms with doors and random boxes, and `_open`: the boxes without the
//   walls; target < 100 ms for A*), OMPL RRT*
//   and PRM* time to the first solution on the same map (median of `runs`).
//   Per frame at 320 x 240 (a simulator view of the office, tilt 0.5 rad): SGBM disparity,
//   floor mask + median, POMDP windows + floor projection, one POMDP belief update + action
//   (target: floor detection + POMDP step < 15 ms; SGBM reported separately).
//   rosrun sigma_robot nav_bench [runs=5] [seed=1] [all|plan]   (plan: only the grid planners)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <time.h>
#include <string>
#include <vector>

#include "common/timing.h"
#include "nav/costmap.h"
#include "nav/floor_model.h"
#include "nav/obstacle_view.h"
#include "nav/ompl_planner.h"
#include "nav/path_follow_pomdp.h"
#include "nav/planner.h"
#include "nav_bench_reference.h"
#include "pomdp/pomdp_reader.h"
#include "sim/sim_robot.h"

#include <opencv2/core.hpp>

using namespace sigma;
using namespace sigma::nav;

static GridMap latticeOfRooms(int n, uint64_t seed, bool walls = true) {
  GridMap m(n, n, 0.05);
  const int room = n / 10;
  std::mt19937_64 rng(seed);
  for (int k = 0; k <= 10 && walls; ++k)
    for (int i = 0; i < n; ++i)
      for (int t = 0; t < 3; ++t) {
        const int c = std::min(n - 1, k * room + t);
        m.at(c, i) = 100;
        m.at(i, c) = 100;
      }
  // A 1.2 m door in the middle of every inner wall segment.
  for (int k = 1; k < 10 && walls; ++k)
    for (int r = 0; r < 10; ++r)
      for (int i = r * room + room / 2 - 12; i < r * room + room / 2 + 12; ++i)
        for (int t = 0; t < 3; ++t) {
          m.at(k * room + t, i) = 0;
          m.at(i, k * room + t) = 0;
        }
  // Boxes 0.5-1.5 m, away from the doors.
  std::uniform_int_distribution<int> pos(0, n - 1), size(10, 30);
  for (int b = 0; b < 300; ++b) {
    const int x = pos(rng), y = pos(rng), s = size(rng);
    if (std::abs((x % room) - room / 2) < 40 || std::abs((y % room) - room / 2) < 40) continue;
    for (int yy = y; yy < std::min(n, y + s); ++yy)
      for (int xx = x; xx < std::min(n, x + s); ++xx) m.at(xx, yy) = 100;
  }
  return m;
}

// CPU time of this thread [ms] (the machine is shared: wall time includes waiting for a core).
static double threadCpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 5;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const std::string only = argc > 3 ? argv[3] : "all";
  if (only != "all" && only != "plan") {
    std::fprintf(stderr, "nav_bench: unknown mode '%s' (all | plan)\n", only.c_str());
    return 2;
  }
  if (only == "all") {
    const std::string src = SIGMA_SOURCE_DIR;
    const sim::World world = sim::loadWorld(src + "/worlds/office.yaml");
    const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
    sim::SimRobot robot(world, cam, Eigen::Vector3d(8, 5, 0.3));
    robot.setTilt(0.5);
    cv::Mat l, r, disp, mask;
    robot.render(&l, &r);
    const FloorModel floor = FloorModel::read(src + "/models/floor_sim.yaml");
    PathFollowPomdp pf(pomdp::readPomdpFile(src + "/models/path_follow.pomdp"),
                       pomdp::ValueFunction::read(src + "/models/path_follow.alpha", 32, 3));
    std::vector<double> t_sgbm, t_floor, t_view, t_pomdp;
    std::vector<Eigen::Vector2d> obst, fr;
    WindowOccupancy w;
    for (int k = 0; k < std::max(5, runs * 4); ++k) {
      auto t0 = std::chrono::steady_clock::now();
      computeDisparity(l, r, DisparityParams(), &disp);
      t_sgbm.push_back(msSince(t0));
      t0 = std::chrono::steady_clock::now();
      floor.floorMask(disp, robot.tilt(), &mask);
      cleanMask(&mask, 5);
      t_floor.push_back(msSince(t0));
      t0 = std::chrono::steady_clock::now();
      w = windowOccupancy(mask, WindowParams());
      projectView(disp, mask, cam, robot.worldToLeftOptical(), ProjectionParams(), &obst, &fr);
      t_view.push_back(msSince(t0));
      t0 = std::chrono::steady_clock::now();
      pf.step(pathObservation(occupancyBin(w.left), occupancyBin(w.right), occupancyBin(w.centre), k % 4));
      t_pomdp.push_back(msSince(t0));
    }
    const double per_frame = median(t_floor) + median(t_view) + median(t_pomdp);
    std::printf("{\"bench\": \"nav_frame\", \"image\": \"320x240\", \"sgbm_ms\": %.2f, "
                "\"floor_mask_ms\": %.2f, \"windows_projection_ms\": %.2f, \"pomdp_step_ms\": %.3f, "
                "\"floor_pomdp_ms\": %.2f, \"target_ms\": 15, \"obstacle_points\": %zu, "
                "\"floor_points\": %zu, \"window_occupancy\": [%.2f, %.2f, %.2f]}\n",
                median(t_sgbm), median(t_floor), median(t_view), median(t_pomdp), per_frame,
                obst.size(), fr.size(), w.left, w.centre, w.right);
    std::fflush(stdout);
  }
  const int n = 2000;
  const GridMap map = latticeOfRooms(n, seed);
  CostmapParams cp;
  std::vector<double> t_inf;
  Costmap cm;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    cm = Costmap(map, cp);
    t_inf.push_back(msSince(t0));
  }
  std::printf("{\"bench\": \"nav_costmap_inflation\", \"cells\": %d, \"resolution\": 0.05, "
              "\"ms\": %.1f}\n", n * n, median(t_inf));
  const Eigen::Vector2d start(2.5, 2.5), goal(97.5, 97.5);
  const Costmap open_floor(latticeOfRooms(n, seed, false), cp);
  // `plan` mode also times the previous A* (bench/nav_bench_reference.h) on the same grids,
  // interleaved run by run with the current one, and compares the costs.
  for (const char* name : {"astar", "bfs", "astar_open", "bfs_open"}) {
    const std::string nm(name);
    const Costmap& cmap = nm.find("open") == std::string::npos ? cm : open_floor;
    auto pl = makePlanner(nm.substr(0, nm.find('_')));
    const bool ref = only == "plan" && nm.substr(0, 5) == "astar";
    std::vector<double> t, cpu, t_ref, cpu_ref;
    PlanResult res, res_ref;
    Cell s, g;
    cmap.cellOf(start, &s.x, &s.y);
    cmap.cellOf(goal, &g.x, &g.y);
    for (int r = 0; r < runs; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      double c0 = threadCpuMs();
      res = pl->plan(cmap, start, goal);
      t.push_back(msSince(t0));
      cpu.push_back(threadCpuMs() - c0);
      if (!ref) continue;
      t0 = std::chrono::steady_clock::now();
      c0 = threadCpuMs();
      res_ref = referenceAStar(cmap, s, g, PlannerParams().cost_weight);
      t_ref.push_back(msSince(t0));
      cpu_ref.push_back(threadCpuMs() - c0);
    }
    std::printf("{\"bench\": \"nav_plan_%s\", \"cells\": %d, \"ok\": %s, \"length_m\": %.2f, "
                "\"cost\": %.9f, \"expanded\": %ld, \"ms\": %.1f, \"cpu_ms\": %.1f, "
                "\"target_ms\": 100}\n",
                name, n * n, res.ok ? "true" : "false", res.length, res.cost, res.expanded,
                median(t), median(cpu));
    if (ref)
      std::printf("{\"bench\": \"nav_plan_%s_before\", \"cells\": %d, \"ok\": %s, "
                  "\"cells_on_path\": %zu, \"cost\": %.9f, \"cost_rel_diff\": %.2e, "
                  "\"expanded\": %ld, \"ms\": %.1f, \"cpu_ms\": %.1f, \"speedup_cpu\": %.1f}\n",
                  name, n * n, res_ref.ok ? "true" : "false", res_ref.cells.size(), res_ref.cost,
                  (res.cost - res_ref.cost) / res_ref.cost, res_ref.expanded, median(t_ref),
                  median(cpu_ref), median(cpu_ref) / median(cpu));
    std::fflush(stdout);
  }
  // OMPL: a shorter problem too (across 3 rooms), time to the first solution.
  for (const char* algo : {"rrtstar", "prmstar"}) {
    if (only != "all") break;
    for (const Eigen::Vector2d& g : {Eigen::Vector2d(27.5, 27.5), goal}) {
      PlannerParams pp;
      pp.ompl_planner = algo;
      pp.ompl_time = 10.0;
      pp.ompl_first_solution = true;
      pp.ompl_seed = seed;
      OmplPlanner ompl(pp);
      std::vector<double> t;
      int ok = 0;
      double len = 0;
      for (int r = 0; r < runs; ++r) {
        auto res = ompl.plan(cm, start, g);
        t.push_back(ompl.lastFirstSolutionSeconds() * 1e3);
        ok += res.ok;
        len = res.length;
      }
      std::printf("{\"bench\": \"nav_ompl_first_solution\", \"planner\": \"%s\", "
                  "\"distance_m\": %.1f, \"solved\": %d, \"runs\": %d, \"length_m\": %.2f, "
                  "\"ms\": %.1f}\n", algo, (g - start).norm(), ok, runs, len, median(t));
      std::fflush(stdout);
    }
  }
  return 0;
}
