// Issue 17: belief collection that reaches a rare reward, upper bounds, HSVI, stall reports.
// Every solve is bounded by iterations / trials / belief counts, never by wall-clock time.
#include <gtest/gtest.h>

#include <cmath>

#include "pomdp/hsvi.h"
#include "pomdp/mdp_solvers.h"
#include "pomdp/perseus_rounds.h"
#include "pomdp/pomdp_reader.h"
#include "pomdp/simulator.h"
#include "pomdp/sparse_models.h"
#include "pomdp/upper_bound.h"

using namespace sigma::pomdp;

namespace {

std::string bench(const std::string& f) {
  return std::string(SIGMA_SOURCE_DIR) + "/models/benchmarks/" + f;
}

RoundsOptions roundsOptions(Collection c, int beliefs, int iterations) {
  RoundsOptions o;
  o.collection = c;
  o.perseus.beliefs.num_beliefs = beliefs;
  o.perseus.max_iterations = iterations;
  o.perseus.time_limit = 1e9;
  o.upper_share = 0;  // no time-shared upper-bound refinement: FIB only
  return o;
}

}  // namespace

TEST(FastInformedBound, TigerMatchesTheHandValue) {
  // Tiger, state known (tiger-left): listening keeps it, opening resets to b0. With V_L the
  // FIB value of a known tiger, V_L = 10 + g (-1 + g V_L) (open the safe door, then the bound
  // of the reset belief is max_a of the mean = listening: -1 + g V_L), so
  // V_L = (10 - g) / (1 - g^2) and FIB(b0) = -1 + g V_L = 87.1795 (g = 0.95).
  Model m = readPomdpFile(bench("tiger.95.POMDP"));
  FibResult fib = fastInformedBound(m);
  const double g = 0.95, vl = (10 - g) / (1 - g * g);
  EXPECT_TRUE(fib.converged);
  EXPECT_NEAR(fib.value(m.b0), -1 + g * vl, 1e-4);
  EXPECT_NEAR(fib.Q(0, 2), vl, 1e-4);  // tiger-left, open-right
  EXPECT_LT(fib.value(m.b0), qmdp(m).value(m.b0));  // tighter than QMDP
  // HSVI closes Tiger's gap at the known optimum 19.37.
  HsviOptions o;
  o.time_limit = 1e9;
  o.max_trials = 400;
  o.target_gap = 1e-3;
  HsviResult r = Hsvi(o)(m);
  EXPECT_NEAR(r.value_b0, 19.371, 0.01);
  EXPECT_LE(r.upper_b0 - r.value_b0, 1e-3 + 1e-9);
  EXPECT_GE(r.upper_b0, r.value_b0 - 1e-9);
}

TEST(SparseReward, CorridorRandomWalkStallsNewCollectionSolves) {
  Model m = corridorPomdp(40);
  // Random-walk beliefs never get near cell 39: V(b0) stays 0 and the policy never arrives;
  // the stall is reported.
  RoundsResult random = solvePerseusRounds(m, roundsOptions(Collection::Random, 300, 60));
  EXPECT_NEAR(random.perseus.value_b0, 0.0, 1e-9);
  EXPECT_GT(random.stalled_stages, 0);
  EXPECT_TRUE(random.stalled);
  EvaluationResult er = evaluatePolicy(m, random.perseus.value_function, 300, 200, 4);
  EXPECT_EQ(er.positive_reward_runs, 0);
  // Expanding collection: bound-guided + policy-guided trajectories and farthest successors.
  RoundsOptions o = roundsOptions(Collection::Expand, 200, 120);
  o.max_beliefs = 800;
  RoundsResult expand = solvePerseusRounds(m, o);
  const double optimum = std::pow(0.95, 39 / 0.9);  // ~ 39 moves at 0.9 success
  EXPECT_GT(expand.perseus.value_b0, 0.9 * optimum);
  EXPECT_GE(expand.upper_b0, expand.perseus.value_b0 - 1e-9);
  EXPECT_FALSE(expand.stalled);
  EvaluationResult ee = evaluatePolicy(m, expand.perseus.value_function, 1000, 200, 4);
  EXPECT_GE(ee.positiveRewardShare(), 0.99);
  EXPECT_GE(ee.mean_discounted_reward, expand.perseus.value_b0 - 4 * ee.stderr_);
}

TEST(SparseReward, SeededMazeHsviReachesTheGoal) {
  MazeOptions mo;
  mo.seed = 3;
  Model m = mazePomdp(mo);
  ASSERT_EQ(m.num_states, 197);
  Model again = mazePomdp(mo);  // seeded: the same maze
  EXPECT_EQ((m.T[1] - again.T[1]).norm(), 0.0);
  RoundsResult random = solvePerseusRounds(m, roundsOptions(Collection::Random, 300, 20));
  EXPECT_NEAR(random.perseus.value_b0, 0.0, 1e-9);
  EXPECT_EQ(evaluatePolicy(m, random.perseus.value_function, 200, 300, 1).positive_reward_runs,
            0);
  HsviOptions ho;
  ho.time_limit = 1e9;
  ho.max_trials = 150;
  HsviResult h = Hsvi(ho)(m);
  EXPECT_GT(h.value_b0, 0.05);
  EXPECT_GE(h.upper_b0, h.value_b0 - 1e-9);
  EvaluationResult e = evaluatePolicy(m, h.value_function, 1000, 300, 7);
  EXPECT_GE(e.positiveRewardShare(), 0.99);
  EXPECT_GE(e.mean_discounted_reward, h.value_b0 - 4 * e.stderr_);
  EXPECT_LE(e.mean_discounted_reward, h.upper_b0 + 4 * e.stderr_);
}

TEST(Bounds, UpperIsAboveLowerOnEveryModel) {
  for (const char* f : {"tiger.95.POMDP", "4x3.95.POMDP", "4x4.95.POMDP", "cheese.95.POMDP",
                        "hallway.POMDP", "hallway2.POMDP", "milos-aaai97.POMDP",
                        "mini-hall2.pomdp", "network.POMDP", "paint.95.POMDP",
                        "shuttle.95.POMDP", "tiger-grid.POMDP", "../tag.pomdp"}) {
    SCOPED_TRACE(f);
    ReaderOptions ro;
    ro.absorb_unspecified_rows = true;
    Model m = readPomdpFile(bench(f), ro);
    HsviOptions ho;
    ho.time_limit = 1e9;
    ho.max_trials = 15;
    HsviResult h = Hsvi(ho)(m);
    const double fib = fastInformedBound(m).value(m.b0);
    EXPECT_GE(h.upper_b0, h.value_b0 - 1e-9);
    EXPECT_LE(h.upper_b0, fib + 1e-9);
    RoundsOptions o = roundsOptions(Collection::Expand, 100, 8);
    o.round_iterations = 4;
    RoundsResult p = solvePerseusRounds(m, o);
    EXPECT_GE(p.upper_b0, p.perseus.value_b0 - 1e-9);
    EXPECT_GE(fib, h.value_b0 - 1e-9);
    EXPECT_NEAR(p.gap, p.upper_b0 - p.perseus.value_b0, 1e-12);
  }
}

TEST(ActionRule, LookaheadKeepsTagAboveItsLowerBound) {
  // Perseus keeps only the vectors best on its belief set, so V is not uniformly improvable
  // (V <= HV can fail off the set) and the greedy rule pi(b) = action of the best vector may do
  // worse than V(b0): on Tag with SM selection it circles without tagging in some runs. The
  // lower bound is the value of the best vector's conditional plan; the one-step lookahead
  // (the point backup's action at the current belief) measured here keeps to it.
  ReaderOptions ro;
  ro.absorb_unspecified_rows = true;
  Model m = readPomdpFile(bench("../tag.pomdp"), ro);
  RoundsOptions o = roundsOptions(Collection::Expand, 1000, 10);
  o.perseus.selection = Selection::SM;
  RoundsResult p = solvePerseusRounds(m, o);
  const ValueFunction& v = p.perseus.value_function;
  EvaluationResult greedy = evaluatePolicy(m, v, 600, 135, 1, ActionRule::kGreedy);
  EvaluationResult look = evaluatePolicy(m, v, 600, 135, 1, ActionRule::kLookahead);
  EXPECT_GE(look.positiveRewardShare(), 0.99);
  EXPECT_GE(look.mean_discounted_reward, p.perseus.value_b0 - 2 * look.stderr_);
  EXPECT_GT(look.mean_discounted_reward, greedy.mean_discounted_reward);
  // Where the value function is exact (Tiger solved by HSVI) both rules agree in value.
  Model tiger = readPomdpFile(bench("tiger.95.POMDP"));
  HsviOptions ho;
  ho.time_limit = 1e9;
  ho.max_trials = 400;
  ho.target_gap = 1e-3;
  HsviResult h = Hsvi(ho)(tiger);
  EvaluationResult tg = evaluatePolicy(tiger, h.value_function, 2000, 100, 3);
  EvaluationResult tl = evaluatePolicy(tiger, h.value_function, 2000, 100, 3, ActionRule::kLookahead);
  EXPECT_NEAR(tl.mean_discounted_reward, tg.mean_discounted_reward, 3 * tg.stderr_);
}
