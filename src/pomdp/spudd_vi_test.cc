// SPUDD value iteration against the flat oracle on every staged file small enough to
// enumerate, and against the reference values in models/spudd/SOURCES.md.
#include "pomdp/spudd_vi.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "pomdp/factored_flatten.h"
#include "pomdp/factored_policy.h"

namespace sigma {
namespace pomdp {
namespace {

const std::string kDir = std::string(SIGMA_SOURCE_DIR) + "/models/spudd/";

struct Both {
  FactoredModel fm;
  SpuddSolution spudd;
  Model flat;
  FlatSolution oracle;
};

Both solveBoth(const std::string& file) {
  Both b{readSpuddFile(kDir + file), {}, {}, {}};
  ValueIterationOptions o;
  b.spudd = spuddValueIteration(&b.fm, o);
  b.flat = flatten(b.fm);
  b.oracle = flatValueIteration(b.flat, effectiveHorizon(b.fm, o), effectiveEpsilon(b.fm, o));
  return b;
}

// V and the policy's Q agree with the flat solution at every state.
void expectAgree(Both& b) {
  dd::Manager& mg = *b.fm.mgr;
  EXPECT_EQ(b.spudd.iterations, b.oracle.iterations);
  EXPECT_TRUE(b.spudd.converged);
  for (int s = 0; s < b.flat.num_states; ++s) {
    std::vector<int> a = stateAssignment(b.fm, s);
    ASSERT_NEAR(mg.evaluate(b.spudd.value, a), b.oracle.U(s), 1e-6) << b.flat.state_names[s];
  }
  EXPECT_NEAR(b.spudd.value_init, b.flat.b0.dot(b.oracle.U), 1e-6);
  // Policies: the ADD's action attains the maximum of the last flat backup (of V_{n-1}).
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(b.flat.num_states);
  if (b.spudd.iterations > 1)
    prev = flatValueIteration(b.flat, b.spudd.iterations - 1, 1.0).U;
  for (int s = 0; s < b.flat.num_states; ++s) {
    const int act = static_cast<int>(mg.evaluate(b.spudd.policy, stateAssignment(b.fm, s)));
    double q = b.flat.R(s, act) + b.flat.discount * b.flat.T[act].row(s).dot(prev);
    ASSERT_NEAR(q, b.oracle.U(s), 1e-6) << "state " << b.flat.state_names[s];
  }
}

TEST(SpuddVi, BiRing6MatchesFlatAndReference) {
  Both b = solveBoth("bi_ring_6.net");
  expectAgree(b);
  // SOURCES.md: V* all-up 50.125543, all-down 23.001937; |V - V*| < tolerance 0.01.
  dd::Manager& mg = *b.fm.mgr;
  std::vector<int> up(mg.numVars(), 0), down(mg.numVars(), 1);
  EXPECT_NEAR(mg.evaluate(b.spudd.value, up), 50.125543, 0.01);
  EXPECT_NEAR(mg.evaluate(b.spudd.value, down), 23.001937, 0.01);
}

TEST(SpuddVi, FiniteHorizonCostOnCurrentState) {
  Both b = solveBoth("game_of_life_inst_mdp__1.spudd");
  expectAgree(b);
  EXPECT_EQ(b.spudd.iterations, 40);
  EXPECT_NEAR(b.spudd.value_init, 209.434904, 1e-6);  // SPUDD 3.6.2 (SOURCES.md)
  EXPECT_NEAR(b.fm.mgr->minLeaf(b.spudd.value), 69.896796, 1e-6);
  EXPECT_NEAR(b.fm.mgr->maxLeaf(b.spudd.value), 217.500198, 1e-6);
}

TEST(SpuddVi, PomdpFilesAsMdps) {
  for (const char* f : {"tiger.95.SPUDD", "coffee.90.SPUDD", "RockSample_7_8.SPUDD"}) {
    SCOPED_TRACE(f);
    Both b = solveBoth(f);
    expectAgree(b);
  }
  // Fully observable tiger: always open the safe door, 10 / (1 - 0.95) = 200.
  Both t = solveBoth("tiger.95.SPUDD");
  EXPECT_NEAR(t.spudd.value_init, 200.0, 0.001 + 1e-9);
}

TEST(SpuddVi, EliminationOrderAndGarbageCollectionDoNotChangeValues) {
  // Top-down (default), bottom-up, and top-down collecting garbage inside every backup (tiny
  // threshold, so ids are renumbered mid-backup) agree with the flat oracle.
  for (const char* f : {"coffee.90.SPUDD", "bi_ring_6.net"}) {
    SCOPED_TRACE(f);
    size_t peak_default = 0;
    FactoredModel ref = readSpuddFile(kDir + f);
    Model flat = flatten(ref);
    ValueIterationOptions o;
    FlatSolution oracle =
        flatValueIteration(flat, effectiveHorizon(ref, o), effectiveEpsilon(ref, o));
    for (int variant = 0; variant < 3; ++variant) {
      FactoredModel m = readSpuddFile(kDir + f);
      ValueIterationOptions ov;
      ov.bottom_up = variant == 1;
      if (variant == 2) ov.gc_nodes = 2000;
      int calls = 0;
      ov.progress = [&](const SpuddSolution& s, double) { calls = s.iterations; };
      SpuddSolution s = spuddValueIteration(&m, ov);
      EXPECT_EQ(s.iterations, oracle.iterations);
      EXPECT_EQ(calls, s.iterations);
      for (int st = 0; st < flat.num_states; ++st)
        ASSERT_NEAR(m.mgr->evaluate(s.value, stateAssignment(m, st)), oracle.U(st), 1e-6)
            << "variant " << variant << " state " << st;
      if (variant == 0) peak_default = s.peak_nodes;
      if (variant == 2) {
        EXPECT_LT(s.peak_nodes, peak_default);
      }
    }
  }
}

TEST(SpuddVi, ApproximationStaysWithinItsBound) {
  FactoredModel exact = readSpuddFile(kDir + "bi_ring_6.net");
  FactoredModel approx = readSpuddFile(kDir + "bi_ring_6.net");
  ValueIterationOptions o;
  SpuddSolution se = spuddValueIteration(&exact, o);
  o.approx_tolerance = 0.05;
  SpuddSolution sa = spuddValueIteration(&approx, o);
  EXPECT_LT(sa.value_nodes, se.value_nodes);
  // Each V_n is moved by <= tol/2, so |V~ - V| <= (tol/2) / (1 - g) plus the stopping slack.
  for (long long s = 0; s < 64; ++s) {
    double ve = exact.mgr->evaluate(se.value, stateAssignment(exact, s));
    double va = approx.mgr->evaluate(sa.value, stateAssignment(approx, s));
    EXPECT_LE(std::fabs(ve - va), 0.025 / (1 - 0.9) + 0.02);
  }
}

// Merging the leaves of V, of the regression's partial sums and of Q_a (both modes, absolute
// and relative): V stays within the reported bound of the exact (flat) iterate at every state.
TEST(SpuddVi, StepApproximationStaysWithinReportedBound) {
  for (const char* f : {"game_of_life_inst_mdp__1.spudd", "coffee.90.SPUDD"}) {
    FactoredModel ref = readSpuddFile(kDir + f);
    Model flat = flatten(ref);
    const int H = std::string(f) == "coffee.90.SPUDD" ? 30 : 40;  // coffee: 30 backups
    FlatSolution oracle = flatValueIteration(flat, H, 1e-3);
    for (int variant = 0; variant < 3; ++variant) {
      SCOPED_TRACE(std::string(f) + " variant " + std::to_string(variant));
      FactoredModel m = readSpuddFile(kDir + f);
      ValueIterationOptions o;
      o.horizon = H;
      o.approx_tolerance = variant == 2 ? 0.01 : 0.2;
      o.approx_step_tolerance = variant == 2 ? 0.005 : 0.1;
      o.approx_grid = variant == 1;
      o.approx_relative = variant == 2;
      SpuddSolution s = spuddValueIteration(&m, o);
      EXPECT_EQ(s.iterations, H);
      EXPECT_GT(s.approx_error_bound, 0.0);
      EXPECT_LT(s.approx_error_bound, 150.0);  // loose: it sums every merge's change
      double worst = 0;
      for (int st = 0; st < flat.num_states; ++st)
        worst = std::max(worst, std::fabs(m.mgr->evaluate(s.value, stateAssignment(m, st)) -
                                          oracle.U(st)));
      EXPECT_LE(worst, s.approx_error_bound + 1e-6);
      EXPECT_GT(worst, 1e-6);  // the merges did change V
      EXPECT_LE(std::fabs(s.value_init - flat.b0.dot(oracle.U)), s.approx_error_bound + 1e-6);
    }
  }
}

// The controlled-first variable order and the shared-first elimination are exact (coffee has a
// synchronic arc).
TEST(SpuddVi, VariableOrderAndSharedFirstAreExact) {
  for (const char* f : {"coffee.90.SPUDD", "game_of_life_inst_mdp__1.spudd", "bi_ring_6.net"}) {
    SCOPED_TRACE(f);
    FactoredModel ref = readSpuddFile(kDir + f);
    Model flat = flatten(ref);
    ValueIterationOptions o;
    FlatSolution oracle =
        flatValueIteration(flat, effectiveHorizon(ref, o), effectiveEpsilon(ref, o));
    FactoredModel m = readSpuddFile(kDir + f, VarOrder::ControlledFirst);
    o.shared_first = true;
    SpuddSolution s = spuddValueIteration(&m, o);
    EXPECT_EQ(s.iterations, oracle.iterations);
    EXPECT_EQ(s.approx_error_bound, 0.0);
    for (int st = 0; st < flat.num_states; ++st)
      ASSERT_NEAR(m.mgr->evaluate(s.value, stateAssignment(m, st)), oracle.U(st), 1e-6) << st;
  }
  // The order really changes: traffic_inst's light signals go on top, roads contiguous.
  FactoredModel t = readSpuddFile(kDir + "traffic_inst_mdp__1.spudd", VarOrder::ControlledFirst);
  EXPECT_EQ(t.vars[t.varIndex("light_signal1__ia3a3")].cur, 0);
  EXPECT_EQ(t.vars[t.varIndex("light_signal2__ia6a6")].cur, 14);
  EXPECT_EQ(t.vars[t.varIndex("occupied__ca3a1")].cur, 16);
  EXPECT_EQ(t.vars[t.varIndex("occupied__ca3a2")].cur, 18);
  FactoredModel file = readSpuddFile(kDir + "traffic_inst_mdp__1.spudd");
  EXPECT_EQ(file.vars[file.varIndex("occupied__ca3a1")].cur, 0);
}

TEST(SpuddVi, NodeBudgetFailsWithAClearMessage) {
  FactoredModel m = readSpuddFile(kDir + "sysadmin_inst_mdp__1.spudd");
  ValueIterationOptions o;
  o.max_nodes = 3000;
  try {
    spuddValueIteration(&m, o);
    FAIL() << "no error on a 3000-node budget";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("node budget of 3000 nodes exceeded"), std::string::npos) << what;
    EXPECT_NE(what.find("sysadmin_inst_mdp__1.spudd"), std::string::npos) << what;
  }
  EXPECT_EQ(m.mgr->nodeLimit(), 0u);  // restored
  // A budget that fits (GC inside backups keeps the manager under it): the same values.
  FactoredModel a = readSpuddFile(kDir + "coffee.90.SPUDD");
  FactoredModel b = readSpuddFile(kDir + "coffee.90.SPUDD");
  ValueIterationOptions ob;
  SpuddSolution free_run = spuddValueIteration(&a, ob);
  ob.max_nodes = 20000;
  ob.gc_nodes = 2000;
  SpuddSolution budget = spuddValueIteration(&b, ob);
  EXPECT_EQ(budget.iterations, free_run.iterations);
  EXPECT_LE(budget.peak_nodes, 20000u);
  EXPECT_NEAR(budget.value_init, free_run.value_init, 1e-9);
}

TEST(SpuddVi, TimeLimitStopsInsideABackup) {
  FactoredModel m = readSpuddFile(kDir + "traffic_dual3.spudd");  // 2^20 states
  ValueIterationOptions o;
  o.time_limit = 0.5;
  SpuddSolution s = spuddValueIteration(&m, o);
  EXPECT_FALSE(s.converged);
  EXPECT_LT(s.iterations, 5);
  EXPECT_LT(s.seconds, 30.0);  // a full third backup alone takes longer than this budget
  EXPECT_GE(s.value_init, 0.0);
}

// A run resumed from a checkpointed V_n (written, read back, rebuilt) gives the same
// iterates as one uninterrupted run: same iteration count, same values, same node.
TEST(SpuddVi, ResumeFromCheckpointEqualsOneRun) {
  FactoredModel whole = readSpuddFile(kDir + "coffee.90.SPUDD");
  SpuddSolution one = spuddValueIteration(&whole, ValueIterationOptions());
  ASSERT_TRUE(one.converged);
  ASSERT_GT(one.iterations, 40);
  FactoredModel m = readSpuddFile(kDir + "coffee.90.SPUDD");
  ValueIterationOptions first;
  first.max_iterations = 40;
  SpuddSolution part = spuddValueIteration(&m, first);
  ASSERT_EQ(part.iterations, 40);
  ASSERT_FALSE(part.converged);
  const std::string path = ::testing::TempDir() + "coffee_ck.policy";
  writeFactoredPolicy(path, m, part.value, part.policy, part.value_init);
  FactoredModel m2 = readSpuddFile(kDir + "coffee.90.SPUDD");
  ValueIterationOptions rest;
  rest.start_iteration = 40;
  rest.start_value = valueFromPolicyFile(&m2, readFactoredPolicy(path), path);
  SpuddSolution resumed = spuddValueIteration(&m2, rest);
  EXPECT_TRUE(resumed.converged);
  EXPECT_EQ(resumed.iterations, one.iterations);
  EXPECT_EQ(resumed.bellman_error, one.bellman_error);
  EXPECT_EQ(resumed.value_init, one.value_init);
  for (long long st = 0; st < 432; ++st) {
    std::vector<int> a = stateAssignment(m2, st);
    ASSERT_EQ(m2.mgr->evaluate(resumed.value, a), whole.mgr->evaluate(one.value, a)) << st;
    ASSERT_EQ(m2.mgr->evaluate(resumed.policy, a), whole.mgr->evaluate(one.policy, a)) << st;
  }
  FactoredModel other = readSpuddFile(kDir + "tiger.95.SPUDD");
  EXPECT_THROW(valueFromPolicyFile(&other, readFactoredPolicy(path), path), std::runtime_error);
}

TEST(SpuddVi, PolicyFileRoundTrip) {
  FactoredModel m = readSpuddFile(kDir + "coffee.90.SPUDD");
  SpuddSolution s = spuddValueIteration(&m, ValueIterationOptions());
  const std::string path = ::testing::TempDir() + "coffee.policy";
  writeFactoredPolicy(path, m, s.value, s.policy, s.value_init);
  FactoredPolicyFile p = readFactoredPolicy(path);
  ASSERT_EQ(p.vars.size(), m.vars.size());
  ASSERT_EQ(p.actions.size(), m.actions.size());
  EXPECT_EQ(p.actions[0], m.actions[0].name);
  EXPECT_DOUBLE_EQ(p.value_init, s.value_init);
  for (long long st = 0; st < 432; ++st) {
    std::vector<int> vals = stateValues(m, st);
    std::vector<int> a = stateAssignment(m, st);
    ASSERT_EQ(p.action(vals), static_cast<int>(m.mgr->evaluate(s.policy, a)));
    ASSERT_DOUBLE_EQ(p.value(vals), m.mgr->evaluate(s.value, a));
  }
  EXPECT_THROW(readFactoredPolicy(path + ".missing"), std::runtime_error);
}

}  // namespace
}  // namespace pomdp
}  // namespace sigma
