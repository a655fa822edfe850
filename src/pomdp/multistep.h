// Multi-step (temporally extended) actions, thesis §4.1.2 / DIGEST §5.2.
//
// From a factored model at the ΔX (whole-action) level and a maximum duration K_a (in Δχ
// steps) per action, derives the Δχ-step model
//     p_Δχ(s' | s, a, k) = (1 - β_k) [s' = s] + β_k p_ΔX(s' | s, a),   β_k = min(1, k / K_a)
// (k = the number of Δχ steps the action has run, counting the current one, so a 1-step
// action, K_a = 1, has β = 1 and reproduces the ΔX model).
//
// The thesis leaves two choices open; both are options here:
//  * Mixture::PerVariable: each CPT is mixed with its own identity,
//      P(x_i' | ..) = (1 - β) [x_i' = x_i] + β P_ΔX(x_i' | ..);
//    the product over variables lets some variables change while others stay (it is not the
//    joint mixture unless one variable changes). Stays a plain factored model.
//  * Mixture::Joint: the whole state jumps with probability β, otherwise nothing changes. It is
//    written as a factored model with one extra binary state variable `ms_fire` drawn first
//    (P(ms_fire' = yes) = β) and every CPT conditioned on it (a synchronic arc):
//      P(x_i' | .., ms_fire') = ms_fire' ? P_ΔX(x_i' | ..) : [x_i' = x_i];
//    summing ms_fire' out gives exactly (1 - β) I + β p_ΔX.
//  * StepCounter::Known (k not in the state): the model for a given k, for belief tracking by
//    an executive that knows how long the current action has run (deriveStepModel).
//  * StepCounter::InState: two state variables are added, `ms_last` (the action running, or
//    `none`) and `ms_k` (0..max K_a); taking a again continues it (k' = min(k + 1, K_a)),
//    another action restarts at k' = 1; β is that of k'. A policy over this model may pre-empt
//    or continue an action at every Δχ tick (addStepCounter).
// Observation CPTs, rewards and costs are kept per Δχ step unchanged.
#pragma once
#include <vector>

#include "pomdp/spudd_reader.h"

namespace sigma {
namespace pomdp {

enum class Mixture { PerVariable, Joint };

struct MultiStepOptions {
  std::vector<int> max_steps;  // K_a per action (>= 1), in the model's action order
  Mixture mixture = Mixture::PerVariable;
};

// β_k = min(1, k / K).
double stepBeta(int k, int K);

// The Δχ model for step k of every action (k known to the executive); the model shares the
// input's dd::Manager (new variables are appended for Mixture::Joint).
FactoredModel deriveStepModel(const FactoredModel& dx, const MultiStepOptions& opts, int k);

// The Δχ model with the step counter in the state (ms_last, ms_k appended to the variables).
FactoredModel addStepCounter(const FactoredModel& dx, const MultiStepOptions& opts);

}  // namespace pomdp
}  // namespace sigma
