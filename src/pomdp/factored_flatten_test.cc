// Flattening factored POMDPs for Perseus: tiger.95.SPUDD is Cassandra's tiger.95.POMDP; the
// Symbolic Perseus sysadmin POMDP flattens to 1,024 states x 1,024 observations and solves.
#include "pomdp/factored_flatten.h"

#include <gtest/gtest.h>

#include "pomdp/perseus.h"
#include "pomdp/pomdp_reader.h"

namespace sigma {
namespace pomdp {
namespace {

const std::string kSrc = std::string(SIGMA_SOURCE_DIR) + "/models/";

PerseusOptions tigerOptions() {
  PerseusOptions o;
  o.beliefs.num_beliefs = 300;
  o.max_iterations = 2000;
  o.epsilon = 1e-9;
  o.time_limit = 1e9;
  o.seed = 3;
  return o;
}

TEST(Flatten, TigerEqualsCassandraTiger) {
  Model f = flatten(readSpuddFile(kSrc + "spudd/tiger.95.SPUDD"));
  Model c = readPomdpFile(kSrc + "benchmarks/tiger.95.POMDP");
  ASSERT_EQ(f.num_states, c.num_states);
  ASSERT_EQ(f.num_actions, c.num_actions);
  ASSERT_EQ(f.num_observations, c.num_observations);
  EXPECT_EQ(f.state_names[0], "tiger-left");
  EXPECT_EQ(f.observation_names[1], "growl-right");
  EXPECT_DOUBLE_EQ(f.discount, c.discount);
  for (int a = 0; a < f.num_actions; ++a) {
    EXPECT_EQ(f.action_names[a], c.action_names[a]);
    for (int s = 0; s < f.num_states; ++s) {
      EXPECT_DOUBLE_EQ(f.R(s, a), c.R(s, a)) << a << " " << s;
      for (int t = 0; t < f.num_states; ++t)
        EXPECT_NEAR(f.T[a].coeff(s, t), c.T[a].coeff(s, t), 1e-12);
      for (int z = 0; z < f.num_observations; ++z)
        EXPECT_NEAR(f.O[a].coeff(s, z), c.O[a].coeff(s, z), 1e-12);
    }
  }
  EXPECT_NEAR(f.b0(0), 0.5, 1e-12);
  // Perseus solves both to the published optimum V*(b0) = 19.371 (SOURCES.md).
  PerseusResult rf = Perseus(tigerOptions())(f), rc = Perseus(tigerOptions())(c);
  EXPECT_NEAR(rf.value_b0, 19.371, 0.01);
  EXPECT_NEAR(rf.value_b0, rc.value_b0, 1e-6);
}

TEST(Flatten, IndexingRoundTrips) {
  FactoredModel fm = readSpuddFile(kSrc + "spudd/coffee.90.SPUDD");
  for (long long s : {0LL, 1LL, 77LL, 431LL}) EXPECT_EQ(stateIndex(fm, stateValues(fm, s)), s);
  // First variable most significant: huc=no (1) is state 432 / 2 = 216.
  EXPECT_EQ(stateIndex(fm, {1, 0, 0, 0, 0, 0, 0}), 216);
  EXPECT_EQ(observationIndex(fm, {1, 2}), 5);
  std::vector<double> t(432);
  for (int i = 0; i < 432; ++i) t[i] = i % 7;
  dd::NodeId f = addFromTable(fm, t);
  for (int i = 0; i < 432; ++i) ASSERT_EQ(fm.mgr->evaluate(f, stateAssignment(fm, i)), i % 7);
}

TEST(Flatten, CoffeeRowsAreDistributionsWithSynchronicArcs) {
  Model m = flatten(readSpuddFile(kSrc + "spudd/coffee.90.SPUDD"));
  EXPECT_EQ(m.num_states, 432);
  EXPECT_EQ(m.num_observations, 6);
  for (int a = 0; a < m.num_actions; ++a)
    for (int s = 0; s < m.num_states; ++s) {
      ASSERT_NEAR(m.T[a].row(s).sum(), 1.0, 1e-9);
      ASSERT_NEAR(m.O[a].row(s).sum(), 1.0, 1e-9);
    }
  EXPECT_NEAR(m.b0.sum(), 1.0, 1e-12);
}

TEST(Flatten, SysadminPomdpFlattensAndSolves) {
  FlattenOptions fo;
  fo.discount_override = 0.95;  // the file is horizon 40 with discount 1; Perseus needs g < 1
  Model m = flatten(readSpuddFile(kSrc + "spudd/sysadmin_inst_pomdp__1.sperseus"), fo);
  EXPECT_EQ(m.num_states, 1024);
  EXPECT_EQ(m.num_observations, 1024);
  EXPECT_EQ(m.num_actions, 11);
  for (int s = 0; s < m.num_states; s += 97) {
    EXPECT_NEAR(m.T[0].row(s).sum(), 1.0, 1e-9);
    EXPECT_NEAR(m.O[0].row(s).sum(), 1.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(m.b0(0), 1.0);  // all running
  PerseusOptions o;
  o.beliefs.num_beliefs = 30;
  o.beliefs.trajectory_length = 10;
  o.max_iterations = 3;
  o.time_limit = 1e9;
  PerseusResult r = Perseus(o)(m);
  // Rewards lie in [-0.75 * 10, 10]: a finite value inside the discounted bounds, above the
  // Perseus lower-bound start.
  EXPECT_GT(r.value_b0, m.minReward() / (1 - 0.95));
  EXPECT_LT(r.value_b0, m.maxReward() / (1 - 0.95));
  EXPECT_EQ(r.iterations, 3);
}

TEST(Flatten, RefusesHugeModels) {
  EXPECT_THROW(flatten(readSpuddFile(kSrc + "spudd/traffic_dual3.spudd")), std::length_error);
}

}  // namespace
}  // namespace pomdp
}  // namespace sigma
