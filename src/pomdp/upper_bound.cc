#include "pomdp/upper_bound.h"

#include <chrono>
#include <cmath>

#include "pomdp/mdp_solvers.h"

namespace sigma {
namespace pomdp {

namespace {

// One application of the FIB operator.
Eigen::MatrixXd fibBackup(const Model& m, const Eigen::MatrixXd& Q) {
  const int nA = m.num_actions, nZ = m.num_observations;
  Eigen::MatrixXd out(m.num_states, nA), acc = Eigen::MatrixXd::Zero(nZ, nA);
  std::vector<int> touched;
  std::vector<char> mark(nZ, 0);
  for (int a = 0; a < nA; ++a)
    for (int s = 0; s < m.num_states; ++s) {
      touched.clear();
      for (SpMat::InnerIterator t(m.T[a], s); t; ++t)
        for (SpMat::InnerIterator o(m.O[a], t.col()); o; ++o) {
          const int z = static_cast<int>(o.col());
          if (!mark[z]) { mark[z] = 1; touched.push_back(z); }
          acc.row(z).noalias() += (t.value() * o.value()) * Q.row(t.col());
        }
      double future = 0;
      for (int z : touched) {
        future += acc.row(z).maxCoeff();
        acc.row(z).setZero();
        mark[z] = 0;
      }
      out(s, a) = m.R(s, a) + m.discount * future;
    }
  return out;
}

}  // namespace

FibResult fastInformedBound(const Model& m, double epsilon, int max_iterations,
                            double time_limit) {
  const auto t0 = std::chrono::steady_clock::now();
  FibResult res;
  // Start from QMDP shifted to a super-solution of the QMDP operator H: with r = max(H(Q) - Q),
  // H(Q + c) <= Q + c for c = r / (1 - g); FIB's operator is <= H, so iterates decrease.
  MdpSolution mdp = valueIteration(m, 1e-8);
  Eigen::MatrixXd Q = mdp.Q;
  const double r = (bellmanQ(m, Q.rowwise().maxCoeff()) - Q).maxCoeff();
  if (r > 0) Q.array() += r / (1 - m.discount);
  for (res.iterations = 0; res.iterations < max_iterations;) {
    Eigen::MatrixXd next = fibBackup(m, Q);
    ++res.iterations;
    // min(): numerically the operator can exceed Q by rounding; a bound may only go down.
    next = next.cwiseMin(Q);
    const double delta = (Q - next).cwiseAbs().maxCoeff();
    Q.swap(next);
    if (delta < epsilon) { res.converged = true; break; }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > time_limit)
      break;
  }
  res.Q = std::move(Q);
  return res;
}

SawtoothBound::SawtoothBound(const Model& m, const FibResult& fib)
    : m_(m), fibQ_(fib.Q), corner_(fib.Q.rowwise().maxCoeff()), bucket_(m.num_states) {}

double SawtoothBound::sawtooth(const Eigen::VectorXd& b, int skip) const {
  // phi_i(b) > 0 needs supp(b_i) within supp(b); points are bucketed by the first state of
  // their support, so only the buckets of b's support are visited.
  const double base = b.dot(corner_);
  double best = 0;
  for (int s = 0; s < b.size(); ++s) {
    if (b[s] <= 0) continue;
    for (int i : bucket_[s]) {
      if (i == skip) continue;
      const Point& p = points_[i];
      double phi = HUGE_VAL;
      for (size_t k = 0; k < p.b.idx.size() && phi > 0; ++k)
        phi = std::min(phi, b[p.b.idx[k]] / p.b.val[k]);
      if (phi > 0 && phi * p.gain < best) best = phi * p.gain;
    }
  }
  return base + best;
}

double SawtoothBound::value(const Eigen::VectorXd& b) const {
  return std::min(sawtooth(b, -1), (b.transpose() * fibQ_).maxCoeff());
}

double SawtoothBound::value(const SparseBelief& b) const {
  return value(b.toDense(m_.num_states));
}

double SawtoothBound::lookahead(const Eigen::VectorXd& b, int* action) const {
  std::vector<Successor> next;
  double best = -HUGE_VAL;
  int bestA = 0;
  for (int a = 0; a < m_.num_actions; ++a) {
    successors(m_, b, a, &next);
    double q = b.dot(m_.R.col(a));
    for (const Successor& s : next) q += m_.discount * s.p * value(s.b);
    if (q > best) { best = q; bestA = a; }
  }
  if (action) *action = bestA;
  return best;
}

void SawtoothBound::add(const SparseBelief& b, double v) {
  if (b.idx.size() == 1) {  // a corner
    if (v >= corner_[b.idx[0]]) return;
    corner_[b.idx[0]] = v;
    for (Point& p : points_) p.gain = p.v - p.b.dot(corner_);  // gains are relative to corners
    return;
  }
  const Eigen::VectorXd d = b.toDense(m_.num_states);
  if (v >= value(d) - 1e-12) return;
  bucket_[b.idx[0]].push_back(static_cast<int>(points_.size()));
  points_.push_back({b, v, v - b.dot(corner_)});
}

double SawtoothBound::update(const Eigen::VectorXd& b) {
  const double v = lookahead(b, nullptr);
  add(SparseBelief::fromDense(b, 0.0), v);
  return value(b);
}

void SawtoothBound::prune() {
  // A point whose value the others (and FIB) already give is redundant.
  std::vector<Point> kept;
  for (int i = 0; i < static_cast<int>(points_.size()); ++i) {
    const Eigen::VectorXd d = points_[i].b.toDense(m_.num_states);
    const double own = points_[i].v;
    const double others = std::min(sawtooth(d, i), (d.transpose() * fibQ_).maxCoeff());
    if (own < others - 1e-12) kept.push_back(points_[i]);
    else points_[i].gain = 0;  // no longer used by later sawtooth() calls in this loop
  }
  points_.swap(kept);
  for (auto& bk : bucket_) bk.clear();
  for (size_t i = 0; i < points_.size(); ++i)
    bucket_[points_[i].b.idx[0]].push_back(static_cast<int>(i));
}

}  // namespace pomdp
}  // namespace sigma
