// Heuristic search value iteration (after Smith & Simmons, "Point-based POMDP algorithms:
// improved analysis and implementation", UAI 2005 — HSVI2), written from the paper's ideas:
//   - lower bound: alpha-vectors, started from the blind policies (alpha_a = R_a + g T_a alpha_a),
//     improved by point-based backups (pomdp/point_backup.h);
//   - upper bound: the sawtooth point set over fast-informed-bound corners (upper_bound.h);
//   - trials from b0: at belief b (depth t) take the action greedy for the upper bound and the
//     observation z maximising p(z|b,a) * (U(b^{a,z}) - L(b^{a,z}) - eps g^{-(t+1)}); the trial
//     ends once U(b) - L(b) <= eps g^{-t}; then both bounds are backed up along the trial,
//     deepest belief first;
//   - eps = max(target_gap, trial_gap_fraction * (U(b0) - L(b0))), re-chosen every trial;
//   - pruning: a new vector pointwise dominated by an old one is dropped, old vectors dominated
//     by newer ones are removed, and upper-bound points the other points already imply are
//     removed, every prune_every trials.
// The result's value_function is a lower bound policy: value_b0 <= V* <= upper_b0.
#pragma once
#include <cstdint>
#include <vector>

#include "pomdp/model.h"
#include "pomdp/value_function.h"

namespace sigma {
namespace pomdp {

struct HsviOptions {
  double time_limit = 60.0;        // seconds (wall clock, includes the bounds' initialisation)
  double target_gap = 0.0;         // stop once U(b0) - L(b0) <= target_gap (0: time/trials only)
  long long max_trials = 1000000000LL;
  double trial_gap_fraction = 0.5;  // eps of a trial, relative to the current gap at b0
  int max_depth = 1000;
  int prune_every = 20;             // trials between prunings
  int report_every = 0;             // trials per history record (0: ~1 record per 2 % of time)
  // Start the lower bound from these vectors too (e.g. a Perseus result); with
  // lower_backups = false only the upper bound is improved (trials still use the gap).
  std::vector<AlphaVector> initial_lower;
  bool lower_backups = true;
};

struct HsviStage {
  long long trials, backups;
  double seconds, value_b0, upper_b0;
  int alpha_vectors, upper_points;
};

struct HsviResult {
  ValueFunction value_function;
  double value_b0 = 0, upper_b0 = 0, seconds = 0;
  long long trials = 0, backups = 0;
  int upper_points = 0, fib_iterations = 0;
  std::vector<HsviStage> history;
};

class Hsvi {
 public:
  explicit Hsvi(const HsviOptions& opts) : opts_(opts) {}
  HsviResult operator()(const Model& m) const;

 private:
  HsviOptions opts_;
};

// The blind-policy lower bound: one vector per action, alpha_a = R_a + g T_a alpha_a, iterated
// from min R / (1 - g) (every iterate is a lower bound).
std::vector<AlphaVector> blindPolicyVectors(const Model& m, int max_iterations = 2000,
                                            double epsilon = 1e-7);

}  // namespace pomdp
}  // namespace sigma
