// SPUDD reader: every staged file parses with the documented sizes; semantics of both
// dialects; 24 malformed inputs give "<file>:<line>: what".
#include "pomdp/spudd_reader.h"

#include <gtest/gtest.h>

#include "pomdp/pomdp_reader.h"  // ParseError

namespace sigma {
namespace pomdp {
namespace {

const std::string kDir = std::string(SIGMA_SOURCE_DIR) + "/models/spudd/";

TEST(SpuddReader, EveryStagedFileParses) {
  struct Expect {
    const char* file;
    size_t vars, obs, actions;
    double states, discount;
    int horizon;
    bool binary;
  };
  const Expect files[] = {
      {"bi_ring_6.net", 6, 0, 7, 64, 0.9, 0, true},
      {"indep_ring_10.net", 10, 0, 11, 1024, 0.9, 0, true},
      {"traffic_dual3.spudd", 20, 0, 2, 1048576, 0.99, 0, true},
      {"sysadmin_inst_mdp__1.spudd", 10, 0, 11, 1024, 1.0, 40, false},
      {"game_of_life_inst_mdp__1.spudd", 9, 0, 10, 512, 1.0, 40, false},
      {"traffic_inst_mdp__1.spudd", 32, 0, 16, 4294967296.0, 1.0, 40, false},
      {"recon_inst_mdp__1.spudd", 31, 0, 20, 2147483648.0, 1.0, 40, false},
      {"tiger.95.SPUDD", 1, 1, 3, 2, 0.95, 0, false},
      {"coffee.90.SPUDD", 7, 2, 9, 432, 0.9, 0, false},
      {"RockSample_7_8.SPUDD", 10, 1, 13, 14336, 0.95, 0, false},
      {"sysadmin_inst_pomdp__1.sperseus", 10, 10, 11, 1024, 1.0, 40, false},
  };
  for (const auto& e : files) {
    SCOPED_TRACE(e.file);
    FactoredModel m = readSpuddFile(kDir + e.file);
    EXPECT_EQ(m.vars.size(), e.vars);
    EXPECT_EQ(m.obs.size(), e.obs);
    EXPECT_EQ(m.actions.size(), e.actions);
    EXPECT_DOUBLE_EQ(m.numStates(), e.states);
    EXPECT_DOUBLE_EQ(m.discount, e.discount);
    EXPECT_EQ(m.horizon, e.horizon);
    EXPECT_EQ(m.binary_dialect, e.binary);
    // Every CPT is a distribution over its own variable.
    for (const auto& a : m.actions)
      for (size_t i = 0; i < a.cpt.size(); ++i) {
        dd::NodeId s = m.mgr->sumOut(a.cpt[i], m.vars[i].next);
        EXPECT_NEAR(m.mgr->minLeaf(s), 1.0, 1e-9);
        EXPECT_NEAR(m.mgr->maxLeaf(s), 1.0, 1e-9);
      }
  }
}

TEST(SpuddReader, TigerSemantics) {
  FactoredModel m = readSpuddFile(kDir + "tiger.95.SPUDD");
  dd::Manager& mg = *m.mgr;
  ASSERT_EQ(m.actions[0].name, "listen");
  const FactoredVar& t = m.vars[0];
  const FactoredVar& g = m.obs[0];
  std::vector<int> a(mg.numVars(), -1);
  // listen: P(growl-left | tiger-left') = 0.85; cost 1 (reward -1 via cost).
  a[t.next] = 0;
  a[g.next] = 0;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].obs[0], a), 0.85);
  a[t.next] = 1;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].obs[0], a), 0.15);
  a[t.cur] = 0;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cost, a), 1.0);
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[1].cost, a), 100.0);  // open-left, tiger left
  // SAME: listen keeps the tiger where it is.
  a[t.cur] = 1;
  a[t.next] = 1;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cpt[0], a), 1.0);
  a[t.next] = 0;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cpt[0], a), 0.0);
  EXPECT_DOUBLE_EQ(mg.evaluate(m.init, a), 0.5);
}

TEST(SpuddReader, BinaryDialectLeavesAreProbabilityOfTrue) {
  FactoredModel m = readSpuddFile(kDir + "bi_ring_6.net");
  dd::Manager& mg = *m.mgr;
  std::vector<int> a(mg.numVars(), 0);  // every computer up (value 0 = true), next c1' = true
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cpt[0], a), 0.95);
  a[m.vars[0].next] = 1;
  EXPECT_NEAR(mg.evaluate(m.actions[0].cpt[0], a), 0.05, 1e-12);
  // reboot1 sets c1' = true with probability 1.
  a[m.vars[0].cur] = 1;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[1].cpt[0], a), 0.0);
  // Reward: all six up = 6 (the tree's first leaf).
  std::vector<int> up(mg.numVars(), 0);
  EXPECT_DOUBLE_EQ(mg.evaluate(m.reward, up), 6.0);
}

TEST(SpuddReader, ExtraBinaryBranchIsIgnoredWithAWarning) {
  FactoredModel m = readSpuddFile(kDir + "traffic_dual3.spudd");
  ASSERT_EQ(m.warnings.size(), 8u);
  EXPECT_NE(m.warnings[0].find("traffic_dual3.spudd:20: extra branch of r2"), std::string::npos);
}

TEST(SpuddReader, ShorthandsOperatorsAndSynchronicArcs) {
  const std::string text = R"(
    (variables (a x y z) (b on off))
    (observations (o hi lo))
    unnormalised
    dd half (b' (on (1)) (off (1))) enddd
    action go
      a [+ (a (x (ay)) (y (az)) (z (az))) (0.0)]
      b (a' (x (half)) (y (bon)) (z (SAMEb)))   // depends on a' (synchronic)
      observe o (b' (on (ohi)) (off (o' (hi (1)) (lo (3))))) endobserve
      cost [* (a (x (2)) (y (4)) (z (6))) (0.5)]
    endaction
    reward (b (on (1)) (off (0)))
    discount 0.9 tolerance 0.01)";
  FactoredModel m = parseSpudd(text, "inline");
  dd::Manager& mg = *m.mgr;
  const FactoredVar &a = m.vars[0], &b = m.vars[1];
  const FactoredVar& o = m.obs[0];
  std::vector<int> s(mg.numVars(), 0);
  s[a.cur] = 0;
  s[a.next] = 1;  // x -> y
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cpt[0], s), 1.0);
  s[a.next] = 0;  // a' = x: b' uniform (unnormalised `half` normalised)
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cpt[1], s), 0.5);
  s[a.next] = 2;  // a' = z: SAMEb
  s[b.cur] = 1;
  s[b.next] = 1;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cpt[1], s), 1.0);
  s[o.next] = 1;  // b' = off: lo with 3/4
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].obs[0], s), 0.75);
  s[a.cur] = 1;
  EXPECT_DOUBLE_EQ(mg.evaluate(m.actions[0].cost, s), 2.0);
  EXPECT_DOUBLE_EQ(m.tolerance, 0.01);
  // No init: uniform over the 6 states.
  EXPECT_NEAR(mg.evaluate(m.init, s), 1.0 / 6, 1e-15);
}

TEST(SpuddReader, MalformedInputNamesFileAndLine) {
  const std::string head = "(variables (a x y))\n";  // line 1
  const std::string act = "action go a (SAMEa) endaction\n";
  struct Bad {
    std::string text;
    int line;
    const char* what;
  };
  const Bad cases[] = {
      {"", 1, "no variables"},
      {head + "discount 0.9\n", 2, "no actions"},
      {head + act, 2, "no discount"},
      {head + act + "discount 1.0\n", 3, "discount 1 needs a horizon"},
      {head + act + "discount 1.5\n", 3, "discount must be in"},
      {head + act + "discount abc\n", 3, "expected a discount"},
      {head + act + "discount 0.9 horizon 2.5\n", 3, "horizon must be an integer"},
      {head + "action go a (b (x (1)))\nendaction discount 0.9", 2, "unknown variable 'b'"},
      {head + "action go a (a (x (1)) (q (0)))\nendaction discount 0.9", 2,
       "'q' is not a value of a"},
      {head + "action go\n a (a (x (a' (x (1)) (y (0)))))\nendaction", 3,
       "no branch for 'y'"},
      {head + "action go a (a' (x (0.7)) (y (0.7)))\nendaction discount 0.9", 2,
       "does not sum to 1"},
      {head + "action go a (a' (x (-1)) (y (2)))\nendaction discount 0.9", 2,
       "negative probability"},
      {head + "action go a (foo)\nendaction discount 0.9", 2, "unknown dd 'foo'"},
      {head + "action go a [- (1) (0)]\nendaction discount 0.9", 2, "unknown operator '-'"},
      {head + "action go a (SAMEa)\n a (SAMEa) endaction", 3, "CPT of a given twice"},
      {head + act + act + "discount 0.9", 3, "action 'go' defined twice"},
      {head + "action go a (SAMEa)\n cost (a' (x (1)) (y (2))) endaction", 3,
       "cost of go depends on a'"},
      {head + act + "(variables (b u v))\n", 3, "declared before any dd"},
      {"(variables (a x x))\n", 1, "value 'x' listed twice"},
      {"(variables (a x) (a y))\n", 1, "variable 'a' declared twice"},
      {head + "dd d (1) enddd\ndd d (2) enddd", 3, "dd 'd' defined twice"},
      {head + "action go a (SAMEa\n", 2, "unexpected end of file"},
      {head + "frobnicate 3", 2, "unexpected 'frobnicate'"},
      {head + "action go\n observe o (1) endobserve endaction", 3, "no observations declared"},
      {head + "reward (a (1) (2) (3))", 2, "expected ')' after the branches"},
      {head + "init (a (x (0)) (y (0)))\n", 2, "init sums to 0"},
      {"action go endaction\n(variables (a x y))", 1, "before the variables"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      parseSpudd(c.text, "bad.spudd");
      ADD_FAILURE() << "no error";
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("bad.spudd:" + std::to_string(c.line) + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace pomdp
}  // namespace sigma
