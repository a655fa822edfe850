// The A* of sigma_robot before the bucketed search (session 2026-12-15): std::priority_queue of
// (f, h, index), float g, ties to the smaller h, bounds checks per neighbour, buffers allocated
// per call. Kept only so that `nav_bench RUNS SEED plan` times it against the current planner
// in the same run (the machine's load varies by 2x between runs) and checks equal costs.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "nav/costmap.h"
#include "nav/planner.h"

namespace sigma {
namespace nav {

// Fills cells (start .. goal), expanded and cost = the found path's cost re-summed in double.
inline PlanResult referenceAStar(const Costmap& cm, Cell s, Cell g, double cost_weight) {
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
  const float cw = static_cast<float>(cost_weight / 252.0);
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
  if (!closed[gi]) return r;
  for (int i = gi; i >= 0; i = parent[i]) r.cells.push_back({i % w, i / w});
  std::reverse(r.cells.begin(), r.cells.end());
  for (size_t k = 1; k < r.cells.size(); ++k) {
    const Cell a = r.cells[k - 1], b = r.cells[k];
    r.cost += AStarPlanner::stepCost(cm, b, a.x != b.x && a.y != b.y, cost_weight);
  }
  r.ok = true;
  return r;
}

}  // namespace nav
}  // namespace sigma
