// Flat (fully observable) MDP solvers on the POMDP model type (O is ignored), and QMDP.
//   valueIteration: U'(s) = max_a [R(s,a) + g sum_s' T(s,a,s') U(s')], stops when the largest
//     change d < epsilon (1 - g) / g (then |U - U*| < epsilon), or after max_iterations.
//   policyIteration: exact policy evaluation (sparse LU on (I - g T_pi) U = R_pi) alternating
//     with greedy improvement; stops when the policy is stable.
//   qmdp: alpha_a(s) = Q*(s,a) from value iteration: an upper bound on the POMDP value.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "pomdp/model.h"
#include "pomdp/value_function.h"

namespace sigma {
namespace pomdp {

struct MdpSolution {
  Eigen::VectorXd U;        // state values
  Eigen::MatrixXd Q;        // Q(s, a)
  std::vector<int> policy;  // greedy action per state
  int iterations = 0;
  bool converged = false;
};

// Q(s,a) = R(s,a) + g sum_s' T(s,a,s') U(s').
Eigen::MatrixXd bellmanQ(const Model& m, const Eigen::VectorXd& U);

MdpSolution valueIteration(const Model& m, double epsilon = 1e-6, int max_iterations = 100000);
MdpSolution policyIteration(const Model& m, int max_iterations = 1000);
// QMDP value function (one alpha-vector per action).
ValueFunction qmdp(const Model& m, double epsilon = 1e-6);

}  // namespace pomdp
}  // namespace sigma
