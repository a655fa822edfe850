// SPUDD value iteration over ADDs (Hoey et al. 1999) and a flat value iteration oracle.
//
//   V_0 = 0,  Q_a = R - C_a + g sum_{x'} prod_i P_a(x_i' | x, x') V_n(x'),  V_{n+1} = max_a Q_a
// The sum over x' is variable elimination: the next-state variables are summed out bottom-up,
// each right after multiplying in the CPTs that enter there (a CPT enters at the lowest
// next-state variable it tests or owns, so synchronic arcs are handled), product and sum-out
// fused (dd::Manager::sumProduct). Primed V is built once per backup; an action whose CPTs at
// a step equal an earlier action's (and whose partial sum so far is the same) reuses it.
// Finite horizon H (the file's `horizon`, or the option): exactly H backups. Infinite horizon:
// stop when the largest change d < epsilon (1 - g) / g (epsilon = the file's tolerance), then
// |V - V*| < epsilon. The policy ADD (leaves = action index, ties to the first action) is the
// greedy policy of the last backup. Optional APRICODD approximation merges the leaves of each
// V_n within `approx_tolerance`, and those of the partial sums and Q_a within
// `approx_step_tolerance`; the error this makes is bounded and reported.
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "pomdp/add.h"
#include "pomdp/model.h"
#include "pomdp/spudd_reader.h"

namespace sigma {
namespace pomdp {

struct ValueIterationOptions {
  int horizon = -1;               // < 0: the file's (0 there = infinite horizon)
  double epsilon = -1;            // < 0: the file's tolerance (1e-3 if it has none)
  int max_iterations = 100000;
  double time_limit = 0;          // seconds; 0 = none (an unfinished backup is dropped)
  double approx_tolerance = 0;    // APRICODD leaf merging of V_n (0 = exact)
  // APRICODD leaf merging of the partial sums of the regression (after each elimination step
  // whose CPTs have all been summed over their own variables, so the rest of the regression is
  // an expectation and does not enlarge the error) and of each Q_a (0 = exact).
  double approx_step_tolerance = 0;
  // Both approximations round leaves to the nearest multiple of the tolerance instead of
  // merging sorted groups (dd::Manager::approximate's grid mode).
  bool approx_grid = false;
  // Both tolerances are fractions of the range (largest - smallest leaf) of the ADD being
  // approximated, so the number of distinct values stays bounded as V grows with the horizon.
  bool approx_relative = false;
  // Node budget of the manager (0 = none): when a step needs more nodes even right after a
  // garbage collection, value iteration throws std::runtime_error naming the backup and step.
  size_t max_nodes = 0;
  // Garbage collection (also inside a backup): when the manager holds more than
  // max(gc_nodes, 2 x the nodes kept by the last collection).
  size_t gc_nodes = size_t(1) << 18;
  // Elimination order of the next-state variables: top-down (default) or bottom-up.
  bool bottom_up = false;
  // Shared first: the next-state variables whose CPT is the same in every action are
  // eliminated first (in the order above), then the others, so all actions share those steps
  // (traffic_inst: the 24 cells before the 8 light signals).
  bool shared_first = false;
  // Leaf values are rounded to multiples of this during the iteration (dd::Manager::
  // setLeafSnap), so values equal up to round-off share a leaf (traffic_dual3: 14 % fewer
  // V nodes, 40 % less time); the error it adds is <= leaf_snap / 2 per ADD operation.
  double leaf_snap = 1e-11;
  // Resume: start from V_{start_iteration} = start_value (an ADD over the current-state
  // variables in the model's manager, e.g. a checkpoint read by valueFromPolicyFile) instead
  // of V_0 = 0; iterations count on from start_iteration. Used only when start_iteration > 0.
  int start_iteration = 0;
  dd::NodeId start_value = 0;
  // Called after every backup with the solution so far and the elapsed seconds (may be empty).
  std::function<void(const struct SpuddSolution&, double)> progress;
  // Diagnostics: called inside every backup after each elimination step (action, step index,
  // step = -1 for Q_a, -2 for max_a Q_a) with the node count of the result and of the manager.
  std::function<void(int action, int step, size_t result_nodes, size_t manager_nodes)> trace;
};

struct SpuddSolution {
  dd::NodeId value = 0;   // V over current-state variables
  dd::NodeId policy = 0;  // action index over current-state variables
  int iterations = 0;
  bool converged = false;  // infinite horizon: stopping rule met; finite: all H backups done
  double bellman_error = 0;  // largest change in the last iteration
  double seconds = 0;
  size_t value_nodes = 0, policy_nodes = 0, peak_nodes = 0;
  double value_init = 0;  // sum_s init(s) V(s)
  // Approximation: max_x |V(x) - V_n(x)| <= approx_error_bound, V_n the exact n-th iterate
  // (B_n = g B_{n-1} + e_n, e_n = the largest change the merges of backup n made, propagated
  // through the regression); 0 when exact. Leaf snapping (<= leaf_snap / 2 an operation) is
  // not included.
  double approx_error_bound = 0;
};

// The variable-elimination schedule of one backup: next-state variables top-down (default) or
// bottom-up, and for each action and step the CPTs (indices into act.cpt) that enter just
// before that variable is summed out: a CPT enters at the first next-state variable in that
// order that it tests or owns. Top-down replaces the primed variables at the top of V' by the
// current-state variables their CPTs test, level by level; bottom-up (SPUDD's textbook order)
// leaves the top primed variables and the current ones the lower CPTs test both in the
// partial sums, which then branch on both (traffic_dual3: 580k-node partial sums against 60k).
struct Schedule {
  std::vector<int> order;                                  // next-state dd vars, bottom-up
  std::vector<std::vector<std::vector<size_t>>> factors;  // [action][step] -> cpt indices
  // [action][step]: every CPT entered so far has been summed over its own variable, so the
  // rest of the regression is an expectation of the partial sum (non-expansive): merging its
  // leaves there moves Q_a by at most the merge's change (times the discount).
  std::vector<std::vector<char>> closed;
};

Schedule makeSchedule(FactoredModel* m, bool bottom_up, bool shared_first = false);

// Prefix sharing between actions: start[a] = b * steps + K when action a's CPTs at steps 0..K
// are those of an earlier action b (the longest such prefix; -1: none), so a's regression
// starts from b's partial sum after step K; needed[b * steps + K] marks those partial sums.
// Monotonic wall clock [s] (the solvers' time limits and timings).
double viSeconds();
// After backup `it`: sets *converged (finite horizon: it == horizon; else the Bellman error
// below threshold); true when value iteration stops here (converged, or past the deadline).
bool backupEnds(int it, int horizon, double bellman_error, double threshold, double deadline,
                bool* converged);

struct PrefixPlan {
  std::vector<long> start;
  std::vector<char> needed;
};
PrefixPlan planSharedPrefixes(const FactoredModel& m, const Schedule& sched);

// Resolved horizon (0 = infinite) and epsilon for a model and options.
int effectiveHorizon(const FactoredModel& m, const ValueIterationOptions& o);
double effectiveEpsilon(const FactoredModel& m, const ValueIterationOptions& o);

// Solves in place (may garbage-collect m.mgr; m's node ids are updated).
SpuddSolution spuddValueIteration(FactoredModel* m, const ValueIterationOptions& opts);

// One backup: returns Q_a for every action given V (over current-state variables); returns
// an empty vector if the steady-clock time (seconds) passes `deadline` (> 0) mid-backup.
std::vector<dd::NodeId> spuddBackup(FactoredModel* m, dd::NodeId V, double deadline = 0);

struct FlatSolution {
  Eigen::VectorXd U;
  std::vector<int> policy;
  int iterations = 0;
  bool converged = false;
  double bellman_error = 0;
  double seconds = 0;
};
// The same iteration on a flat model (T, R, discount): finite horizon when horizon > 0.
FlatSolution flatValueIteration(const Model& m, int horizon, double epsilon,
                                int max_iterations = 100000, double time_limit = 0);

// sum_s init(s) f(s) for an ADD f over current-state variables.
double expectOverInit(FactoredModel* m, dd::NodeId f);

}  // namespace pomdp
}  // namespace sigma
