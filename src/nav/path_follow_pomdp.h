// The path-following / obstacle-avoidance POMDP of thesis §B.2.2, generated from documented
// noise parameters, written in Cassandra's format (models/path_follow.pomdp), solved by the
// toolkit's Perseus (src/pomdp) with the policy cached beside it, and run per camera frame.
//
// State (32): L, R, F in {T, F} (obstacle left / right / in front), OP in val1..val4 (bearing to
// the next waypoint: val1 [-20, 20] deg, val2 (20, 90], val3 [-90, -20), val4 behind; positive
// = to the left). Actions (3): rotate-left, rotate-right, forward (stop is outside the POMDP).
// Observations (256): o1, o2, o3 = occupancy bins (0-25, 25-50, 50-75, 75-100 % non-floor) of
// the left / right / centre windows of the floor mask; o4 = the measured OP bin.
// Rewards: -100 when F = T, +1 when OP = val1 (R(s), any action).
//
// Dynamics (our reading; the thesis gives no CPTs, DIGEST §11), per decision step:
//   rotate-left: with p_shift the view turns one window: F' ~ L, R' ~ F, L' ~ new; otherwise
//     every window keeps its own obstacle (~ itself). "~ X": T with p_persist if X, p_appear
//     if not; new: T with p_appear. OP: val2 -> val1 with p_turn; val1 -> val3 with
//     p_overshoot; val3 -> val4 with p_away; val4 -> val2 with p_turn / 2.
//   rotate-right: the mirror image (R comes to the front, val3 -> val1, ...).
//   forward: windows ~ themselves; OP val1 -> val2 / val3 with p_drift each, val2 / val3 ->
//     val4 with p_drift (passing the waypoint), val4 stays.
//   o1..o3 | window: occ_given_obstacle or occ_given_free; o4 | OP: OP with p_op_correct, else
//     one of the two neighbouring bins (val1 ~ val2, val3; val4 ~ val2, val3) equally.
#pragma once
#include <array>
#include <string>

#include "pomdp/model.h"
#include "pomdp/value_function.h"

namespace sigma {
namespace nav {

struct PathFollowNoise {
  double p_turn = 0.7;
  double p_overshoot = 0.15;
  double p_away = 0.3;
  double p_drift = 0.05;
  double p_shift = 0.6;
  double p_persist = 0.9;
  double p_appear = 0.05;
  double p_op_correct = 0.8;
  std::array<double, 4> occ_given_obstacle{{0.05, 0.10, 0.25, 0.60}};
  std::array<double, 4> occ_given_free{{0.70, 0.20, 0.07, 0.03}};
  double discount = 0.95;
};

enum PathAction { kRotateLeft = 0, kRotateRight = 1, kForward = 2 };
const char* pathActionName(int a);

// State index: ((L * 2 + R) * 2 + F) * 4 + op (L, R, F in {0 = F, 1 = T}; op 0..3 = val1..4).
int pathState(bool left, bool right, bool front, int op);
// Observation index: ((o1 * 4 + o2) * 4 + o3) * 4 + o4 (each bin 0..3).
int pathObservation(int o_left, int o_right, int o_centre, int o_op);
int occupancyBin(double occupied_share);  // 0..3
int bearingBin(double bearing_rad);       // 0..3 = val1..val4

// The Cassandra text of the model (throws std::invalid_argument for probabilities off [0, 1]).
std::string pathFollowPomdp(const PathFollowNoise& noise);

struct PolicyCacheOptions {
  int beliefs = 1000;
  double time_limit = 30;  // [s]
  uint64_t seed = 1;
};
// Loads `policy_path` if its key file (`policy_path`.key: a hash of the model file's text)
// matches `model_path`, else solves the model with Perseus and writes policy and key
// atomically. `*solved` tells which happened. Throws std::runtime_error naming the file.
pomdp::ValueFunction loadOrSolvePolicy(const std::string& model_path, const std::string& policy_path,
                                       const PolicyCacheOptions& opts, bool* solved = nullptr);

// Belief tracking per frame + the policy's action.
class PathFollowPomdp {
 public:
  PathFollowPomdp(pomdp::Model model, pomdp::ValueFunction policy);
  void reset();  // uniform belief, no previous action
  // One frame: the observation after the last action; returns the next action.
  int step(int observation);
  const pomdp::Belief& belief() const { return b_; }
  double pFront() const;  // marginal P(F = T)
  const pomdp::Model& model() const { return m_; }

 private:
  pomdp::Model m_;
  pomdp::ValueFunction v_;
  pomdp::Belief b_;
  int last_action_ = -1;
};

}  // namespace nav
}  // namespace sigma
