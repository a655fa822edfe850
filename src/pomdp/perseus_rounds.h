// Perseus with a choice of belief collection, an upper bound and a stall check (issue 17).
//   random  the thesis' set: random-walk trajectories from b0, fixed (one Perseus run).
//   qmdp    the same, but trajectories epsilon-greedy on the fast-informed-bound (MDP-like)
//           policy, fixed.
//   expand  (default) rounds: start from half random, half bound-guided trajectories; run
//           Perseus for round_iterations stages (warm-started from the last round's vectors);
//           then grow the set with trajectories epsilon-greedy on the *current* policy and
//           PBVI-style farthest successors, until max_beliefs; the new points are backed up
//           once, last collected first (reverse_sweep), before the next round.
// upper_b0: the fast informed bound at b0, tightened at the end by upper-bound-only HSVI trials
// (sawtooth) in upper_share of the time; gap = upper_b0 - value_b0 >= 0.
// Stall check: a "stage" here is a round (random/qmdp: a block of round_iterations Perseus
// stages). If V(b0) did not improve during a stage while the gap is large (> stall_gap of
// max(|upper_b0|, |value_b0|)), the stage is recorded as stalled; the tool prints a warning.
#pragma once
#include <string>
#include <vector>

#include "pomdp/perseus.h"

namespace sigma {
namespace pomdp {

enum class Collection { Random, Qmdp, Expand };
// "random"/"qmdp"/"expand"; throws std::invalid_argument otherwise.
Collection parseCollection(const std::string& name);
const char* collectionName(Collection c);

struct RoundsOptions {
  PerseusOptions perseus;  // beliefs.num_beliefs: the initial set; limits cover everything
  Collection collection = Collection::Expand;
  double explore = 0.3;       // random-action probability of guided trajectories
  int max_beliefs = 0;        // expand: final set size cap (0: 4 x the initial size)
  int round_iterations = 10;  // Perseus stages per round / per stall-check stage
  double target_gap = 0;      // stop once upper_b0 - value_b0 <= target_gap (if > 0)
  double stall_gap = 0.05;    // relative gap above which a flat stage counts as a stall
  double upper_share = 0.1;   // share of the time limit for tightening the upper bound
  int upper_trials = 50;      // and at most this many upper-bound trials
  bool reverse_sweep = true;  // expand: back up the new points last-collected first
};

struct Round {
  int round, iterations;  // iterations: cumulative Perseus stages
  long long backups;
  double seconds, value_b0, upper_b0;
  int beliefs;
  bool stalled;
};

struct RoundsResult {
  PerseusResult perseus;  // value_function, value_b0, cumulative backups/iterations/history
  double upper_b0 = 0, gap = 0, seconds = 0;
  int beliefs = 0;
  std::vector<Round> rounds;
  int stalled_stages = 0;
  bool stalled = false;  // the last stage was a stall
};

RoundsResult solvePerseusRounds(const Model& m, const RoundsOptions& opts);

}  // namespace pomdp
}  // namespace sigma
