// Monte-Carlo evaluation of an alpha-vector policy: s0 ~ b0, at each step the policy's action
// at the tracked belief, reward R(s,a) (the expected immediate reward), s' ~ T, z ~ O, belief
// update. The discounted return over `horizon` steps is averaged over `runs` runs; the runs that
// ever obtained a positive reward are counted (a policy that never reaches a rare reward shows
// up as 0 %).
#pragma once
#include <cstdint>
#include <string>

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

// How the policy picks its action at the tracked belief b:
// - kGreedy: the action of the vector best at b (pi(b) of the .alpha file);
// - kLookahead: the one-step lookahead on V, argmax_a R(b,a) + g sum_z p(z|b,a) V(b^{a,z}) —
//   the action of the point backup of b against V (what Perseus and HSVI compute).
enum class ActionRule { kGreedy, kLookahead };
// "greedy" | "lookahead"; anything else throws std::invalid_argument naming the value.
ActionRule actionRule(const std::string& name);

EvaluationResult evaluatePolicy(const Model& m, const ValueFunction& policy, int runs,
                                int horizon, uint64_t seed, ActionRule rule = ActionRule::kGreedy);

}  // namespace pomdp
}  // namespace sigma
