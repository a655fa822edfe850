#include "nav/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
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
// Copies the costs into a (w + 2) x (h + 2) grid bordered by kUnknown cells; the smallest
// cost of every column and row on the way.
void padCosts(const Costmap& cm, GridBuffer<uint8_t>* pad, std::vector<uint8_t>* colmin,
              std::vector<uint8_t>* rowmin) {
  const int w = cm.width(), h = cm.height(), W = w + 2;
  pad->resize(size_t(W) * (h + 2));
  colmin->assign(w, Costmap::kUnknown);
  rowmin->assign(h, Costmap::kUnknown);
  uint8_t* out = pad->data();
  uint8_t* cmin = colmin->data();
  const uint8_t* in = cm.costs().data();
  std::fill(out, out + W, Costmap::kUnknown);
  for (int y = 0; y < h; ++y) {
    uint8_t* row = out + size_t(y + 1) * W;
    const uint8_t* c = in + size_t(y) * w;
    row[0] = row[W - 1] = Costmap::kUnknown;
    std::copy(c, c + w, row + 1);
    uint8_t m = Costmap::kUnknown;
    for (int x = 0; x < w; ++x) {
      m = std::min(m, c[x]);
      cmin[x] = std::min(cmin[x], c[x]);
    }
    (*rowmin)[y] = m;
  }
  std::fill(out + size_t(h + 1) * W, out + size_t(h + 2) * W, Costmap::kUnknown);
}

// The band term of the A* heuristic along one axis, in padded coordinates: a path from
// coordinate v to the goal's g enters every column (row) between, v excluded and g included,
// at least once, and the step into column u costs at least 1 + m(u) for the cheapest
// traversable cell of u, m = cost_weight * cost / 252 (0 if u has none). band[v] = sum of
// m(u) over those u.
std::vector<double> bandCosts(const std::vector<uint8_t>& minima, uint32_t goal, double weight) {
  const size_t n = minima.size() + 2;
  auto m = [&](size_t u) {
    if (u == 0 || u == n - 1) return 0.0;
    const uint8_t c = minima[u - 1];
    return c < Costmap::kInscribed ? weight * c / 252.0 : 0.0;
  };
  std::vector<double> band(n, 0.0);
  for (size_t v = goal; v-- > 0;) band[v] = band[v + 1] + m(v + 1);
  for (size_t v = goal + 1; v < n; ++v) band[v] = band[v - 1] + m(v - 1);
  return band;
}

// Cells from the start to padded index `goal`, following the moves in `dir_of(i)` back.
template <class DirOf>
std::vector<Cell> backtrack(int W, size_t start, size_t goal, const long* off, DirOf dir_of) {
  std::vector<Cell> cells;
  for (size_t i = goal;; i -= off[dir_of(i)]) {
    cells.push_back({int(i % W) - 1, int(i / W) - 1});
    if (i == start) break;
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

// The A* heuristic toward padded cell (gx, gy): the octile distance (every step costs at
// least its length) plus the band terms. A path's cost is sum len (1 + e) >= octile +
// sum len e, and sum len e >= a bx + b by for the column and row bands bx, by with a, b <= 1
// and a + b <= sqrt(2) (a straight step enters a new column or a new row, a diagonal one, of
// length sqrt(2), both); (1, sqrt(2) - 1) and (sqrt(2) - 1, 1) are the best such pairs.
// Admissible and consistent (a move changes each term by at most its share of the step cost;
// Planner.AStarHeuristicIsAdmissibleAndConsistent checks both cell by cell). Large where walls
// span the map (every path pays one door's inflation cost per wall), ~0 on open floor.
struct Heuristic {
  static constexpr double kD = M_SQRT2 - 1.0;
  Heuristic(const std::vector<uint8_t>& colmin, const std::vector<uint8_t>& rowmin, uint32_t gx,
            uint32_t gy, double weight)
      : gx(gx), gy(gy), bx(bandCosts(colmin, gx, weight)), by(bandCosts(rowmin, gy, weight)) {}
  double operator()(uint32_t x, uint32_t y) const {
    const uint32_t ax = x > gx ? x - gx : gx - x, ay = y > gy ? y - gy : gy - y;
    const double ex = bx[x], ey = by[y];
    return (ax > ay ? ax + kD * ay : ay + kD * ax) + std::max(ex + kD * ey, kD * ex + ey);
  }
  uint32_t gx, gy;
  std::vector<double> bx, by;
};
}  // namespace

PlanResult BfsPlanner::search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d&,
                              const Eigen::Vector2d&) {
  // from_ holds, per padded cell, the move that reached it, kUnseen, or kBlocked (not
  // traversable, the border included): one test per neighbour.
  constexpr uint8_t kUnseen = 0xff, kBlocked = 0xfe, kStart = 4;
  PlanResult r;
  const int w = cm.width(), h = cm.height(), W = w + 2;
  from_.resize(size_t(W) * (h + 2));  // every cell written below
  uint8_t* from = from_.data();
  std::fill(from, from + W, kBlocked);
  std::fill(from + size_t(h + 1) * W, from + size_t(h + 2) * W, kBlocked);
  const uint8_t* in = cm.costs().data();
  for (int y = 0; y < h; ++y) {
    uint8_t* row = from + size_t(y + 1) * W;
    row[0] = row[W - 1] = kBlocked;
    const uint8_t* c = in + size_t(y) * w;
    for (int x = 0; x < w; ++x) row[x + 1] = c[x] < Costmap::kInscribed ? kUnseen : kBlocked;
  }
  const size_t si = size_t(s.y + 1) * W + s.x + 1, gi = size_t(g.y + 1) * W + g.x + 1;
  const long off[4] = {1, -1, W, -W};  // the order of the original (+x, -x, +y, -y)
  queue_.clear();
  from[si] = kStart;
  queue_.push_back(uint32_t(si));
  for (size_t head = 0; head < queue_.size(); ++head) {
    const size_t i = queue_[head];
    ++r.expanded;
    if (i == gi) break;
    for (int k = 0; k < 4; ++k) {
      const size_t ni = i + off[k];
      if (from[ni] != kUnseen) continue;
      from[ni] = uint8_t(k);
      queue_.push_back(uint32_t(ni));
    }
  }
  if (from[gi] == kUnseen || from[gi] == kBlocked) {
    r.error = "no path (bfs: the goal is not connected to the start)";
    return r;
  }
  r.cells = backtrack(W, si, gi, off, [from](size_t i) { return from[i]; });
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
  return stepCost(cm.cost(to.x, to.y), diagonal, cost_weight);
}

double AStarPlanner::stepCost(uint8_t cost, bool diagonal, double cost_weight) {
  const double len = diagonal ? M_SQRT2 : 1.0;
  return len * (1.0 + cost_weight * cost / 252.0);
}

std::vector<double> AStarPlanner::heuristicField(const Costmap& cm, Cell goal,
                                                 double cost_weight) {
  GridBuffer<uint8_t> pad;
  std::vector<uint8_t> colmin, rowmin;
  padCosts(cm, &pad, &colmin, &rowmin);
  const Heuristic h(colmin, rowmin, goal.x + 1, goal.y + 1, cost_weight);
  std::vector<double> field(size_t(cm.width()) * cm.height());
  for (int y = 0; y < cm.height(); ++y)
    for (int x = 0; x < cm.width(); ++x) field[size_t(y) * cm.width() + x] = h(x + 1, y + 1);
  return field;
}

// A* with a bucketed open list (see kBucketWidth): cells in padded coordinates, g in double.
PlanResult AStarPlanner::search(const Costmap& cm, Cell s, Cell g, const Eigen::Vector2d&,
                                const Eigen::Vector2d&) {
  PlanResult r;
  if (!(p_.cost_weight >= 0)) {
    r.error = "astar: cost_weight must be >= 0 (got " + std::to_string(p_.cost_weight) + ")";
    return r;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr uint8_t kClosed = 8, kDir = 7;
  const int W = cm.width() + 2;
  std::vector<uint8_t> colmin, rowmin;
  padCosts(cm, &pad_, &colmin, &rowmin);
  const size_t N = pad_.size();
  const bool fresh = g_.resize(N) | state_.resize(N);
  if (fresh || !clean_) {  // new buffers, or an earlier search threw before its reset
    std::fill(g_.data(), g_.data() + N, kInf);
    std::fill(state_.data(), state_.data() + N, uint8_t(0));
  }
  clean_ = false;
  double step[2][256];
  for (int c = 0; c < 256; ++c) {
    step[0][c] = stepCost(uint8_t(c), false, p_.cost_weight);
    step[1][c] = stepCost(uint8_t(c), true, p_.cost_weight);
  }
  // f grows along a move by at most the step cost plus the heuristic's change (<= the length
  // + sqrt(2) cost_weight); the ring (a power of two) spans that with a margin.
  size_t R = 4;
  while (R < std::ceil(M_SQRT2 * (2.0 + 2.0 * p_.cost_weight) / kBucketWidth) + 3) R *= 2;
  const size_t mask = R - 1;
  buckets_.resize(R);
  for (auto& b : buckets_) b.clear();

  const uint32_t sx = s.x + 1, sy = s.y + 1, gx = g.x + 1, gy = g.y + 1;
  const size_t si = size_t(sy) * W + sx, gi = size_t(gy) * W + gx;
  const Heuristic heur(colmin, rowmin, gx, gy, p_.cost_weight);
  const double f0 = heur(sx, sy), inv = 1.0 / kBucketWidth;
  const uint8_t* pc = pad_.data();
  double* gv = g_.data();
  uint8_t* st = state_.data();
  gv[si] = 0.0;
  buckets_[0].push_back(uint64_t(sx) | uint64_t(sy) << 32);
  size_t open = 1, cur = 0;
  uint32_t xmin = sx, xmax = sx, ymin = sy, ymax = sy;  // box of the expanded cells
  auto relax = [&](size_t ni, uint32_t nx, uint32_t ny, uint8_t dir, double ng) {
    if (!(ng < gv[ni])) return;
    gv[ni] = ng;
    st[ni] = dir;  // (re-)opened
    const double db = (ng + heur(nx, ny) - f0) * inv;
    const size_t b = db > double(cur) ? size_t(db) : cur;
    buckets_[b & mask].push_back(uint64_t(nx) | uint64_t(ny) << 32);
    ++open;
  };
  constexpr uint8_t kI = Costmap::kInscribed;
  double best = kInf;  // the goal's g
  for (; open > 0; ++cur) {
    best = gv[gi];
    if (f0 + cur * kBucketWidth >= best) break;  // every open cell has f >= best
    std::vector<uint64_t>& bucket = buckets_[cur & mask];
    while (!bucket.empty()) {
      const uint64_t e = bucket.back();
      bucket.pop_back();
      --open;
      const uint32_t x = uint32_t(e), y = uint32_t(e >> 32);
      const size_t i = size_t(y) * W + x;
      if (st[i] & kClosed) continue;
      const double gc = gv[i];
      if (best < kInf && gc + heur(x, y) >= best) continue;
      st[i] |= kClosed;
      ++r.expanded;
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
      const uint8_t* c = pc + i;
      const uint8_t ce = c[1], cw = c[-1], cn = c[W], cs = c[-W];
      if (ce < kI) relax(i + 1, x + 1, y, 0, gc + step[0][ce]);
      if (cw < kI) relax(i - 1, x - 1, y, 1, gc + step[0][cw]);
      if (cn < kI) relax(i + W, x, y + 1, 2, gc + step[0][cn]);
      if (cs < kI) relax(i - W, x, y - 1, 3, gc + step[0][cs]);
      uint8_t d;  // diagonals: both orthogonal neighbours must be traversable (no corner cutting)
      if (ce < kI && cn < kI && (d = c[W + 1]) < kI) relax(i + W + 1, x + 1, y + 1, 4, gc + step[1][d]);
      if (ce < kI && cs < kI && (d = c[1 - W]) < kI) relax(i - W + 1, x + 1, y - 1, 5, gc + step[1][d]);
      if (cw < kI && cn < kI && (d = c[W - 1]) < kI) relax(i + W - 1, x - 1, y + 1, 6, gc + step[1][d]);
      if (cw < kI && cs < kI && (d = c[-W - 1]) < kI) relax(i - W - 1, x - 1, y - 1, 7, gc + step[1][d]);
    }
  }
  for (auto& b : buckets_) b.clear();
  if (gv[gi] < kInf) {
    const long off[8] = {1, -1, W, -W, W + 1, 1 - W, W - 1, -W - 1};
    r.cells = backtrack(W, si, gi, off, [st](size_t i) { return st[i] & kDir; });
    r.cost = gv[gi];
    r.ok = true;
  } else {
    r.error = "no path (astar: the goal is not connected to the start)";
  }
  // Every cell touched lies in that box grown by one cell (inside the padded grid).
  for (size_t y = ymin - 1; y <= ymax + 1; ++y) {
    const size_t a = y * W + xmin - 1, b = y * W + xmax + 2;
    std::fill(gv + a, gv + b, kInf);
    std::fill(st + a, st + b, uint8_t(0));
  }
  clean_ = true;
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
