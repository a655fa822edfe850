// Flat MDP value/policy iteration and QMDP against analytic values.
#include "pomdp/mdp_solvers.h"

#include <gtest/gtest.h>

#include "pomdp/pomdp_reader.h"

using namespace sigma::pomdp;

namespace {
// Two states; "stay" earns 1 in state 1 and 0 in state 0, "move" swaps states for 0.
// Optimal with g = 0.9: U(1) = 1/(1-0.9) = 10, U(0) = 0.9 * 10 = 9.
Model twoState() {
  return parsePomdp("discount: 0.9\nstates: s0 s1\nactions: stay move\nobservations: 1\n"
                    "T: stay identity\nT: move\n0 1\n1 0\nO: * uniform\n"
                    "R: stay : s1 : * : * 1\n", "two");
}
std::string tiger() { return std::string(SIGMA_SOURCE_DIR) + "/models/benchmarks/tiger.95.POMDP"; }
}  // namespace

TEST(MdpSolvers, ValueIterationMatchesAnalyticSolution) {
  MdpSolution s = valueIteration(twoState(), 1e-8);
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(s.U[0], 9.0, 1e-6);
  EXPECT_NEAR(s.U[1], 10.0, 1e-6);
  EXPECT_EQ(s.policy[0], 1);
  EXPECT_EQ(s.policy[1], 0);
}

TEST(MdpSolvers, PolicyIterationIsExactAndAgreesWithValueIteration) {
  Model m = twoState();
  MdpSolution pi = policyIteration(m);
  EXPECT_TRUE(pi.converged);
  EXPECT_NEAR(pi.U[0], 9.0, 1e-10);
  EXPECT_NEAR(pi.U[1], 10.0, 1e-10);
  Model t = readPomdpFile(tiger());
  MdpSolution a = policyIteration(t), b = valueIteration(t, 1e-8);
  // Fully observed tiger: open the other door every step, 10 / (1 - 0.95) = 200.
  EXPECT_NEAR(a.U[0], 200.0, 1e-8);
  EXPECT_NEAR(b.U[1], 200.0, 1e-6);
  EXPECT_EQ(a.policy, b.policy);
}

TEST(MdpSolvers, QmdpIsAnUpperBoundOnTiger) {
  Model t = readPomdpFile(tiger());
  ValueFunction q = qmdp(t);
  ASSERT_EQ(q.size(), 3u);
  // b0 = uniform: listen's Q = -1 + 0.95 * 200 = 189 beats opening (0.5*(10-100) + 190 = 145).
  EXPECT_NEAR(q.value(t.b0), 189.0, 1e-4);
  EXPECT_EQ(q.action(t.b0), 0);
  EXPECT_GT(q.value(t.b0), 19.37);
}
