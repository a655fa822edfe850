#include "pomdp/point_backup.h"

#include <cmath>

namespace sigma {
namespace pomdp {

RowMat PointBackup::columns(const std::vector<AlphaVector>& V) {
  RowMat At(V.empty() ? 0 : V[0].values.size(), static_cast<int>(V.size()));
  for (size_t i = 0; i < V.size(); ++i) At.col(static_cast<int>(i)) = V[i].values;
  return At;
}

AlphaVector PointBackup::operator()(const SparseBelief& b, const RowMat& At,
                                  const std::vector<AlphaVector>& V) {
  const int nZ = m_.num_observations, nV = static_cast<int>(V.size());
  scores_.resize(nZ, nV);
  pz_.resize(nZ);
  int bestA = 0;
  double bestVal = -HUGE_VAL;
  std::vector<int> bestChoice(nZ, 0);
  choice_.assign(nZ, 0);
  for (int a = 0; a < m_.num_actions; ++a) {
    touched_.clear();
    for (size_t k = 0; k < b.idx.size(); ++k)
      for (SpMat::InnerIterator it(m_.T[a], b.idx[k]); it; ++it) {
        int sp = static_cast<int>(it.col());
        if (!mark_[sp]) { mark_[sp] = 1; touched_.push_back(sp); }
        y_[sp] += b.val[k] * it.value();
      }
    scores_.setZero();
    pz_.setZero();
    for (int sp : touched_) {
      for (SpMat::InnerIterator it(m_.O[a], sp); it; ++it) {
        double w = y_[sp] * it.value();
        scores_.row(it.col()).noalias() += w * At.row(sp).head(nV);
        pz_[it.col()] += w;
      }
      y_[sp] = 0;
      mark_[sp] = 0;
    }
    double val = b.dot(m_.R.col(a));
    int likeliest = 0;
    pz_.maxCoeff(&likeliest);
    int fallback = 0;
    scores_.row(likeliest).maxCoeff(&fallback);
    for (int z = 0; z < nZ; ++z) {
      if (pz_[z] > 0) {
        int i;
        val += m_.discount * scores_.row(z).maxCoeff(&i);
        choice_[z] = i;
      } else {
        choice_[z] = fallback;  // unreachable from b: any vector keeps a lower bound
      }
    }
    if (val > bestVal) {
      bestVal = val;
      bestA = a;
      bestChoice = choice_;
    }
  }
  // g_a(s) = R(s,a) + g sum_s' T(s,a,s') sum_z O(a,s',z) alpha_{i*(z)}(s').
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m_.num_states);
  for (int sp = 0; sp < m_.num_states; ++sp)
    for (SpMat::InnerIterator it(m_.O[bestA], sp); it; ++it)
      w[sp] += it.value() * V[bestChoice[it.col()]].values[sp];
  AlphaVector out;
  out.action = bestA;
  out.values = m_.R.col(bestA) + m_.discount * (m_.T[bestA] * w);
  return out;
}

}  // namespace pomdp
}  // namespace sigma
