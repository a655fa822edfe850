#include "pomdp/mdp_solvers.h"

#include <Eigen/SparseLU>
#include <stdexcept>

namespace sigma {
namespace pomdp {

Eigen::MatrixXd bellmanQ(const Model& m, const Eigen::VectorXd& U) {
  Eigen::MatrixXd Q(m.num_states, m.num_actions);
  for (int a = 0; a < m.num_actions; ++a) Q.col(a) = m.R.col(a) + m.discount * (m.T[a] * U);
  return Q;
}

static std::vector<int> greedy(const Eigen::MatrixXd& Q) {
  std::vector<int> pi(Q.rows());
  for (int s = 0; s < Q.rows(); ++s) Q.row(s).maxCoeff(&pi[s]);
  return pi;
}

MdpSolution valueIteration(const Model& m, double epsilon, int max_iterations) {
  if (m.discount >= 1.0) throw std::invalid_argument("valueIteration: discount must be < 1");
  MdpSolution sol;
  sol.U = Eigen::VectorXd::Zero(m.num_states);
  const double threshold = m.discount > 0 ? epsilon * (1 - m.discount) / m.discount : HUGE_VAL;
  for (sol.iterations = 1; sol.iterations <= max_iterations; ++sol.iterations) {
    sol.Q = bellmanQ(m, sol.U);
    Eigen::VectorXd next = sol.Q.rowwise().maxCoeff();
    double delta = (next - sol.U).cwiseAbs().maxCoeff();
    sol.U = next;
    if (delta < threshold) { sol.converged = true; break; }
  }
  sol.iterations = std::min(sol.iterations, max_iterations);
  sol.Q = bellmanQ(m, sol.U);
  sol.policy = greedy(sol.Q);
  return sol;
}

MdpSolution policyIteration(const Model& m, int max_iterations) {
  if (m.discount >= 1.0) throw std::invalid_argument("policyIteration: discount must be < 1");
  const int n = m.num_states;
  MdpSolution sol;
  sol.policy.assign(n, 0);
  for (int s = 0; s < n; ++s) m.R.row(s).maxCoeff(&sol.policy[s]);  // myopic start
  for (sol.iterations = 1; sol.iterations <= max_iterations; ++sol.iterations) {
    // Evaluate: (I - g T_pi) U = R_pi.
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::VectorXd r(n);
    for (int s = 0; s < n; ++s) {
      int a = sol.policy[s];
      r[s] = m.R(s, a);
      trip.emplace_back(s, s, 1.0);
      for (SpMat::InnerIterator it(m.T[a], s); it; ++it)
        trip.emplace_back(s, it.col(), -m.discount * it.value());
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success) throw std::runtime_error("policyIteration: singular system");
    sol.U = lu.solve(r);
    sol.Q = bellmanQ(m, sol.U);
    // Improve, keeping the current action unless another is strictly better (no cycling).
    bool stable = true;
    for (int s = 0; s < n; ++s) {
      int best;
      double bv = sol.Q.row(s).maxCoeff(&best);
      if (bv > sol.Q(s, sol.policy[s]) + 1e-10 * (1 + std::abs(bv))) {
        sol.policy[s] = best;
        stable = false;
      }
    }
    if (stable) { sol.converged = true; break; }
  }
  sol.iterations = std::min(sol.iterations, max_iterations);
  return sol;
}

ValueFunction qmdp(const Model& m, double epsilon) {
  MdpSolution sol = valueIteration(m, epsilon);
  std::vector<AlphaVector> v;
  for (int a = 0; a < m.num_actions; ++a) v.push_back({a, sol.Q.col(a)});
  return ValueFunction(std::move(v));
}

}  // namespace pomdp
}  // namespace sigma
