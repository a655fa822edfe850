// SPUDD value iteration over AADDs against the flat oracle (every state) and the ADD path.
#include "pomdp/spudd_vi_affine.h"

#include <gtest/gtest.h>

#include "pomdp/factored_flatten.h"
#include "pomdp/factored_policy.h"

namespace sigma {
namespace pomdp {
namespace {

const std::string kDir = std::string(SIGMA_SOURCE_DIR) + "/models/spudd/";

void expectAffineEqualsFlatAndAdd(const std::string& file, VarOrder order) {
  SCOPED_TRACE(file);
  FactoredModel fm = readSpuddFile(kDir + file, order);
  ValueIterationOptions o;
  aadd::Manager am(aadd::Manager::aritiesOf(*fm.mgr));
  const AffineSolution s = affineValueIteration(&fm, &am, o);
  const Model flat = flatten(fm);
  const FlatSolution oracle =
      flatValueIteration(flat, effectiveHorizon(fm, o), effectiveEpsilon(fm, o));
  EXPECT_EQ(s.iterations, oracle.iterations);
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(s.approx_error_bound, 0);
  for (int st = 0; st < flat.num_states; ++st)
    ASSERT_NEAR(am.evaluate(s.value, stateAssignment(fm, st)), oracle.U(st), 1e-6)
        << flat.state_names[st];
  EXPECT_NEAR(s.value_init, flat.b0.dot(oracle.U), 1e-6);
  // The policy attains the maximum of the last flat backup (of V_{n-1}).
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(flat.num_states);
  if (s.iterations > 1) prev = flatValueIteration(flat, s.iterations - 1, 1.0).U;
  for (int st = 0; st < flat.num_states; ++st) {
    const double pa = am.evaluate(s.policy, stateAssignment(fm, st));
    const int act = int(std::lround(pa));
    ASSERT_NEAR(pa, act, 1e-9);
    ASSERT_GE(act, 0);
    ASSERT_LT(act, flat.num_actions);
    const double q = flat.R(st, act) + flat.discount * flat.T[act].row(st).dot(prev);
    ASSERT_NEAR(q, oracle.U(st), 1e-6) << "state " << flat.state_names[st];
  }
  // The ADD path: same value at init; the AADD of V has no more nodes than the ADD.
  FactoredModel fm2 = readSpuddFile(kDir + file, order);
  const SpuddSolution a = spuddValueIteration(&fm2, o);
  EXPECT_NEAR(a.value_init, s.value_init, 1e-6);
  EXPECT_LE(s.value_nodes, a.value_nodes);
  // toAdd gives the same function as an ADD.
  const dd::NodeId v = am.toAdd(fm.mgr.get(), s.value);
  for (int st = 0; st < flat.num_states; ++st)
    ASSERT_NEAR(fm.mgr->evaluate(v, stateAssignment(fm, st)), oracle.U(st), 1e-6);
}

TEST(SpuddViAffine, EqualsFlatAndAddOnTheSmallFiles) {
  for (const char* f : {"tiger.95.SPUDD", "coffee.90.SPUDD", "bi_ring_6.net",
                        "game_of_life_inst_mdp__1.spudd"})
    expectAffineEqualsFlatAndAdd(f, VarOrder::File);
  expectAffineEqualsFlatAndAdd("coffee.90.SPUDD", VarOrder::ControlledFirst);
}

// --approx T: V's coefficients rounded; V stays within the reported bound of the exact
// (flat) iterate at every state, and the bound is positive.
TEST(SpuddViAffine, CoefficientRoundingStaysWithinItsBound) {
  FactoredModel fm = readSpuddFile(kDir + "game_of_life_inst_mdp__1.spudd");
  ValueIterationOptions o;
  o.approx_tolerance = 1.0 / 64;
  aadd::Manager am(aadd::Manager::aritiesOf(*fm.mgr));
  const AffineSolution s = affineValueIteration(&fm, &am, o);
  const Model flat = flatten(fm);
  const FlatSolution oracle = flatValueIteration(flat, 40, 1e-3);
  EXPECT_GT(s.approx_error_bound, 0);
  double worst = 0;
  for (int st = 0; st < flat.num_states; ++st)
    worst = std::max(worst,
                     std::fabs(am.evaluate(s.value, stateAssignment(fm, st)) - oracle.U(st)));
  EXPECT_LE(worst, s.approx_error_bound + 1e-6);
  EXPECT_GT(worst, 0);
}

}  // namespace
}  // namespace pomdp
}  // namespace sigma
