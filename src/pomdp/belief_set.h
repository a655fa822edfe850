// Belief points for point-based solvers, collected by simulating trajectories from b0.
// Each step takes a uniformly random action, or with probability 1 - epsilon the greedy action
// of a guide value function (e.g. QMDP) when one is given; samples s' ~ T, z ~ O; and adds
// b^{a,z} if it is new (beliefs equal to 1e-9 are the same point). Trajectories restart from
// b0 after `trajectory_length` steps. b0 is always point 0. Deterministic for a given seed.
#pragma once
#include <cstdint>
#include <vector>

#include "pomdp/model.h"
#include "pomdp/value_function.h"

namespace sigma {
namespace pomdp {

// A belief stored by its non-zero entries (sorted by state).
struct SparseBelief {
  std::vector<int> idx;
  std::vector<double> val;
  static SparseBelief fromDense(const Eigen::VectorXd& b, double tol = 0.0);
  Eigen::VectorXd toDense(int n) const;
  double dot(const Eigen::VectorXd& v) const {
    double s = 0;
    for (size_t k = 0; k < idx.size(); ++k) s += val[k] * v[idx[k]];
    return s;
  }
};

// The successors b^{a,z} of b under action a, for every z with p(z|b,a) > 0 (normalised).
struct Successor {
  int z;
  double p;  // p(z | b, a)
  SparseBelief b;
};
void successors(const Model& m, const Eigen::VectorXd& b, int a, std::vector<Successor>* out);

struct BeliefSamplingOptions {
  int num_beliefs = 1000;       // points to collect (including b0)
  int trajectory_length = 100;  // steps before restarting from b0
  double epsilon = 1.0;         // probability of a random action (1 = random exploration)
  uint64_t seed = 1;
  long long max_steps = 0;      // give up after this many steps (0 = 1000 * num_beliefs)
};

std::vector<SparseBelief> sampleBeliefs(const Model& m, const BeliefSamplingOptions& opts,
                                        const ValueFunction* guide = nullptr);

}  // namespace pomdp
}  // namespace sigma
