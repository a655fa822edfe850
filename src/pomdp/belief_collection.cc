#include "pomdp/belief_collection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <unordered_set>

namespace sigma {
namespace pomdp {

namespace {

uint64_t hashOf(const SparseBelief& b) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t x) { h = (h ^ x) * 1099511628211ull; };
  for (size_t k = 0; k < b.idx.size(); ++k) {
    mix(static_cast<uint64_t>(b.idx[k]));
    mix(static_cast<uint64_t>(std::llround(b.val[k] * 1e9)));
  }
  return h;
}

}  // namespace

double l1Distance(const SparseBelief& a, const SparseBelief& b) {
  double d = 0;
  size_t i = 0, j = 0;
  while (i < a.idx.size() || j < b.idx.size()) {
    if (j == b.idx.size() || (i < a.idx.size() && a.idx[i] < b.idx[j])) {
      d += std::abs(a.val[i++]);
    } else if (i == a.idx.size() || b.idx[j] < a.idx[i]) {
      d += std::abs(b.val[j++]);
    } else {
      d += std::abs(a.val[i++] - b.val[j++]);
    }
  }
  return d;
}

std::vector<SparseBelief> expandFarthest(const Model& m, const std::vector<SparseBelief>& B,
                                         int max_sources, uint64_t seed, double min_distance,
                                         double time_budget) {
  const auto t0 = std::chrono::steady_clock::now();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<int> order(B.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  if (max_sources > 0 && static_cast<int>(order.size()) > max_sources) order.resize(max_sources);
  std::vector<SparseBelief> added;
  std::vector<Successor> next;
  auto distanceToSet = [&](const SparseBelief& c) {
    double best = HUGE_VAL;
    for (const auto& x : B) best = std::min(best, l1Distance(c, x));
    for (const auto& x : added) best = std::min(best, l1Distance(c, x));
    return best;
  };
  for (int i : order) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > time_budget)
      break;
    const Eigen::VectorXd b = B[i].toDense(m.num_states);
    double bestD = min_distance;
    SparseBelief best;
    for (int a = 0; a < m.num_actions; ++a) {
      successors(m, b, a, &next);
      if (next.empty()) continue;
      double u = unit(rng), acc = 0;
      size_t k = 0;
      for (; k + 1 < next.size(); ++k) {
        acc += next[k].p;
        if (u < acc) break;
      }
      const double d = distanceToSet(next[k].b);
      if (d > bestD) { bestD = d; best = next[k].b; }
    }
    if (!best.idx.empty()) added.push_back(std::move(best));
  }
  return added;
}

int appendNew(std::vector<SparseBelief>* B, const std::vector<SparseBelief>& extra,
              int max_size) {
  std::unordered_set<uint64_t> seen;
  for (const auto& b : *B) seen.insert(hashOf(b));
  int n = 0;
  for (const auto& b : extra) {
    if (max_size > 0 && static_cast<int>(B->size()) >= max_size) break;
    if (seen.insert(hashOf(b)).second) { B->push_back(b); ++n; }
  }
  return n;
}

}  // namespace pomdp
}  // namespace sigma
