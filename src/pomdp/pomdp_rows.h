// The Cassandra reader's sparse tables (ROS-free): rows with "last definition wins"
// semantics under an entry budget, the reward statements with their wildcards, and
// R(s, a) = sum over s', o of T(s'|s,a) O(o|s',a) r(a, s, s', o) (negated for `values: cost`).
#pragma once
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace sigma {
namespace pomdp {

// Sparse rows with "last definition wins" semantics.
struct RowStore {
  int cols = 0;
  std::vector<std::vector<std::pair<int, double>>> rows;
  std::vector<int> line;  // last line that touched the row (0 = never)
  long long* budget = nullptr;

  void init(int nrows, int ncols, long long* b) {
    cols = ncols;
    rows.assign(nrows, {});
    line.assign(nrows, 0);
    budget = b;
  }
  bool set(int r, int c, double v, int ln) {
    auto& row = rows[r];
    line[r] = ln;
    auto it = std::lower_bound(row.begin(), row.end(), std::make_pair(c, -HUGE_VAL));
    if (it != row.end() && it->first == c) { it->second = v; return true; }
    if (v == 0.0) return true;
    if (--*budget < 0) return false;
    row.insert(it, {c, v});
    return true;
  }
  bool setDense(int r, const std::vector<double>& v, int ln) {
    auto& row = rows[r];
    *budget += static_cast<long long>(row.size());
    row.clear();
    line[r] = ln;
    for (int c = 0; c < cols; ++c) {
      if (v[c] == 0.0) continue;
      if (--*budget < 0) return false;
      row.push_back({c, v[c]});
    }
    return true;
  }
};

struct RewardStmt {
  int a, s, sp, o;  // -1 = wildcard
  double value;
};

// The indices a statement names: {idx}, or 0 .. n-1 for the wildcard (idx < 0).
std::vector<int> wildcardRange(int idx, int n);

// R(s, a) from the reward statements, in file order (later ones win), rows indexed a * nS + s.
Eigen::MatrixXd expectedRewards(const RowStore& T, const RowStore& O,
                                const std::vector<RewardStmt>& rewards, int nA, int nS, bool cost);

}  // namespace pomdp
}  // namespace sigma
