#include "nav/planner.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>
#include <stdexcept>

#include "nav/ompl_planner.h"

namespace sigma {
namespace nav {

double pathLength(const std::vector<Eigen::Vector2d>& path) {
  double l = 0;
  for (size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

bool nearestTraversable(const Costmap& cm, Cell c, int radius, Cell* out) {
  if (cm.traversable(c.x, c.y)) {
    *out = c;
    return true;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const double d = dx * dx + dy * dy;
      if (d > radius * radius || d >= best || !cm.traversable(c.x + dx, c.y + dy)) continue;
      best = d;
      *out = {c.x + dx, c.y + dy};
    }
  return std::isfinite(best);
}

PlanResult Planner::plan(const Costmap& cm, const Eigen::Vector2d& start,
                         const Eigen::Vector2d& goal) {
  PlanResult r;
  Cell s, g;
  if (!cm.cellOf(start, &s.x, &s.y)) {
    r.error = "start is off the map";
    return r;
  }
  if (!cm.cellOf(goal, &g.x, &g.y)) {
    r.error = "goal is off the map";
    return r;
  }
  const uint8_t gc = cm.cost(g.x, g.y);
  if (gc == Costmap::kLethal || gc == Costmap::kUnknown) {
    r.error = std::string("goal in an obstacle (") +
              (gc == Costmap::kLethal ? "occupied" : "unknown") + " cell)";
    return r;
  }
  const double res = cm.resolution();
  Cell s2, g2;
  if (!nearestTraversable(cm, s, static_cast<int>(p_.start_snap / res), &s2)) {
    r.error = "start in an obstacle (no free cell within " + std::to_string(p_.start_snap) + " m)";
    return r;
  }
  if (!nearestTraversable(cm, g, static_cast<int>(p_.goal_snap / res), &g2)) {
    r.error = "goal in an obstacle (closer than the robot radius + clearance to one)";
    return r;
  }
  r = search(cm, s2, g2, start, goal);
  if (!r.ok) {
    if (r.error.empty()) r.error = "no path";
    return r;
  }
  if (r.path.empty()) {
    r.path.push_back(start);
    for (size_t i = 1; i + 1 < r.cells.size(); ++i)
      r.path.push_back(cm.centre(r.cells[i].x, r.cells[i].y));
    r.path.push_back(goal);
  } else {
    r.path.front() = start;
    r.path.back() = goal;
  }
  r.length = pathLength(r.path);
  return r;
}

namespace {
std::vector<Cell> backtrack(const std::vector<int>& parent, int w, int goal) {
  std::vector<Cell> cells;
  for (int i = goal; i >= 0; i = parent[i]) cells.push_back({i % w, i / w});
  std::reverse(cells.begin(), cells.end());
  return cells;
}
}  // namespace

PlanResult BfsPlanner::search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d&,
                              const Eigen::Vector2d&) {
  PlanResult r;
  const int w = cm.width(), h = cm.height();
  std::vector<int> parent(size_t(w) * h, -2);
  std::vector<int> queue;
  queue.reserve(1024);
  const int si = s.y * w + s.x, gi = g.y * w + g.x;
  parent[si] = -1;
  queue.push_back(si);
  static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (size_t head = 0; head < queue.size(); ++head) {
    const int i = queue[head];
    ++r.expanded;
    if (i == gi) break;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (!cm.traversable(nx, ny)) continue;
      const int ni = ny * w + nx;
      if (parent[ni] != -2) continue;
      parent[ni] = i;
      queue.push_back(ni);
    }
  }
  if (parent[gi] == -2) {
    r.error = "no path (bfs: the goal is not connected to the start)";
    return r;
  }
  r.cells = backtrack(parent, w, gi);
  r.cost = static_cast<double>(r.cells.size() - 1);
  r.ok = true;
  return r;
}

bool AStarPlanner::moveAllowed(const Costmap& cm, Cell a, Cell b) {
  if (!cm.traversable(b.x, b.y)) return false;
  if (a.x != b.x && a.y != b.y)
    return cm.traversable(a.x, b.y) && cm.traversable(b.x, a.y);
  return true;
}

double AStarPlanner::stepCost(const Costmap& cm, Cell to, bool diagonal, double cost_weight) {
  const double len = diagonal ? M_SQRT2 : 1.0;
  return len * (1.0 + cost_weight * cm.cost(to.x, to.y) / 252.0);
}

PlanResult AStarPlanner::search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d&,
                                const Eigen::Vector2d&) {
  PlanResult r;
  const int w = cm.width(), h = cm.height();
  const size_t n = size_t(w) * h;
  std::vector<float> gcost(n, std::numeric_limits<float>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<uint8_t> closed(n, 0);
  auto heur = [&](int x, int y) {
    const int ax = std::abs(x - g.x), ay = std::abs(y - g.y);
    return static_cast<float>(std::max(ax, ay) + (M_SQRT2 - 1.0) * std::min(ax, ay));
  };
  // Ties in f go to the node nearer the goal (smaller h): same optimal cost, far fewer
  // expansions on open floor, where many cells share one f.
  struct Entry {
    float f, h;
    int i;
    bool operator>(const Entry& o) const { return f > o.f || (f == o.f && h > o.h); }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int si = s.y * w + s.x, gi = g.y * w + g.x;
  gcost[si] = 0;
  open.push({heur(s.x, s.y), heur(s.x, s.y), si});
  static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float cw = static_cast<float>(p_.cost_weight / 252.0);
  const std::vector<uint8_t>& cost = cm.costs();
  while (!open.empty()) {
    const int i = open.top().i;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    ++r.expanded;
    if (i == gi) break;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int ni = ny * w + nx;
      if (closed[ni] || cost[ni] >= Costmap::kInscribed) continue;
      const bool diag = k >= 4;
      if (diag && (cost[y * w + nx] >= Costmap::kInscribed || cost[ny * w + x] >= Costmap::kInscribed))
        continue;
      const float step = (diag ? float(M_SQRT2) : 1.f) * (1.f + cw * cost[ni]);
      const float ng = gcost[i] + step;
      if (ng < gcost[ni]) {
        gcost[ni] = ng;
        parent[ni] = i;
        const float hn = heur(nx, ny);
        open.push({ng + hn, hn, ni});
      }
    }
  }
  if (!closed[gi]) {
    r.error = "no path (astar: the goal is not connected to the start)";
    return r;
  }
  r.cells = backtrack(parent, w, gi);
  r.cost = gcost[gi];
  r.ok = true;
  return r;
}

std::unique_ptr<Planner> makePlanner(const std::string& name, const PlannerParams& p) {
  if (name == "bfs") return std::make_unique<BfsPlanner>(p);
  if (name == "astar") return std::make_unique<AStarPlanner>(p);
  if (name == "ompl") return std::make_unique<OmplPlanner>(p);
  throw std::invalid_argument("unknown planner '" + name + "' (known: bfs, astar, ompl)");
}

}  // namespace nav
}  // namespace sigma
