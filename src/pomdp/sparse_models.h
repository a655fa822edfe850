// Sparse-reward test POMDPs (issue 17): models whose only reward is far from b0, where a
// random-walk belief set never sees it. Both are seeded and deterministic.
//   corridorPomdp(n): cells 0..n-1 and an absorbing `done`; actions left/right move one cell
//     with probability `success` (else stay; walls at both ends); the robot sees only "end"
//     (cells 0 and n-1) or "middle"; b0 = cell 0; reward 1 for any action in cell n-1, after
//     which the state is `done` (reward 0 forever).
//   mazePomdp(opts): a seeded random maze on a w x h grid (randomised depth-first carving plus
//     `extra_openings` loops); states = cells + `done`; actions N/E/S/W succeed with
//     probability `success` (else stay; into a wall: stay); the observation is the 4-bit wall
//     pattern around the cell, read correctly with probability `obs_accuracy` (else one random
//     bit flipped), plus a distinct "goal" observation; b0 uniform over the start corner's
//     `start_cells` nearest cells; reward 1 for any action at the goal (the cell farthest from
//     the start), then `done`.
//   writePomdp: the model in Cassandra's format (explicit T/O entries, R per state/action).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>

#include "pomdp/model.h"

namespace sigma {
namespace pomdp {

Model corridorPomdp(int n, double success = 0.9, double discount = 0.95);

struct MazeOptions {
  int width = 14, height = 14;  // 196 cells + done = 197 states
  int extra_openings = 20;
  double success = 0.9, obs_accuracy = 0.9, discount = 0.95;
  int start_cells = 4;
  uint64_t seed = 1;
};
Model mazePomdp(const MazeOptions& opts);

void writePomdp(const Model& m, std::ostream& out);
// Atomic write (temp file + rename).
void writePomdpFile(const Model& m, const std::string& path);

}  // namespace pomdp
}  // namespace sigma
