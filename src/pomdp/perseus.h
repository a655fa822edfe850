// Perseus: randomized point-based value iteration (Spaan & Vlassis 2005) with the belief
// selection heuristics of the thesis (chapter 4, Algorithm 2 step 3):
//   SU  stochastic uniform: the next point is drawn uniformly from the not-yet-improved set B~.
//   HM  heuristic myopic: points are backed up in descending order of their score h(b),
//       skipping those that left B~ (deterministic; ties by index).
//   SM  stochastic multinomial: the next point is drawn from B~ with probability proportional
//       to h(b) + eps, renormalised over B~.
// Score (our reading of "value improvement"): h(b) = V_n(b) - V_{n-1}(b), computed when stage
// n ends; it is >= 0 because a Perseus stage never lowers V on B. Zero scores (all points in
// stage 1, points that did not improve later) get eps = sm_epsilon * max_b h(b) (or 1 if every
// score is 0, i.e. uniform), so SM never starves a point; HM puts them last.
//
// V_0 is the single vector min_{s,a} R(s,a) / (1 - g), a lower bound on the value of any
// policy (a tighter-looking max_a min_s R(s,a)/(1-g) can be a fixed point of the backup, e.g.
// Tiger's "listen forever", and stalls Perseus); every backup of a lower bound is a lower bound,
// so value(b0) of the result is a guaranteed value of the policy.
//
// Usage (after AI-Toolbox's PERSEUS: parameters in the constructor, the solve in operator()):
//   Perseus solver(opts);  PerseusResult r = solver(model);   // samples opts.beliefs itself
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "pomdp/belief_set.h"
#include "pomdp/model.h"
#include "pomdp/value_function.h"

namespace sigma {
namespace pomdp {

enum class Selection { SU, HM, SM };
// "su"/"hm"/"sm" (case-insensitive); throws std::invalid_argument otherwise.
Selection parseSelection(const std::string& name);
const char* selectionName(Selection s);

struct PerseusOptions {
  Selection selection = Selection::SU;
  BeliefSamplingOptions beliefs;  // used by operator()(model)
  int max_iterations = 1000;      // stages
  double time_limit = 60.0;       // seconds (wall clock), checked after every backup
  double epsilon = 0.0;           // stop when max_b V_{n+1}(b) - V_n(b) <= epsilon (if > 0)
  double target_value = std::numeric_limits<double>::quiet_NaN();  // stop once V(b0) >= it
  double sm_epsilon = 0.01;       // zero-score weight for SM, relative to the best score
  // HM/SM score of a point: false = its improvement in the last stage, V_n(b) - V_{n-1}(b);
  // true = its improvement so far, V_n(b) - V_0(b) (the thesis' "increased the most so far").
  bool cumulative_score = false;
  uint64_t seed = 1;              // selection randomness
  // false: Spaan & Vlassis' rule, b leaves B~ once V_{n+1}(b) >= V_n(b) (ties count as
  // improved). true: b leaves B~ only when V_{n+1}(b) > V_n(b) or after its own backup in the
  // stage; avoids stalls when many points tie (e.g. min reward 0 and rewards only at a goal).
  bool strict_improvement = true;
};

struct PerseusStage {
  int iteration;
  long long backups;  // cumulative
  double seconds;     // cumulative
  double value_b0;
  int alpha_vectors;
};

struct PerseusResult {
  ValueFunction value_function;
  long long backups = 0;
  int iterations = 0;
  double seconds = 0;
  double value_b0 = 0;
  std::vector<PerseusStage> history;
};

class Perseus {
 public:
  explicit Perseus(const PerseusOptions& opts) : opts_(opts) {}
  PerseusResult operator()(const Model& m) const;
  // init: start from these vectors instead of V_0 (they must be lower bounds, e.g. an earlier
  // Perseus or HSVI result; used when the belief set grows between collection rounds).
  PerseusResult operator()(const Model& m, const std::vector<SparseBelief>& beliefs,
                           const ValueFunction* init = nullptr) const;

 private:
  PerseusOptions opts_;
};

}  // namespace pomdp
}  // namespace sigma
