#include "nav/path_follow_pomdp.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "pomdp/perseus.h"
#include "pomdp/pomdp_reader.h"

namespace sigma {
namespace nav {
namespace {

pomdp::Model generated() { return pomdp::parsePomdp(pathFollowPomdp(PathFollowNoise()), "generated"); }

TEST(PathFollowPomdp, SizesAndRowsSumToOne) {
  const pomdp::Model m = generated();
  EXPECT_EQ(m.num_states, 32);
  EXPECT_EQ(m.num_actions, 3);
  EXPECT_EQ(m.num_observations, 256);
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 32; ++s) {
      double t = 0, o = 0;
      for (int s2 = 0; s2 < 32; ++s2) t += m.T[a].coeff(s, s2);
      for (int z = 0; z < 256; ++z) o += m.O[a].coeff(s, z);
      EXPECT_NEAR(t, 1.0, 1e-9) << "T a " << a << " s " << s;
      EXPECT_NEAR(o, 1.0, 1e-9) << "O a " << a << " s " << s;
    }
  // Rewards: -100 for F = T, +1 for OP = val1, for every action.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(m.R(pathState(false, false, true, 1), a), -100, 1e-6);
    EXPECT_NEAR(m.R(pathState(false, false, true, 0), a), -99, 1e-6);
    EXPECT_NEAR(m.R(pathState(true, true, false, 0), a), 1, 1e-6);
    EXPECT_NEAR(m.R(pathState(true, false, false, 3), a), 0, 1e-6);
  }
  // Rotating left brings the left obstacle to the front (p_shift * p_persist).
  PathFollowNoise n;
  double p_front = 0;
  const int s = pathState(true, false, false, 0);
  for (int s2 = 0; s2 < 32; ++s2)
    if (s2 >> 2 & 1) p_front += m.T[kRotateLeft].coeff(s, s2);
  EXPECT_NEAR(p_front, n.p_shift * n.p_persist + (1 - n.p_shift) * n.p_appear, 1e-9);
}

TEST(PathFollowPomdp, BadNoiseIsRefused) {
  PathFollowNoise n;
  n.p_turn = 1.5;
  EXPECT_THROW(pathFollowPomdp(n), std::invalid_argument);
  n = PathFollowNoise();
  n.occ_given_free = {0.5, 0.5, 0.5, 0.0};
  EXPECT_THROW(pathFollowPomdp(n), std::invalid_argument);
}

TEST(PathFollowPomdp, Bins) {
  EXPECT_EQ(occupancyBin(0.0), 0);
  EXPECT_EQ(occupancyBin(0.24), 0);
  EXPECT_EQ(occupancyBin(0.26), 1);
  EXPECT_EQ(occupancyBin(0.74), 2);
  EXPECT_EQ(occupancyBin(1.0), 3);
  const double d = M_PI / 180;
  EXPECT_EQ(bearingBin(0), 0);
  EXPECT_EQ(bearingBin(19 * d), 0);
  EXPECT_EQ(bearingBin(45 * d), 1);
  EXPECT_EQ(bearingBin(-45 * d), 2);
  EXPECT_EQ(bearingBin(120 * d), 3);
  EXPECT_EQ(bearingBin(-170 * d), 3);
  EXPECT_EQ(bearingBin(2 * M_PI + 10 * d), 0);
  EXPECT_EQ(pathObservation(3, 2, 1, 0), 3 * 64 + 2 * 16 + 4);
}

class SolvedPolicy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = testing::TempDir();
    model_path_ = dir + "path_follow_test.pomdp";
    policy_path_ = dir + "path_follow_test.alpha";
    std::remove((policy_path_ + ".key").c_str());
    {
      std::ofstream f(model_path_);
      f << pathFollowPomdp(PathFollowNoise());
    }
    PolicyCacheOptions o;
    o.beliefs = 500;
    o.time_limit = 8;
    bool solved = false;
    policy_ = new pomdp::ValueFunction(loadOrSolvePolicy(model_path_, policy_path_, o, &solved));
    EXPECT_TRUE(solved);
    // Second call: the cache.
    loadOrSolvePolicy(model_path_, policy_path_, o, &solved);
    EXPECT_FALSE(solved);
  }
  static void TearDownTestSuite() { delete policy_; }
  static int act(bool l, bool r, bool f, int op) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(32);
    b[pathState(l, r, f, op)] = 1;
    return policy_->action(b);
  }
  static std::string model_path_, policy_path_;
  static pomdp::ValueFunction* policy_;
};
std::string SolvedPolicy::model_path_, SolvedPolicy::policy_path_;
pomdp::ValueFunction* SolvedPolicy::policy_ = nullptr;

TEST_F(SolvedPolicy, GoesForwardOnAClearPath) {
  EXPECT_EQ(act(false, false, false, 0), kForward);
  EXPECT_EQ(act(true, true, false, 0), kForward) << "a corridor: walls left and right";
}

TEST_F(SolvedPolicy, TurnsAwayFromAFrontObstacle) {
  EXPECT_NE(act(false, false, true, 0), kForward);
  EXPECT_EQ(act(true, false, true, 0), kRotateRight) << "blocked left and front";
  EXPECT_EQ(act(false, true, true, 0), kRotateLeft) << "blocked right and front";
}

TEST_F(SolvedPolicy, TurnsTowardTheWaypoint) {
  EXPECT_EQ(act(false, false, false, 1), kRotateLeft) << "waypoint to the left";
  EXPECT_EQ(act(false, false, false, 2), kRotateRight) << "waypoint to the right";
  EXPECT_NE(act(false, false, false, 3), kForward) << "waypoint behind";
}

TEST_F(SolvedPolicy, BeliefTrackingFromObservations) {
  PathFollowPomdp pf(pomdp::parsePomdp(pathFollowPomdp(PathFollowNoise()), "m"), *policy_);
  // Clear view, waypoint ahead: forward.
  int a = -1;
  for (int k = 0; k < 3; ++k) a = pf.step(pathObservation(0, 0, 0, 0));
  EXPECT_EQ(a, kForward);
  EXPECT_LT(pf.pFront(), 0.1);
  // An obstacle fills the centre and the left window: P(F) rises, the robot turns right.
  for (int k = 0; k < 2; ++k) a = pf.step(pathObservation(3, 0, 3, 0));
  EXPECT_GT(pf.pFront(), 0.8);
  EXPECT_EQ(a, kRotateRight);
  EXPECT_NEAR(pf.belief().sum(), 1.0, 1e-9);
}

}  // namespace
}  // namespace nav
}  // namespace sigma

namespace sigma {
namespace nav {
namespace {

TEST(PathFollowPomdp, ShippedModelIsTheGeneratedOne) {
  std::ifstream f(std::string(SIGMA_SOURCE_DIR) + "/models/path_follow.pomdp");
  ASSERT_TRUE(f.good()) << "models/path_follow.pomdp missing (nav_path_follow --model ...)";
  std::ostringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), pathFollowPomdp(PathFollowNoise()))
      << "regenerate: nav_path_follow --model models/path_follow.pomdp --policy models/path_follow.alpha";
}

}  // namespace
}  // namespace nav
}  // namespace sigma
