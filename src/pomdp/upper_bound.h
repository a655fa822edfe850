// Upper bounds on the optimal POMDP value V*(b).
//   fastInformedBound: Hauskrecht's (2000) fast informed bound, the fixed point of
//     Q(s,a) = R(s,a) + g sum_z max_a' sum_s' T(s,a,s') O(a,s',z) Q(s',a'),
//     V_FIB(b) = max_a b.Q(:,a); it lies between V* and QMDP. Iterated from a QMDP vector set
//     shifted up to a super-solution, so every iterate is an upper bound (monotone decrease).
//   SawtoothBound: the point-set upper bound of HSVI (Smith & Simmons 2004/2005): corner values
//     U(e_s) and points (b_i, v_i); U(b) = b.U_c + min_i phi_i(b) (v_i - b_i.U_c), with
//     phi_i(b) = min_{s in supp b_i} b(s) / b_i(s) (the sawtooth approximation of the convex
//     hull). value() returns min(sawtooth, V_FIB): both are upper bounds.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "pomdp/belief_set.h"
#include "pomdp/model.h"

namespace sigma {
namespace pomdp {

struct FibResult {
  Eigen::MatrixXd Q;  // |S| x |A|
  int iterations = 0;
  bool converged = false;
  double value(const Eigen::VectorXd& b) const { return (b.transpose() * Q).maxCoeff(); }
};

// Stops when the largest change is below epsilon, after max_iterations or time_limit seconds.
FibResult fastInformedBound(const Model& m, double epsilon = 1e-7, int max_iterations = 5000,
                            double time_limit = 30.0);

class SawtoothBound {
 public:
  SawtoothBound(const Model& m, const FibResult& fib);

  double value(const Eigen::VectorXd& b) const;
  double value(const SparseBelief& b) const;
  // One-step lookahead of the bound at b: returns max_a Q_U(b,a) and the arg max in *action
  // (Q_U(b,a) = R(b,a) + g sum_z p(z|b,a) U(b^{a,z})).
  double lookahead(const Eigen::VectorXd& b, int* action) const;
  // Records U(b) <= v (a corner belief lowers its corner value); ignored unless it tightens.
  void add(const SparseBelief& b, double v);
  // Lookahead + add; returns the new U(b).
  double update(const Eigen::VectorXd& b);
  // Drops points no tighter than the bound of the other points at their own belief.
  void prune();
  size_t numPoints() const { return points_.size(); }
  const Eigen::VectorXd& corners() const { return corner_; }

 private:
  struct Point {
    SparseBelief b;
    double v;     // U(b_i) <= v
    double gain;  // v - b_i.U_c (<= 0), refreshed when a corner value changes
  };
  double sawtooth(const Eigen::VectorXd& b, int skip) const;
  const Model& m_;
  Eigen::MatrixXd fibQ_;
  Eigen::VectorXd corner_;
  std::vector<Point> points_;
  std::vector<std::vector<int>> bucket_;  // per state: points whose support starts there
};

}  // namespace pomdp
}  // namespace sigma
