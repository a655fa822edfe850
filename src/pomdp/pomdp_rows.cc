#include "pomdp/pomdp_rows.h"

#include <algorithm>
#include <cmath>

namespace sigma {
namespace pomdp {

std::vector<int> wildcardRange(int idx, int n) {
  if (idx >= 0) return {idx};
  std::vector<int> r(n);
  for (int i = 0; i < n; ++i) r[i] = i;
  return r;
}

Eigen::MatrixXd expectedRewards(const RowStore& T, const RowStore& O,
                                const std::vector<RewardStmt>& rewards, int nA, int nS,
                                bool cost) {
  // For every (a, s): the reachable (s', o) pairs, their weights T*O, and their reward values.
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(nS, nA);
  std::vector<std::vector<int>> off(static_cast<size_t>(nA) * nS);  // per (a,s): offsets per s'
  std::vector<std::vector<double>> val(static_cast<size_t>(nA) * nS);
  for (int a = 0; a < nA; ++a)
    for (int s = 0; s < nS; ++s) {
      size_t r = static_cast<size_t>(a) * nS + s;
      int total = 0;
      for (auto& e : T.rows[r]) {
        off[r].push_back(total);
        total += static_cast<int>(O.rows[static_cast<size_t>(a) * nS + e.first].size());
      }
      off[r].push_back(total);
      val[r].assign(total, 0.0);
    }
  for (const RewardStmt& st : rewards)
    for (int a : wildcardRange(st.a, nA))
      for (int s : wildcardRange(st.s, nS)) {
        size_t r = static_cast<size_t>(a) * nS + s;
        const auto& trow = T.rows[r];
        size_t lo = 0, hi = trow.size();
        if (st.sp >= 0) {
          auto it = std::lower_bound(trow.begin(), trow.end(), std::make_pair(st.sp, -HUGE_VAL));
          if (it == trow.end() || it->first != st.sp) continue;
          lo = it - trow.begin();
          hi = lo + 1;
        }
        for (size_t k = lo; k < hi; ++k) {
          const auto& orow = O.rows[static_cast<size_t>(a) * nS + trow[k].first];
          double* v = val[r].data() + off[r][k];
          if (st.o < 0) {
            for (size_t j = 0; j < orow.size(); ++j) v[j] = st.value;
          } else {
            auto it = std::lower_bound(orow.begin(), orow.end(), std::make_pair(st.o, -HUGE_VAL));
            if (it != orow.end() && it->first == st.o) v[it - orow.begin()] = st.value;
          }
        }
      }
  for (int a = 0; a < nA; ++a)
    for (int s = 0; s < nS; ++s) {
      size_t r = static_cast<size_t>(a) * nS + s;
      double sum = 0;
      const auto& trow = T.rows[r];
      for (size_t k = 0; k < trow.size(); ++k) {
        const auto& orow = O.rows[static_cast<size_t>(a) * nS + trow[k].first];
        for (size_t j = 0; j < orow.size(); ++j)
          sum += trow[k].second * orow[j].second * val[r][off[r][k] + j];
      }
      R(s, a) = cost ? -sum : sum;
    }
  return R;
}

}  // namespace pomdp
}  // namespace sigma
