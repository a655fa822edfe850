// Growing a belief set so that it reaches the reward (issue 17): the random-walk set of
// belief_set.h misses beliefs near a rare reward, so no backup ever sees it.
//   expandFarthest: PBVI-style expansion (Pineau, Gordon & Thrun 2003): for (up to
//     max_sources) points b of B and every action a, sample z ~ p(z|b,a); of the |A|
//     successors b^{a,z} keep the one farthest (L1) from B, if it is new; returns the new points.
//   appendNew: adds the points of `extra` not yet in B (same 1e-9-rounded belief = same point).
// The guided trajectories are sampleBeliefs(m, opts, &guide) with opts.epsilon < 1 and the guide
// the MDP/QMDP/FIB vectors or the current policy.
#pragma once
#include <cstdint>
#include <vector>

#include "pomdp/belief_set.h"
#include "pomdp/model.h"

namespace sigma {
namespace pomdp {

double l1Distance(const SparseBelief& a, const SparseBelief& b);

std::vector<SparseBelief> expandFarthest(const Model& m, const std::vector<SparseBelief>& B,
                                         int max_sources, uint64_t seed,
                                         double min_distance = 1e-6,
                                         double time_budget = 1e30);

// Returns how many points were added.
int appendNew(std::vector<SparseBelief>* B, const std::vector<SparseBelief>& extra,
              int max_size);

}  // namespace pomdp
}  // namespace sigma
