// Multi-step actions: a 1-step action reproduces the ΔX model; the two mixtures at β = 1/2;
// the step counter in the state.
#include "pomdp/multistep.h"

#include <gtest/gtest.h>

#include "pomdp/factored_flatten.h"

namespace sigma {
namespace pomdp {
namespace {

const std::string kDir = std::string(SIGMA_SOURCE_DIR) + "/models/spudd/";

TEST(MultiStep, Beta) {
  EXPECT_DOUBLE_EQ(stepBeta(1, 8), 0.125);
  EXPECT_DOUBLE_EQ(stepBeta(8, 8), 1.0);
  EXPECT_DOUBLE_EQ(stepBeta(20, 8), 1.0);
}

TEST(MultiStep, OneStepActionReproducesTheModel) {
  FactoredModel dx = readSpuddFile(kDir + "coffee.90.SPUDD");
  Model flat = flatten(dx);
  MultiStepOptions o;
  o.max_steps.assign(dx.actions.size(), 1);
  for (Mixture mix : {Mixture::PerVariable, Mixture::Joint}) {
    o.mixture = mix;
    FactoredModel step = deriveStepModel(dx, o, 1);
    Model f = flatten(step);
    if (mix == Mixture::PerVariable) {
      ASSERT_EQ(f.num_states, flat.num_states);
      for (int a = 0; a < f.num_actions; ++a) {
        EXPECT_EQ(step.actions[a].cpt, dx.actions[a].cpt);  // the same ADDs
        EXPECT_NEAR((Eigen::MatrixXd(f.T[a]) - Eigen::MatrixXd(flat.T[a])).cwiseAbs().maxCoeff(),
                    0, 1e-12);
      }
    } else {
      // ms_fire is the last (least significant) variable: s_joint = 2 s + fire.
      ASSERT_EQ(f.num_states, 2 * flat.num_states);
      for (int a = 0; a < f.num_actions; ++a)
        for (int s = 0; s < flat.num_states; s += 13)
          for (int t = 0; t < flat.num_states; ++t) {
            double p = f.T[a].coeff(2 * s + 1, 2 * t) + f.T[a].coeff(2 * s + 1, 2 * t + 1);
            ASSERT_NEAR(p, flat.T[a].coeff(s, t), 1e-12);
          }
    }
  }
}

TEST(MultiStep, HalfwayMixtures) {
  FactoredModel dx = readSpuddFile(kDir + "coffee.90.SPUDD");
  Model flat = flatten(dx);
  const int move = dx.actionIndex("move");
  MultiStepOptions o;
  o.max_steps.assign(dx.actions.size(), 4);
  // Joint: P(s' = s) = 1/2 + 1/2 T(s, s), else 1/2 T(s, s').
  o.mixture = Mixture::Joint;
  Model j = flatten(deriveStepModel(dx, o, 2));
  for (int s = 0; s < flat.num_states; s += 7)
    for (int t = 0; t < flat.num_states; ++t) {
      double p = j.T[move].coeff(2 * s + 1, 2 * t) + j.T[move].coeff(2 * s + 1, 2 * t + 1);
      ASSERT_NEAR(p, 0.5 * (s == t) + 0.5 * flat.T[move].coeff(s, t), 1e-12);
    }
  // Per variable: each variable keeps its value with 1/2 + 1/2 P(x' = x); e.g. the location.
  o.mixture = Mixture::PerVariable;
  FactoredModel pv = deriveStepModel(dx, o, 2);
  const int l = pv.varIndex("l");
  std::vector<int> a(pv.mgr->numVars(), 0);  // everything at its first value
  a[pv.vars[l].cur] = 0;                      // office
  a[pv.vars[l].next] = 1;                     // -> shop
  for (auto& v : pv.vars) a[v.cur] = v.name == "batt" ? 2 : (v.name == "l" ? 0 : 0);
  const double p_dx = dx.mgr->evaluate(dx.actions[move].cpt[l], a);
  EXPECT_GT(p_dx, 0.5);
  EXPECT_NEAR(pv.mgr->evaluate(pv.actions[move].cpt[l], a), 0.5 * p_dx, 1e-12);
  // The per-variable and joint models differ (the thesis' open choice matters).
  Model pf = flatten(pv);
  double diff = 0;
  for (int s = 0; s < flat.num_states; ++s)
    for (int t = 0; t < flat.num_states; ++t)
      diff = std::max(diff, std::fabs(pf.T[move].coeff(s, t) -
                                      j.T[move].coeff(2 * s + 1, 2 * t) -
                                      j.T[move].coeff(2 * s + 1, 2 * t + 1)));
  EXPECT_GT(diff, 0.01);
}

TEST(MultiStep, StepCounterInTheState) {
  FactoredModel dx = readSpuddFile(kDir + "tiger.95.SPUDD");
  MultiStepOptions o;
  o.max_steps = {3, 1, 1};  // listen takes up to 3 steps
  FactoredModel m = addStepCounter(dx, o);
  ASSERT_EQ(m.vars.size(), 3u);  // tiger-location, ms_last, ms_k
  EXPECT_EQ(m.numStates(), 2 * 4 * 4);
  Model f = flatten(m);
  // From (tiger-left, last = none, k = 0), listen: k' = 1, last' = listen, state kept.
  auto idx = [&](int t, int last, int k) { return stateIndex(m, {t, last, k}); };
  EXPECT_DOUBLE_EQ(f.T[0].coeff(idx(0, 3, 0), idx(0, 0, 1)), 1.0);
  // Continuing listen from k = 1: k' = 2; from k = 3 it stays at K = 3.
  EXPECT_DOUBLE_EQ(f.T[0].coeff(idx(1, 0, 1), idx(1, 0, 2)), 1.0);
  EXPECT_DOUBLE_EQ(f.T[0].coeff(idx(1, 0, 3), idx(1, 0, 3)), 1.0);
  // open-left after listening: restarts at k' = 1 with β = 1 (K = 1): the tiger is reset.
  EXPECT_DOUBLE_EQ(f.T[1].coeff(idx(0, 0, 2), idx(1, 1, 1)), 0.5);
  EXPECT_DOUBLE_EQ(f.b0(idx(0, 3, 0)), 0.5);
  for (int a = 0; a < f.num_actions; ++a)
    for (int s = 0; s < f.num_states; ++s) ASSERT_NEAR(f.T[a].row(s).sum(), 1.0, 1e-12);
}

TEST(MultiStep, RejectsBadDurations) {
  FactoredModel dx = readSpuddFile(kDir + "tiger.95.SPUDD");
  MultiStepOptions o;
  o.max_steps = {1, 1};
  EXPECT_THROW(deriveStepModel(dx, o, 1), std::invalid_argument);
  o.max_steps = {1, 0, 1};
  EXPECT_THROW(addStepCounter(dx, o), std::invalid_argument);
}

}  // namespace
}  // namespace pomdp
}  // namespace sigma
