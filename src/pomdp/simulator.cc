#include "pomdp/simulator.h"

#include "pomdp/point_backup.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace sigma {
namespace pomdp {

ActionRule actionRule(const std::string& name) {
  if (name == "greedy") return ActionRule::kGreedy;
  if (name == "lookahead") return ActionRule::kLookahead;
  throw std::invalid_argument("action rule must be 'greedy' or 'lookahead', not '" + name + "'");
}

EvaluationResult evaluatePolicy(const Model& m, const ValueFunction& policy, int runs,
                                int horizon, uint64_t seed, ActionRule rule) {
  if (runs <= 0 || horizon <= 0) throw std::invalid_argument("evaluatePolicy: runs, horizon > 0");
  if (policy.numStates() != m.num_states)
    throw std::invalid_argument("evaluatePolicy: policy has " +
                                std::to_string(policy.numStates()) + " states, model " +
                                std::to_string(m.num_states));
  std::mt19937_64 rng(seed);
  PointBackup backup(m);
  RowMat At;
  if (rule == ActionRule::kLookahead) At = PointBackup::columns(policy.alphas());
  auto act = [&](const Eigen::VectorXd& b) {
    if (rule == ActionRule::kGreedy) return policy.action(b);
    return backup(SparseBelief::fromDense(b), At, policy.alphas()).action;
  };
  double sum = 0, sum2 = 0;
  int positive = 0;
  Eigen::VectorXd b, next;
  for (int r = 0; r < runs; ++r) {
    b = m.b0;
    int s = m.sampleState(b, rng);
    double ret = 0, disc = 1;
    bool rewarded = false;
    for (int t = 0; t < horizon; ++t) {
      int a = act(b);
      ret += disc * m.R(s, a);
      rewarded |= m.R(s, a) > 0;
      disc *= m.discount;
      int sn = m.sampleNext(s, a, rng);
      int z = m.sampleObservation(a, sn, rng);
      if (m.updateBelief(b, a, z, &next) <= 0) next = m.T[a].transpose() * b;  // numerics
      b.swap(next);
      s = sn;
    }
    sum += ret;
    sum2 += ret * ret;
    positive += rewarded;
  }
  EvaluationResult res;
  res.runs = runs;
  res.positive_reward_runs = positive;
  res.mean_discounted_reward = sum / runs;
  double var = runs > 1 ? (sum2 - sum * sum / runs) / (runs - 1) : 0.0;
  res.stderr_ = std::sqrt(std::max(0.0, var) / runs);
  return res;
}

}  // namespace pomdp
}  // namespace sigma
