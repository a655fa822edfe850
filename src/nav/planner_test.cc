#include "nav/planner.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <random>

#include <gtest/gtest.h>

#include "nav/ompl_planner.h"

namespace sigma {
namespace nav {
namespace {

CostmapParams pointRobot() {
  CostmapParams p;
  p.robot_radius = 0.0;
  p.clearance = 0.0;
  p.inflation_radius = 0.35;
  p.cost_scaling_factor = 2.0;
  return p;
}

GridMap randomGrid(int w, int h, double density, std::mt19937& rng) {
  GridMap m(w, h, 0.1);
  std::bernoulli_distribution occ(density);
  for (auto& c : m.cells) c = occ(rng) ? 100 : 0;
  m.at(0, 0) = 0;
  m.at(w - 1, h - 1) = 0;
  return m;
}

// Exhaustive branch-and-bound over all simple paths (tiny grids only).
double bruteForce(const Costmap& cm, Cell s, Cell g, bool eight, double weight) {
  const int w = cm.width(), h = cm.height();
  std::vector<uint8_t> on(size_t(w) * h, 0);
  double best = std::numeric_limits<double>::infinity();
  std::function<void(Cell, double)> dfs = [&](Cell c, double cost) {
    if (cost >= best - 1e-9) return;
    if (c == g) {
      best = cost;
      return;
    }
    on[c.y * w + c.x] = 1;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const bool diag = dx && dy;
        if (diag && !eight) continue;
        const Cell n{c.x + dx, c.y + dy};
        if (!cm.traversable(n.x, n.y) || on[n.y * w + n.x]) continue;
        if (eight && !AStarPlanner::moveAllowed(cm, c, n)) continue;
        dfs(n, cost + (eight ? AStarPlanner::stepCost(cm, n, diag, weight) : 1.0));
      }
    on[c.y * w + c.x] = 0;
  };
  dfs(s, 0);
  return best;
}

// Bellman-Ford relaxation to convergence (exact, independent of the search order).
double bellmanFord(const Costmap& cm, Cell s, Cell g, double weight) {
  const int w = cm.width(), h = cm.height();
  std::vector<double> d(size_t(w) * h, std::numeric_limits<double>::infinity());
  d[s.y * w + s.x] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!std::isfinite(d[y * w + x])) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell a{x, y}, b{x + dx, y + dy};
            if ((!dx && !dy) || !AStarPlanner::moveAllowed(cm, a, b)) continue;
            const double nd = d[y * w + x] + AStarPlanner::stepCost(cm, b, dx && dy, weight);
            if (nd < d[b.y * w + b.x] - 1e-12) {
              d[b.y * w + b.x] = nd;
              changed = true;
            }
          }
      }
  }
  return d[g.y * w + g.x];
}

void expectConnectedValid(const Costmap& cm, const PlanResult& r, bool eight) {
  for (size_t i = 0; i < r.cells.size(); ++i) {
    EXPECT_TRUE(cm.traversable(r.cells[i].x, r.cells[i].y));
    if (i == 0) continue;
    const int dx = std::abs(r.cells[i].x - r.cells[i - 1].x), dy = std::abs(r.cells[i].y - r.cells[i - 1].y);
    EXPECT_LE(std::max(dx, dy), 1);
    if (!eight) {
      EXPECT_EQ(dx + dy, 1);
    }
  }
}

TEST(Planner, AStarAndBfsOptimalAgainstExhaustiveSearch) {
  std::mt19937 rng(7);
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Costmap cm(randomGrid(4, 4, 0.3, rng), pointRobot());
    const Eigen::Vector2d s = cm.centre(0, 0), g = cm.centre(3, 3);
    const double bf8 = bruteForce(cm, {0, 0}, {3, 3}, true, 3.0);
    const double bf4 = bruteForce(cm, {0, 0}, {3, 3}, false, 0.0);
    auto astar = makePlanner("astar")->plan(cm, s, g);
    auto bfs = makePlanner("bfs")->plan(cm, s, g);
    ASSERT_EQ(astar.ok, std::isfinite(bf8)) << trial << " " << astar.error;
    ASSERT_EQ(bfs.ok, std::isfinite(bf4)) << trial << " " << bfs.error;
    if (astar.ok) {
      ++solved;
      EXPECT_NEAR(astar.cost, bf8, 1e-4) << trial;
      expectConnectedValid(cm, astar, true);
    }
    if (bfs.ok) {
      EXPECT_DOUBLE_EQ(bfs.cost, bf4) << trial;
      expectConnectedValid(cm, bfs, false);
    }
  }
  EXPECT_GT(solved, 10);
}

TEST(Planner, AStarOptimalAgainstBellmanFordOnInflatedGrids) {
  std::mt19937 rng(11);
  CostmapParams p = pointRobot();
  p.robot_radius = 0.1;  // inscribed one cell
  p.inflation_radius = 0.6;
  for (int trial = 0; trial < 20; ++trial) {
    Costmap cm(randomGrid(24, 24, 0.06, rng), p);
    Cell s, g;
    if (!nearestTraversable(cm, {1, 1}, 3, &s) || !nearestTraversable(cm, {22, 22}, 3, &g)) continue;
    const double bf = bellmanFord(cm, s, g, 3.0);
    auto r = makePlanner("astar")->plan(cm, cm.centre(s.x, s.y), cm.centre(g.x, g.y));
    ASSERT_EQ(r.ok, std::isfinite(bf)) << trial;
    if (r.ok) {
      EXPECT_NEAR(r.cost, bf, 1e-3 * bf) << trial;
    }
  }
}

// Plain Dijkstra (binary heap, double costs, no heuristic) with the A* metric or, if !eight,
// 4-connected unit steps (the BFS metric): the cost from `root` to every cell, or with
// `reverse` the cost from every cell to `root` (the moves reversed). Infinity if unreachable.
std::vector<double> dijkstraCosts(const Costmap& cm, Cell root, bool eight, double weight, bool reverse) {
  const int w = cm.width(), h = cm.height();
  std::vector<double> d(size_t(w) * h, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  d[root.y * w + root.x] = 0;
  open.push({0.0, root.y * w + root.x});
  while (!open.empty()) {
    const auto [di, i] = open.top();
    open.pop();
    if (di > d[i]) continue;
    const Cell c{i % w, i / w};
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const bool diag = dx && dy;
        if ((!dx && !dy) || (diag && !eight)) continue;
        const Cell n{c.x + dx, c.y + dy};
        // The forward move a -> b costs stepCost(b).
        const Cell a = reverse ? n : c, b = reverse ? c : n;
        if (reverse && !cm.traversable(a.x, a.y)) continue;
        if (!AStarPlanner::moveAllowed(cm, a, b)) continue;
        const double nd = di + (eight ? AStarPlanner::stepCost(cm, b, diag, weight) : 1.0);
        if (nd < d[n.y * w + n.x]) {
          d[n.y * w + n.x] = nd;
          open.push({nd, n.y * w + n.x});
        }
      }
  }
  return d;
}

double dijkstra(const Costmap& cm, Cell s, Cell g, bool eight, double weight) {
  return dijkstraCosts(cm, s, eight, weight, false)[g.y * cm.width() + g.x];
}

// A* from s to g at `weight`, a fresh planner and (at weight 3, the default) `shared`, reused
// across maps: solved exactly when Dijkstra's `ref` is finite, at its cost; check(r) on each.
template <class F>
void forAStarPlans(const Costmap& cm, Cell s, Cell g, double weight, Planner* shared, double ref, F check) {
  PlannerParams pp;
  pp.cost_weight = weight;
  auto a = makePlanner("astar", pp);
  for (Planner* pl : {a.get(), weight == 3.0 ? shared : a.get()}) {
    const PlanResult r = pl->plan(cm, cm.centre(s.x, s.y), cm.centre(g.x, g.y));
    ASSERT_EQ(r.ok, std::isfinite(ref)) << r.error;
    if (!r.ok) continue;
    EXPECT_NEAR(r.cost, ref, 1e-9 * ref) << "weight " << weight;
    check(r);
  }
}

// Random boxes and specks on a w x h grid of 5 cm cells.
GridMap clutteredGrid(int w, int h, std::mt19937& rng) {
  GridMap m(w, h, 0.05);
  std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1), size(2, 24);
  for (int b = 0; b < w * h / 2500; ++b) {
    const int x = px(rng), y = py(rng), sx = size(rng), sy = size(rng);
    for (int yy = y; yy < std::min(h, y + sy); ++yy)
      for (int xx = x; xx < std::min(w, x + sx); ++xx) m.at(xx, yy) = 100;
  }
  for (int k = 0; k < w * h / 2000; ++k) m.at(px(rng), py(rng)) = 100;
  return m;
}

// The bucketed A* (and the padded BFS) against plain Dijkstra on random inflated 200 x 200
// costmaps, several cost weights; one planner object for every query and map size, so the
// reused buffers are exercised too (a smaller map between the large ones).
TEST(Planner, AStarAndBfsEqualDijkstraOnRandomInflatedCostmaps) {
  auto astar = makePlanner("astar");
  auto bfs = makePlanner("bfs");
  int solved = 0, unreachable = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    const int w = seed == 3 ? 120 : 200, h = seed == 3 ? 90 : 200;
    const Costmap cm(clutteredGrid(w, h, rng), CostmapParams());
    std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1);
    for (int q = 0; q < 3; ++q) {
      Cell s, g;
      do s = {px(rng), py(rng)}; while (!cm.traversable(s.x, s.y));
      do g = {px(rng), py(rng)}; while (!cm.traversable(g.x, g.y));
      for (const double weight : {0.0, 3.0, 25.0}) {
        const double ref = dijkstra(cm, s, g, true, weight);
        forAStarPlans(cm, s, g, weight, astar.get(), ref, [&](const PlanResult& r) {
          expectConnectedValid(cm, r, true);
          double sum = 0;  // the reported cost is the path's cost
          for (size_t k = 1; k < r.cells.size(); ++k) {
            const Cell c0 = r.cells[k - 1], c1 = r.cells[k];
            EXPECT_TRUE(AStarPlanner::moveAllowed(cm, c0, c1)) << k;
            sum += AStarPlanner::stepCost(cm, c1, c0.x != c1.x && c0.y != c1.y, weight);
          }
          EXPECT_NEAR(sum, r.cost, 1e-9 * ref);
          EXPECT_EQ(r.cells.front(), s);
          EXPECT_EQ(r.cells.back(), g);
        });
      }
      const double ref4 = dijkstra(cm, s, g, false, 0.0);
      const PlanResult b = bfs->plan(cm, cm.centre(s.x, s.y), cm.centre(g.x, g.y));
      ASSERT_EQ(b.ok, std::isfinite(ref4)) << seed << " " << q;
      if (b.ok) {
        ++solved;
        EXPECT_EQ(b.cost, ref4) << seed << " " << q;
        expectConnectedValid(cm, b, false);
      } else {
        ++unreachable;
      }
    }
  }
  EXPECT_GE(solved, 8);
  std::printf("[          ] %d queries solved, %d unreachable\n", solved, unreachable);
}

// Rooms whose walls span the whole grid, with one door of random width and place per wall
// segment: every column and row near a wall has only costly cells, so the heuristic's band
// terms are large here (on random clutter they are ~0).
GridMap roomLattice(int rooms, int room, std::mt19937& rng) {
  const int n = rooms * room;
  GridMap m(n, n, 0.05);
  for (int k = 1; k < rooms; ++k)
    for (int i = 0; i < n; ++i)
      for (int t = 0; t < 2; ++t) m.at(k * room + t, i) = m.at(i, k * room + t) = 100;
  std::uniform_int_distribution<int> width(16, 30);
  for (int k = 1; k < rooms; ++k)
    for (int r = 0; r < rooms; ++r)
      for (const bool vertical : {true, false}) {
        const int wd = width(rng);
        const int at = r * room + 2 + std::uniform_int_distribution<int>(0, room - 4 - wd)(rng);
        for (int i = at; i < at + wd; ++i)
          for (int t = 0; t < 2; ++t) (vertical ? m.at(k * room + t, i) : m.at(i, k * room + t)) = 0;
      }
  return m;
}

TEST(Planner, AStarEqualsDijkstraThroughWallsWithDoors) {
  auto astar = makePlanner("astar");
  int solved = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(100 + seed);
    const Costmap cm(roomLattice(4, 60, rng), CostmapParams());
    std::uniform_int_distribution<int> p(0, cm.width() - 1);
    for (int q = 0; q < 3; ++q) {
      Cell s, g;
      do s = {p(rng), p(rng)}; while (!cm.traversable(s.x, s.y));
      do g = {p(rng), p(rng)}; while (!cm.traversable(g.x, g.y));
      for (const double weight : {0.0, 3.0, 25.0, 100.0}) {
        const double ref = dijkstra(cm, s, g, true, weight);
        forAStarPlans(cm, s, g, weight, astar.get(), ref, [&](const PlanResult& r) {
          ++solved;
          expectConnectedValid(cm, r, true);
        });
      }
    }
  }
  EXPECT_GE(solved, 60);
}

// Cost of the cheapest path from every cell to g (Dijkstra on the reversed moves).
std::vector<double> costsToGoal(const Costmap& cm, Cell g, double weight) {
  return dijkstraCosts(cm, g, true, weight, true);
}

// The heuristic never exceeds the true cost to the goal and drops along a move by at most the
// move's cost, on the door lattice (where its band terms are large) and on clutter.
TEST(Planner, AStarHeuristicIsAdmissibleAndConsistent) {
  double max_band = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(200 + seed);
    const Costmap cm(seed % 2 ? roomLattice(3, 50, rng) : clutteredGrid(150, 150, rng), CostmapParams());
    const int w = cm.width(), h = cm.height();
    Cell g;
    std::uniform_int_distribution<int> p(0, w - 1);
    do g = {p(rng), p(rng)}; while (!cm.traversable(g.x, g.y));
    for (const double weight : {0.0, 3.0, 25.0}) {
      const std::vector<double> hf = AStarPlanner::heuristicField(cm, g, weight);
      const std::vector<double> d = costsToGoal(cm, g, weight);
      EXPECT_EQ(hf[g.y * w + g.x], 0.0);
      int violations = 0, checked = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          if (!cm.traversable(x, y)) continue;
          const double hn = hf[y * w + x];
          const int ax = std::abs(x - g.x), ay = std::abs(y - g.y);
          max_band = std::max(max_band, hn - (std::max(ax, ay) + (M_SQRT2 - 1) * std::min(ax, ay)));
          if (std::isfinite(d[y * w + x])) {
            ++checked;
            violations += hn > d[y * w + x] * (1 + 1e-12);
          }
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const Cell a{x, y}, b{x + dx, y + dy};
              if ((!dx && !dy) || !AStarPlanner::moveAllowed(cm, a, b)) continue;
              const double c = AStarPlanner::stepCost(cm, b, dx && dy, weight);
              violations += hn > c + hf[b.y * w + b.x] + 1e-9;
            }
        }
      EXPECT_EQ(violations, 0) << "seed " << seed << " weight " << weight;
      EXPECT_GT(checked, w * h / 4) << seed;
    }
  }
  EXPECT_GT(max_band, 20.0) << "the band terms were never exercised";
}

TEST(Planner, AStarRefusesANegativeCostWeight) {
  PlannerParams pp;
  pp.cost_weight = -1;
  Costmap cm(GridMap(10, 10, 0.1), pointRobot());
  const PlanResult r = makePlanner("astar", pp)->plan(cm, {0.15, 0.15}, {0.85, 0.85});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cost_weight must be >= 0"), std::string::npos) << r.error;
}

GridMap roomsWithDoor() {
  // 6 x 4 m, 0.1 m cells, a wall at x = 3 m with a 0.8 m door at y 2.6..3.4 m.
  GridMap m(60, 40, 0.1);
  for (int y = 0; y < 40; ++y)
    if (y < 26 || y >= 34) m.at(30, y) = 100;
  return m;
}

TEST(Planner, ReasonsForRefusedGoals) {
  CostmapParams p;
  p.robot_radius = 0.2;
  p.clearance = 0.05;
  GridMap m = roomsWithDoor();
  for (int y = 0; y < 40; ++y) m.at(30, y) = 100;  // door closed
  Costmap cm(m, p);
  for (const std::string name : {"astar", "bfs"}) {
    auto pl = makePlanner(name);
    EXPECT_NE(pl->plan(cm, {1, 1}, {5, 1}).error.find("no path"), std::string::npos) << name;
    EXPECT_NE(pl->plan(cm, {1, 1}, {9, 1}).error.find("goal is off the map"), std::string::npos);
    EXPECT_NE(pl->plan(cm, {1, 1}, {3.05, 1}).error.find("goal in an obstacle"), std::string::npos);
    EXPECT_NE(pl->plan(cm, {-1, 1}, {1, 2}).error.find("start is off the map"), std::string::npos);
    EXPECT_TRUE(pl->plan(cm, {1, 1}, {2, 3}).ok);
  }
  EXPECT_THROW(makePlanner("dijkstra"), std::invalid_argument);
}

TEST(Planner, StartNextToAWallIsSnappedOut) {
  CostmapParams p;
  p.robot_radius = 0.2;
  p.clearance = 0.05;
  Costmap cm(roomsWithDoor(), p);
  auto r = makePlanner("astar")->plan(cm, {2.85, 1.0}, {1.0, 1.0});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.path.front().x(), 2.85, 1e-9);
  EXPECT_NEAR(r.path.back().x(), 1.0, 1e-9);
}

// Samples the polyline every 1 cm: every point must be traversable.
void expectPathClear(const Costmap& cm, const std::vector<Eigen::Vector2d>& path) {
  ASSERT_GE(path.size(), 2u);
  for (size_t i = 1; i + 2 < path.size(); ++i) {  // the exact endpoints may lie in the snap zone
    const Eigen::Vector2d a = path[i], b = path[i + 1];
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.01));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (double(k) / n);
      int x, y;
      ASSERT_TRUE(cm.cellOf(q, &x, &y));
      ASSERT_TRUE(cm.traversable(x, y)) << "segment " << i << " at " << q.transpose();
    }
  }
}

TEST(Planner, OmplPathsAreValidOnTheCostmap) {
  CostmapParams p;
  p.robot_radius = 0.2;
  p.clearance = 0.05;
  Costmap cm(roomsWithDoor(), p);
  for (const std::string algo : {"rrtstar", "prmstar"}) {
    PlannerParams pp;
    pp.ompl_planner = algo;
    pp.ompl_time = 0.5;
    OmplPlanner ompl(pp);
    auto r = ompl.plan(cm, {1.0, 1.0}, {5.0, 1.0});
    ASSERT_TRUE(r.ok) << algo << ": " << r.error;
    expectPathClear(cm, r.path);
    EXPECT_EQ(r.path.front(), Eigen::Vector2d(1.0, 1.0));
    EXPECT_EQ(r.path.back(), Eigen::Vector2d(5.0, 1.0));
    // Through the door: the centre crosses x = 3 m at y >= 2.85 m, so >= 2 sqrt(4 + 1.85^2).
    EXPECT_GT(r.length, 5.44) << algo;
    auto astar = makePlanner("astar")->plan(cm, {1.0, 1.0}, {5.0, 1.0});
    EXPECT_LT(r.length, 1.25 * astar.length) << algo << " simplified path close to optimal";
  }
}

TEST(Planner, AStarPathIsShorterThanBfsStaircase) {
  CostmapParams p;
  p.robot_radius = 0.2;
  p.clearance = 0.05;
  Costmap cm(roomsWithDoor(), p);
  auto a = makePlanner("astar")->plan(cm, {0.8, 0.8}, {5.0, 3.5});
  auto b = makePlanner("bfs")->plan(cm, {0.8, 0.8}, {5.0, 3.5});
  ASSERT_TRUE(a.ok && b.ok);
  expectPathClear(cm, a.path);
  EXPECT_LT(a.length, b.length);
  EXPECT_GT(a.length, (Eigen::Vector2d(5.0, 3.5) - Eigen::Vector2d(0.8, 0.8)).norm());
}

}  // namespace
}  // namespace nav
}  // namespace sigma
