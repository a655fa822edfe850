// Enumerates a factored (SPUDD / Symbolic Perseus) model into the toolkit's flat pomdp::Model,
// so the flat solvers (value iteration, Perseus SU/SM/HM, QMDP) run on it unchanged.
//
// State index: mixed radix over the state variables in file order, the first variable most
// significant (index = sum_i value_i * stride_i, stride_last = 1); observations likewise over
// the observation variables. State names are "v0.v1..." (value names joined by '.'),
// observation names the same over the observation values.
//   T[a](s, s') = prod_i P_a(x_i' | s, s')  (synchronic arcs allowed)
//   O[a](s', z) = prod_j P_a(o_j | s')
//   R(s, a)     = reward(s) - cost_a(s)
//   b0          = the file's init (uniform if none)
// A pure MDP gets one observation (O = 1).
#pragma once
#include <string>
#include <vector>

#include "pomdp/add.h"
#include "pomdp/model.h"
#include "pomdp/spudd_reader.h"

namespace sigma {
namespace pomdp {

struct FlattenOptions {
  double max_states = 1 << 16;          // refuse bigger state spaces
  double max_entries = 400e6;           // refuse more stored T + O entries (estimated)
  double discount_override = 0;         // > 0: replaces the file's discount
};

Model flatten(const FactoredModel& fm, const FlattenOptions& opts = FlattenOptions());

// Assignment of the current-state dd variables for flat state s (size mgr->numVars(); other
// entries -1), and back.
std::vector<int> stateAssignment(const FactoredModel& fm, long long s);
long long stateIndex(const FactoredModel& fm, const std::vector<int>& values);  // per state var
// The state values (one per state variable) of flat state s.
std::vector<int> stateValues(const FactoredModel& fm, long long s);
// Index of the joint observation given one value per observation variable.
int observationIndex(const FactoredModel& fm, const std::vector<int>& values);

// An ADD over the current-state variables with f[s] at flat state s (|f| = number of states).
dd::NodeId addFromTable(const FactoredModel& fm, const std::vector<double>& f);

}  // namespace pomdp
}  // namespace sigma
