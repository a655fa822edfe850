#include "slam/shared_landmark_map.h"

#include <gtest/gtest.h>

namespace sigma {
namespace slam {
namespace {

LandmarkEstimate est(double v) {
  LandmarkEstimate e;
  e.P = Eigen::Vector3d(v, 2 * v, 3 * v);
  e.C = Eigen::Matrix3d::Identity() * (1 + v);
  return e;
}

TEST(SharedLandmarkMap, PushGetAcrossDepths) {
  SharedLandmarkMap m;
  for (int i = 0; i < 5000; ++i) m.push_back(est(i));
  ASSERT_EQ(m.size(), 5000u);
  for (int i = 0; i < 5000; i += 37) EXPECT_DOUBLE_EQ(m.get(i).P.y(), 2.0 * i);
  EXPECT_THROW(m.get(5000), std::out_of_range);
}

TEST(SharedLandmarkMap, CopyModifyOneOthersUnchanged) {
  SharedLandmarkMap base;
  for (int i = 0; i < 1000; ++i) base.push_back(est(i));
  std::vector<SharedLandmarkMap> particles(50, base);
  particles[7].mutate(123).P.x() = -1.0;
  particles[7].push_back(est(-5));
  particles[8].set(999, est(42));
  EXPECT_DOUBLE_EQ(particles[7].get(123).P.x(), -1.0);
  EXPECT_EQ(particles[7].size(), 1001u);
  EXPECT_DOUBLE_EQ(particles[8].get(999).P.x(), 42.0);
  EXPECT_DOUBLE_EQ(particles[8].get(123).P.x(), 123.0);
  EXPECT_DOUBLE_EQ(particles[7].get(999).P.x(), 999.0);
  for (int k = 0; k < 50; ++k) {
    if (k == 7 || k == 8) continue;
    EXPECT_EQ(particles[k].size(), 1000u);
    EXPECT_DOUBLE_EQ(particles[k].get(123).P.x(), 123.0);
    EXPECT_DOUBLE_EQ(particles[k].get(999).P.x(), 999.0);
  }
  EXPECT_DOUBLE_EQ(base.get(123).P.x(), 123.0);
  // A copy of a modified map sees the modification, and writes to it stay private.
  SharedLandmarkMap c = particles[7];
  c.mutate(123).P.x() = 5.0;
  EXPECT_DOUBLE_EQ(particles[7].get(123).P.x(), -1.0);
  EXPECT_DOUBLE_EQ(c.get(123).P.x(), 5.0);
}

TEST(SharedLandmarkMap, MemoryGrowsWithChangesNotParticles) {
  SharedLandmarkMap base;
  for (int i = 0; i < 80000; ++i) base.push_back(est(i));
  const size_t one = SharedLandmarkMap::uniqueBytes({&base});
  EXPECT_GE(one, 80000 * sizeof(LandmarkEstimate));

  std::vector<SharedLandmarkMap> particles(500, base);
  std::vector<const SharedLandmarkMap*> ptrs;
  for (const auto& p : particles) ptrs.push_back(&p);
  EXPECT_EQ(SharedLandmarkMap::uniqueBytes(ptrs), one);  // 500 copies cost nothing

  // Each particle changes 10 landmarks: the extra memory is bounded by 10 paths per particle
  // (depth 5 for 80,000 ids), far below one more full copy of the map.
  for (size_t k = 0; k < particles.size(); ++k)
    for (int j = 0; j < 10; ++j) particles[k].mutate((k * 131 + j * 7919) % 80000).P.z() += 1;
  const size_t changed = SharedLandmarkMap::uniqueBytes(ptrs);
  const size_t node_bytes = SharedLandmarkMap::kFan * sizeof(LandmarkEstimate);
  EXPECT_GT(changed, one);
  EXPECT_LE(changed - one, 500u * 10u * 5u * node_bytes);
  EXPECT_LT(changed, 3 * one);  // vs 500x for deep copies

  // Doubling the particles without changes adds nothing; changes in them add memory.
  std::vector<SharedLandmarkMap> more(particles.begin(), particles.end());
  more.insert(more.end(), particles.begin(), particles.end());
  std::vector<const SharedLandmarkMap*> more_ptrs;
  for (const auto& p : more) more_ptrs.push_back(&p);
  EXPECT_EQ(SharedLandmarkMap::uniqueBytes(more_ptrs), changed);
}

}  // namespace
}  // namespace slam
}  // namespace sigma
