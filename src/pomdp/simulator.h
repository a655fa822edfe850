// Monte-Carlo evaluation of an alpha-vector policy: s0 ~ b0, at each step the policy's action
// at the tracked belief, reward R(s,a) (the expected immediate reward), s' ~ T, z ~ O, belief
// update. The discounted return over `horizon` steps is averaged over `runs` runs; the runs that
// ever obtained a positive reward are counted (a policy that never reaches a rare reward shows
// up as 0 %).
#pragma once
#include <cstdint>

#include "pomdp/model.h"
#include "pomdp/value_function.h"

namespace sigma {
namespace pomdp {

struct EvaluationResult {
  double mean_discounted_reward = 0;
  double stderr_ = 0;  // standard error of the mean
  int runs = 0;
  int positive_reward_runs = 0;  // runs in which some step's reward R(s,a) was > 0
  double positiveRewardShare() const { return runs ? double(positive_reward_runs) / runs : 0; }
};

EvaluationResult evaluatePolicy(const Model& m, const ValueFunction& policy, int runs,
                                int horizon, uint64_t seed);

}  // namespace pomdp
}  // namespace sigma
