// Perseus, belief tracking, belief sampling, .alpha files and simulation.
#include "pomdp/perseus.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "pomdp/mdp_solvers.h"
#include "pomdp/pomdp_reader.h"
#include "pomdp/simulator.h"

using namespace sigma::pomdp;

namespace {
std::string bench(const std::string& f) {
  return std::string(SIGMA_SOURCE_DIR) + "/models/benchmarks/" + f;
}
PerseusOptions tigerOptions(Selection sel) {
  PerseusOptions o;
  o.selection = sel;
  o.beliefs.num_beliefs = 300;
  o.max_iterations = 2000;
  o.epsilon = 1e-9;
  o.time_limit = 1e9;  // stop by convergence, not by time
  o.seed = 3;
  return o;
}
}  // namespace

TEST(Belief, TigerListenUpdate) {
  Model m = readPomdpFile(bench("tiger.95.POMDP"));
  Belief b;
  double p = m.updateBelief(m.b0, 0, 0, &b);
  EXPECT_NEAR(p, 0.5, 1e-12);
  EXPECT_NEAR(b[0], 0.85, 1e-12);
  Belief b2;
  p = m.updateBelief(b, 0, 0, &b2);
  EXPECT_NEAR(p, 0.85 * 0.85 + 0.15 * 0.15, 1e-12);
  EXPECT_NEAR(b2[0], 0.7225 / 0.745, 1e-12);
  m.updateBelief(b2, 1, 1, &b);  // opening a door resets the problem
  EXPECT_NEAR(b[0], 0.5, 1e-12);
}

TEST(BeliefSet, SeededDistinctAndStartsAtB0) {
  Model m = readPomdpFile(bench("hallway.POMDP"));
  BeliefSamplingOptions o;
  o.num_beliefs = 200;
  o.seed = 7;
  auto a = sampleBeliefs(m, o), b = sampleBeliefs(m, o);
  ASSERT_EQ(a.size(), 200u);
  EXPECT_NEAR((a[0].toDense(m.num_states) - m.b0).norm(), 0.0, 1e-12);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].idx, b[i].idx);
  o.seed = 8;
  auto c = sampleBeliefs(m, o);
  bool differs = false;
  for (size_t i = 1; i < c.size(); ++i) differs |= c[i].idx != a[i].idx || c[i].val != a[i].val;
  EXPECT_TRUE(differs);
  // epsilon-greedy on QMDP also works and gives valid beliefs.
  ValueFunction q = qmdp(m);
  o.epsilon = 0.2;
  auto g = sampleBeliefs(m, o, &q);
  ASSERT_EQ(g.size(), 200u);
  for (const auto& sb : g) {
    double s = 0;
    for (double v : sb.val) s += v;
    EXPECT_NEAR(s, 1.0, 1e-9);
  }
}

TEST(Perseus, TigerReachesTheOptimalValueWithEveryHeuristic) {
  Model m = readPomdpFile(bench("tiger.95.POMDP"));
  for (Selection sel : {Selection::SU, Selection::HM, Selection::SM}) {
    SCOPED_TRACE(selectionName(sel));
    PerseusResult r = Perseus(tigerOptions(sel))(m);
    EXPECT_NEAR(r.value_b0, 19.37, 0.05);  // SARSOP: 19.3711 / 19.3721
    EXPECT_NEAR(r.value_function.value(m.b0), r.value_b0, 1e-12);
    EXPECT_GE(r.backups, r.iterations);
    EXPECT_EQ(r.value_function.action(m.b0), 0);  // listen first
    EvaluationResult e = evaluatePolicy(m, r.value_function, 20000, 200, 11);
    EXPECT_NEAR(e.mean_discounted_reward, r.value_b0, 4 * e.stderr_ + 0.05)
        << "simulated " << e.mean_discounted_reward << " +- " << e.stderr_;
    // V increases monotonically over the stages (each stage improves every point of B).
    for (size_t i = 1; i < r.history.size(); ++i)
      EXPECT_GE(r.history[i].value_b0, r.history[i - 1].value_b0 - 1e-9);
  }
}

TEST(Perseus, ValueIsALowerBoundOnHallway) {
  Model m = readPomdpFile(bench("hallway.POMDP"));
  PerseusOptions o;
  o.selection = Selection::SM;
  o.beliefs.num_beliefs = 500;
  o.max_iterations = 40;
  o.time_limit = 1e9;
  PerseusResult r = Perseus(o)(m);
  EXPECT_EQ(r.iterations, 40);
  EXPECT_GT(r.value_b0, 0.3);  // far above the initial 0/(1-g) = 0
  EXPECT_LT(r.value_b0, qmdp(m).value(m.b0));
  EvaluationResult e = evaluatePolicy(m, r.value_function, 3000, 150, 5);
  EXPECT_GE(e.mean_discounted_reward, r.value_b0 - 3 * e.stderr_);
}

TEST(Perseus, HeuristicMyopicIsDeterministic) {
  Model m = readPomdpFile(bench("tiger-grid.POMDP"));
  PerseusOptions o;
  o.selection = Selection::HM;
  o.beliefs.num_beliefs = 300;
  o.max_iterations = 15;
  o.time_limit = 1e9;
  o.seed = 1;
  PerseusResult a = Perseus(o)(m);
  o.seed = 99;  // HM uses no randomness in selection (beliefs keep their own seed)
  PerseusResult b = Perseus(o)(m);
  EXPECT_EQ(a.backups, b.backups);
  EXPECT_DOUBLE_EQ(a.value_b0, b.value_b0);
  // The cumulative score (V_n - V_0: the value so far) orders the points differently from the
  // last stage's gain, so HM's deterministic order and its backup count change; still a bound.
  o.cumulative_score = true;
  PerseusResult c = Perseus(o)(m);
  EXPECT_NE(c.backups, a.backups);
  EXPECT_NEAR(c.value_b0, a.value_b0, 0.05 * std::abs(a.value_b0));
  EXPECT_LT(c.value_b0, qmdp(m).value(m.b0));
}

TEST(Perseus, TigerWithTheCumulativeScore) {
  Model m = readPomdpFile(bench("tiger.95.POMDP"));
  for (Selection sel : {Selection::HM, Selection::SM}) {
    SCOPED_TRACE(selectionName(sel));
    PerseusOptions o = tigerOptions(sel);
    o.cumulative_score = true;
    PerseusResult r = Perseus(o)(m);
    EXPECT_NEAR(r.value_b0, 19.37, 0.05);
  }
}

TEST(ValueFunction, AlphaFileRoundTripAndErrors) {
  Model m = readPomdpFile(bench("tiger.95.POMDP"));
  PerseusResult r = Perseus(tigerOptions(Selection::SU))(m);
  const std::string path = testing::TempDir() + "/tiger_test.alpha";
  r.value_function.write(path);
  ValueFunction back = ValueFunction::read(path, 2, 3);
  ASSERT_EQ(back.size(), r.value_function.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back.alphas()[i].action, r.value_function.alphas()[i].action);
    EXPECT_EQ(back.alphas()[i].values, r.value_function.alphas()[i].values);
  }
  // pomdp-solve layout: action line, vector line, blank line.
  ValueFunction p = ValueFunction::parse("0\n1.5 -2\n\n2\n3 4\n\n", "x.alpha", 2, 3);
  EXPECT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p.value(Eigen::Vector2d(0.5, 0.5)), 3.5);
  EXPECT_EQ(p.action(Eigen::Vector2d(0.5, 0.5)), 2);
  try {
    ValueFunction::parse("0\n1.5 -2\n\n1\n3 x4\n", "bad.alpha", 2, 3);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "bad.alpha:5: at token 'x4': expected a number");
  }
  EXPECT_THROW(ValueFunction::parse("0\n1 2 3\n", "bad.alpha", 2, 3), std::runtime_error);
  EXPECT_THROW(ValueFunction::parse("7\n1 2\n", "bad.alpha", 2, 3), std::runtime_error);
  std::remove(path.c_str());
}

TEST(Perseus, StrictImprovementAvoidsTheZeroRewardStall) {
  // cheese.95: min reward 0, so V_0 = 0 and backups far from the goal tie with V_0; with the
  // original rule one tying vector closes every point of B~ and the stage gains nothing.
  Model m = readPomdpFile(bench("cheese.95.POMDP"));
  PerseusOptions o;
  o.beliefs.num_beliefs = 200;
  o.epsilon = 1e-7;
  o.time_limit = 1e9;
  o.strict_improvement = false;
  PerseusResult original = Perseus(o)(m);
  o.strict_improvement = true;
  PerseusResult strict = Perseus(o)(m);
  EXPECT_LT(original.value_b0, 0.5);
  EXPECT_GT(strict.value_b0, 3.4);
  EXPECT_LT(strict.value_b0, qmdp(m).value(m.b0));  // 3.79, the QMDP upper bound
  EvaluationResult e = evaluatePolicy(m, strict.value_function, 5000, 150, 2);
  EXPECT_NEAR(e.mean_discounted_reward, strict.value_b0, 4 * e.stderr_ + 0.05);
}
