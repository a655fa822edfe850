#include "sim/random_path.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <queue>
#include <random>
#include <stdexcept>

#include "common/atomic_file.h"

namespace sigma {
namespace sim {
namespace {

struct Grid {
  int w = 0, h = 0;
  double res = 0.1, x0 = 0, y0 = 0;
  std::vector<unsigned char> pass;   // robot disc fits
  std::vector<unsigned char> goal;   // clearance
  std::vector<unsigned char> near;   // clearance but < near_wall
  Eigen::Vector2d center(int i) const { return {x0 + (i % w + 0.5) * res, y0 + (i / w + 0.5) * res}; }
  int index(const Eigen::Vector2d& p) const {
    const int cx = static_cast<int>(std::floor((p.x() - x0) / res));
    const int cy = static_cast<int>(std::floor((p.y() - y0) / res));
    if (cx < 0 || cy < 0 || cx >= w || cy >= h) return -1;
    return cy * w + cx;
  }
};

Grid buildGrid(const World& world, const RandomPathParams& p) {
  Grid g;
  g.res = p.resolution;
  g.x0 = world.min_x;
  g.y0 = world.min_y;
  g.w = static_cast<int>(std::ceil((world.max_x - world.min_x) / g.res));
  g.h = static_cast<int>(std::ceil((world.max_y - world.min_y) / g.res));
  const size_t n = static_cast<size_t>(g.w) * g.h;
  g.pass.assign(n, 0);
  g.goal.assign(n, 0);
  g.near.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d c = g.center(static_cast<int>(i));
    if (world.collides(c.x(), c.y(), p.robot_radius)) continue;
    g.pass[i] = 1;
    if (world.collides(c.x(), c.y(), p.clearance)) continue;
    g.goal[i] = 1;
    g.near[i] = world.collides(c.x(), c.y(), p.near_wall) ? 1 : 0;
  }
  return g;
}

// A* over passable cells; cells closer than the clearance cost 3x (the path keeps to the
// middle of corridors and doors). Returns the cell chain from a to b (empty: unreachable).
std::vector<int> astar(const Grid& g, int a, int b) {
  const int n = g.w * g.h;
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto hdist = [&](int i) {
    return std::hypot(i % g.w - b % g.w, i / g.w - b / g.w);
  };
  cost[a] = 0;
  open.push({hdist(a), a});
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (i == b) break;
    if (f - hdist(i) > cost[i] + 1e-9) continue;
    const int x = i % g.w, y = i / g.w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= g.w || ny >= g.h) continue;
      const int j = ny * g.w + nx;
      if (!g.pass[j]) continue;
      if (k >= 4 && (!g.pass[y * g.w + nx] || !g.pass[ny * g.w + x])) continue;
      const double c = cost[i] + (k < 4 ? 1.0 : M_SQRT2) * (g.goal[j] ? 1.0 : 3.0);
      if (c < cost[j]) {
        cost[j] = c;
        parent[j] = i;
        open.push({c + hdist(j), j});
      }
    }
  }
  std::vector<int> chain;
  if (parent[b] < 0 && a != b) return chain;
  for (int i = b; i != -1; i = parent[i]) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// The straight segment a-b stays on passable cells (sampled at a quarter cell).
bool lineFree(const Grid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * g.res))));
  for (int s = 0; s <= steps; ++s) {
    const int i = g.index(a + (b - a) * (double(s) / steps));
    if (i < 0 || !g.pass[i]) return false;
  }
  return true;
}

bool segmentsCross(const Eigen::Vector2d& p, const Eigen::Vector2d& p2, const Eigen::Vector2d& q,
                   const Eigen::Vector2d& q2) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const Eigen::Vector2d r = p2 - p, s = q2 - q;
  const double d = cross(r, s);
  if (std::abs(d) < 1e-12) return false;
  const double t = cross(q - p, s) / d, u = cross(q - p, r) / d;
  return t > 0 && t < 1 && u > 0 && u < 1;
}

}  // namespace

RandomPath randomPath(const World& world, const RandomPathParams& p) {
  const Grid g = buildGrid(world, p);
  std::vector<int> goals, near;
  for (int i = 0; i < g.w * g.h; ++i)
    if (g.goal[i]) (g.near[i] ? near : goals).push_back(i);
  if (goals.empty() && near.empty())
    throw std::runtime_error(world.source + ": no free cell with " + std::to_string(p.clearance) +
                             " m clearance for a random path");
  std::mt19937_64 rng(p.seed * 0x9E3779B97F4A7C15ull + 0x5eed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto pick = [&](const std::vector<int>& v) {
    return v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng)];
  };
  RandomPath out;
  int cur = g.index(world.start.head<2>());
  if (cur < 0 || !g.goal[cur]) cur = pick(goals.empty() ? near : goals);
  out.waypoints.push_back(g.center(cur));
  out.goals.push_back(g.center(cur));
  int failures = 0;
  while (out.length < p.length) {
    const bool want_near = !near.empty() && (goals.empty() || u01(rng) < p.near_wall_share);
    const int goal = pick(want_near ? near : goals);
    if ((g.center(goal) - g.center(cur)).norm() < p.min_goal_distance) continue;
    const std::vector<int> chain = astar(g, cur, goal);
    if (chain.empty()) {  // another component (e.g. behind a box): pick again
      if (++failures > 1000)
        throw std::runtime_error(world.source + ": random path: no reachable goal from (" +
                                 std::to_string(g.center(cur).x()) + ", " +
                                 std::to_string(g.center(cur).y()) + ")");
      continue;
    }
    // Line-of-sight shortening of the chain into waypoints.
    size_t k = 0;
    while (k + 1 < chain.size()) {
      size_t far = k + 1;
      for (size_t j = chain.size() - 1; j > k + 1; --j)
        if (lineFree(g, g.center(chain[k]), g.center(chain[j]))) {
          far = j;
          break;
        }
      const Eigen::Vector2d a = out.waypoints.back(), b = g.center(chain[far]);
      for (const Wall& wall : world.walls)
        if (segmentsCross(a, b, wall.from, wall.to)) ++out.door_crossings;
      out.length += (b - a).norm();
      out.waypoints.push_back(b);
      k = far;
    }
    out.goals.push_back(g.center(goal));
    out.near_wall_goals += want_near;
    cur = goal;
  }
  return out;
}

void writePathCsv(const RandomPath& path, const std::string& header, const std::string& file) {
  AtomicFile f(file);
  std::ostream& o = f.stream();
  o << "# " << header << "\n# " << path.waypoints.size() << " waypoints, " << std::fixed
    << std::setprecision(1) << path.length << " m, " << path.goals.size() - 1 << " random goals ("
    << path.near_wall_goals << " near a wall), " << path.door_crossings << " door crossings.\n"
    << "# x,y in metres (world frame); the robot starts at the first waypoint facing the\n"
    << "# second, turns in place toward each next one, then drives to it.\n";
  o << std::setprecision(2);
  for (const auto& w : path.waypoints) o << w.x() << "," << w.y() << "\n";
  f.commit();
}

}  // namespace sim
}  // namespace sigma
