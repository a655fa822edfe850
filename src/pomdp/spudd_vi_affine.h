// SPUDD value iteration over affine ADDs (pomdp/aadd.h): the same backup as
// spuddValueIteration (the same elimination schedule of the next-state variables, the cost as
// a negated reward on the current state, finite horizon H backups from V_0 = 0, or the
// stopping rule d < epsilon (1 - g) / g), with every diagram an AADD. The CPTs, reward and
// costs are read into ADDs by the reader and converted once.
//
// Policy: the greedy policy of the last backup as an AADD whose values are action indices
// (ties within 1e-9 of the values' magnitude go to the first action), built by the same running
// argmax as the ADD path -- in every backup of an infinite-horizon or time-limited run, only in
// the last backup of a finite horizon (the argmax costs more than the max on traffic_inst);
// --out converts value and policy to ADDs.
//
// Approximation (approx_tolerance > 0): after each backup V's normalised child coefficients
// are rounded to multiples of 2^-k <= approx_tolerance (with approx_relative the same, since
// AADD coefficients are already relative to each node's range), and the largest change this
// makes is computed exactly and accumulated into approx_error_bound as in the ADD path
// (B_n = g B_{n-1} + e_n).
#pragma once
#include <functional>

#include "pomdp/aadd.h"
#include "pomdp/spudd_vi.h"

namespace sigma {
namespace pomdp {

struct AffineSolution {
  aadd::Edge value, policy;  // over the current-state variables
  int iterations = 0;
  bool converged = false;
  double bellman_error = 0;
  double seconds = 0;
  size_t value_nodes = 0, policy_nodes = 0, peak_nodes = 0;
  double value_init = 0;  // sum_s init(s) V(s)
  double approx_error_bound = 0;
};

// am must have m->mgr's variables (aadd::Manager(aadd::Manager::aritiesOf(*m->mgr))).
// Uses horizon, epsilon, max_iterations, time_limit, approx_tolerance, max_nodes, gc_nodes,
// bottom_up, shared_first, leaf_snap (= the AADD's zero range), start_* and trace of opts.
AffineSolution affineValueIteration(
    FactoredModel* m, aadd::Manager* am, const ValueIterationOptions& opts,
    const std::function<void(const AffineSolution&, double)>& progress = nullptr);

// V rounded as described above; *max_change = the largest |V(x) - result(x)|.
aadd::Edge roundCoefficients(aadd::Manager* am, aadd::Edge V, double step, double* max_change);

}  // namespace pomdp
}  // namespace sigma
