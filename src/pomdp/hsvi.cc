#include "pomdp/hsvi.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "pomdp/belief_set.h"
#include "pomdp/point_backup.h"
#include "pomdp/upper_bound.h"

namespace sigma {
namespace pomdp {

std::vector<AlphaVector> blindPolicyVectors(const Model& m, int max_iterations, double epsilon) {
  std::vector<AlphaVector> out;
  const double floor = m.R.minCoeff() / (1 - m.discount);
  for (int a = 0; a < m.num_actions; ++a) {
    Eigen::VectorXd v = Eigen::VectorXd::Constant(m.num_states, floor);
    for (int it = 0; it < max_iterations; ++it) {
      Eigen::VectorXd next = m.R.col(a) + m.discount * (m.T[a] * v);
      next = next.cwiseMax(v);  // the iterates rise; max() only guards rounding
      const double delta = (next - v).cwiseAbs().maxCoeff();
      v.swap(next);
      if (delta < epsilon) break;
    }
    out.push_back({a, v});
  }
  return out;
}

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The lower bound: alpha-vectors plus their S x capacity row-major copy for fast dot products.
class LowerBound {
 public:
  LowerBound(const Model& m, std::vector<AlphaVector> init) : m_(m), At_(m.num_states, 0) {
    for (auto& a : init) add(std::move(a));
  }
  double value(const SparseBelief& b) const {
    Eigen::RowVectorXd acc = Eigen::RowVectorXd::Zero(n());
    for (size_t k = 0; k < b.idx.size(); ++k) acc.noalias() += b.val[k] * At_.row(b.idx[k]).head(n());
    return acc.maxCoeff();
  }
  // Adds alpha unless an existing vector dominates it pointwise; marks the ones it dominates.
  bool add(AlphaVector alpha) {
    for (size_t i = 0; i < V_.size(); ++i)
      if (!dead_[i] && (V_[i].values.array() >= alpha.values.array()).all()) return false;
    for (size_t i = 0; i < V_.size(); ++i)
      if (!dead_[i] && (alpha.values.array() >= V_[i].values.array()).all()) dead_[i] = 1;
    if (n() == At_.cols()) {
      RowMat grown(m_.num_states, std::max<Eigen::Index>(16, 2 * At_.cols()));
      grown.leftCols(n()) = At_.leftCols(n());
      At_.swap(grown);
    }
    At_.col(n()) = alpha.values;
    V_.push_back(std::move(alpha));
    dead_.push_back(0);
    return true;
  }
  void prune() {
    std::vector<AlphaVector> kept;
    for (size_t i = 0; i < V_.size(); ++i)
      if (!dead_[i]) kept.push_back(std::move(V_[i]));
    V_.clear();
    dead_.clear();
    At_.resize(m_.num_states, 0);
    for (auto& a : kept) {
      if (n() == At_.cols()) {
        RowMat grown(m_.num_states, std::max<Eigen::Index>(16, 2 * At_.cols()));
        grown.leftCols(n()) = At_.leftCols(n());
        At_.swap(grown);
      }
      At_.col(n()) = a.values;
      V_.push_back(std::move(a));
      dead_.push_back(0);
    }
  }
  int n() const { return static_cast<int>(V_.size()); }
  int alive() const {
    int k = 0;
    for (char d : dead_) k += !d;
    return k;
  }
  const RowMat& At() const { return At_; }
  const std::vector<AlphaVector>& V() const { return V_; }
  std::vector<AlphaVector> aliveVectors() const {
    std::vector<AlphaVector> out;
    for (size_t i = 0; i < V_.size(); ++i)
      if (!dead_[i]) out.push_back(V_[i]);
    return out;
  }

 private:
  const Model& m_;
  std::vector<AlphaVector> V_;
  std::vector<char> dead_;
  RowMat At_;
};

}  // namespace

HsviResult Hsvi::operator()(const Model& m) const {
  if (m.discount >= 1.0) throw std::invalid_argument("HSVI: discount must be < 1");
  const auto t0 = std::chrono::steady_clock::now();
  HsviResult res;
  FibResult fib = fastInformedBound(m, 1e-7, 5000, 0.25 * opts_.time_limit);
  res.fib_iterations = fib.iterations;
  SawtoothBound U(m, fib);
  std::vector<AlphaVector> init = blindPolicyVectors(m);
  for (const auto& a : opts_.initial_lower) {
    if (a.values.size() != m.num_states)
      throw std::invalid_argument("HSVI: initial lower-bound vector has the wrong size");
    init.push_back(a);
  }
  LowerBound L(m, std::move(init));
  PointBackup backup(m);
  const double g = m.discount;
  const SparseBelief sb0 = SparseBelief::fromDense(m.b0);
  std::vector<std::vector<Successor>> next(m.num_actions);
  std::vector<double> uNext;
  std::vector<Eigen::VectorXd> trail;
  double lastReport = -1;

  auto record = [&](double lb, double ub) {
    res.history.push_back({res.trials, res.backups, since(t0), lb, ub, L.alive(),
                           static_cast<int>(U.numPoints())});
  };
  double lb0 = L.value(sb0), ub0 = U.value(m.b0);
  record(lb0, ub0);
  while (res.trials < opts_.max_trials && since(t0) < opts_.time_limit) {
    const double gap0 = ub0 - lb0;
    if (gap0 <= opts_.target_gap || gap0 <= 1e-12 * (1 + std::abs(ub0))) break;
    const double eps = std::max(opts_.target_gap, opts_.trial_gap_fraction * gap0);
    // Forward: the trial.
    trail.clear();
    Eigen::VectorXd b = m.b0;
    double ub = ub0, lb = lb0, threshold = eps;
    for (int t = 0; t < opts_.max_depth && ub - lb > threshold; ++t) {
      int bestA = 0;
      double bestQ = -HUGE_VAL;
      for (int a = 0; a < m.num_actions; ++a) {
        successors(m, b, a, &next[a]);
        double q = b.dot(m.R.col(a));
        for (const Successor& s : next[a]) q += g * s.p * U.value(s.b);
        if (q > bestQ) { bestQ = q; bestA = a; }
      }
      trail.push_back(b);
      threshold /= g;
      int bestZ = -1;
      double bestScore = -HUGE_VAL, zu = 0, zl = 0;
      for (const Successor& s : next[bestA]) {
        const double su = U.value(s.b), sl = L.value(s.b);
        const double score = s.p * (su - sl - threshold);
        if (score > bestScore) { bestScore = score; bestZ = static_cast<int>(&s - &next[bestA][0]); zu = su; zl = sl; }
      }
      if (bestZ < 0) break;  // no successor (cannot happen for a valid model)
      b = next[bestA][bestZ].b.toDense(m.num_states);
      ub = zu;
      lb = zl;
    }
    // Backward: back up both bounds along the trial, deepest first.
    for (auto it = trail.rbegin(); it != trail.rend(); ++it) {
      if (opts_.lower_backups) {
        const SparseBelief sb = SparseBelief::fromDense(*it);
        AlphaVector alpha = backup(sb, L.At(), L.V());
        ++res.backups;
        if (sb.dot(alpha.values) > L.value(sb) + 1e-12) L.add(std::move(alpha));
      }
      U.update(*it);
    }
    ++res.trials;
    if (opts_.prune_every > 0 && res.trials % opts_.prune_every == 0) {
      L.prune();
      U.prune();
    }
    lb0 = L.value(sb0);
    ub0 = U.value(m.b0);
    const double now = since(t0);
    if ((opts_.report_every > 0 && res.trials % opts_.report_every == 0) ||
        (opts_.report_every <= 0 && now - lastReport >= 0.02 * opts_.time_limit)) {
      record(lb0, ub0);
      lastReport = now;
    }
  }
  L.prune();
  res.value_function = ValueFunction(L.aliveVectors());
  res.value_b0 = res.value_function.value(m.b0);
  res.upper_b0 = U.value(m.b0);
  res.upper_points = static_cast<int>(U.numPoints());
  res.seconds = since(t0);
  record(res.value_b0, res.upper_b0);
  return res;
}

}  // namespace pomdp
}  // namespace sigma
