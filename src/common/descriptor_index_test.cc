#include <gtest/gtest.h>

#include <random>

#include "common/descriptor_index.h"

namespace sigma {
namespace {

std::vector<Descriptor> randomDescriptors(int n, std::mt19937* rng) {
  std::uniform_int_distribution<int> u(0, 255);
  std::vector<Descriptor> d(n);
  for (auto& x : d)
    for (auto& b : x) b = static_cast<uint8_t>(u(*rng));
  return d;
}

std::vector<Descriptor> perturbed(const std::vector<Descriptor>& d, int amp, std::mt19937* rng) {
  std::uniform_int_distribution<int> u(-amp, amp);
  auto out = d;
  for (auto& x : out)
    for (auto& b : x) b = static_cast<uint8_t>(std::min(255, std::max(0, b + u(*rng))));
  return out;
}

// Both search paths (exhaustive, kd-tree) find the true partner of noisy copies, reject
// queries that have no partner with the ratio test, and are repeatable.
void checkRecovery(int n_train, const DescriptorIndexParams& params, double min_recall) {
  std::mt19937 rng(7);
  const auto train = randomDescriptors(n_train, &rng);
  std::vector<Descriptor> queries(train.begin(), train.begin() + 200);
  queries = perturbed(queries, 10, &rng);
  const auto strangers = randomDescriptors(100, &rng);
  queries.insert(queries.end(), strangers.begin(), strangers.end());

  DescriptorIndex index(params);
  index.build(train);
  ASSERT_EQ(index.size(), static_cast<size_t>(n_train));
  const auto matches = index.match(queries, 0.8f);
  int correct = 0, wrong = 0;
  for (const auto& m : matches) {
    if (m.query < 200 && m.train == m.query) ++correct;
    else ++wrong;
    EXPECT_LE(m.distance, m.second_distance);
  }
  EXPECT_GE(correct, min_recall * 200) << "train size " << n_train;
  EXPECT_EQ(wrong, 0) << "train size " << n_train;

  DescriptorIndex again(params);
  again.build(train);
  const auto matches2 = again.match(queries, 0.8f);
  ASSERT_EQ(matches.size(), matches2.size());
  for (size_t i = 0; i < matches.size(); ++i) EXPECT_EQ(matches[i].train, matches2[i].train);
}

TEST(DescriptorIndex, ExhaustiveFindsPartners) { checkRecovery(500, {}, 1.0); }

TEST(DescriptorIndex, KdTreeFindsPartners) {
  DescriptorIndexParams p;
  p.brute_force_below = 100;
  checkRecovery(20000, p, 0.9);
}

TEST(DescriptorIndex, KnnIsSortedAndMutualBestFilters) {
  std::mt19937 rng(3);
  const auto train = randomDescriptors(50, &rng);
  // Two queries close to the same train descriptor: only the closer one is mutual.
  std::vector<Descriptor> queries = {train[5], train[5]};
  queries[1][0] = static_cast<uint8_t>(queries[1][0] ^ 0x40);
  DescriptorIndex index;
  index.build(train);
  const auto knn = index.knn(queries, 3);
  ASSERT_EQ(knn[0].size(), 3u);
  EXPECT_EQ(knn[0][0].train, 5);
  EXPECT_FLOAT_EQ(knn[0][0].distance, 0.0f);
  EXPECT_LE(knn[0][1].distance, knn[0][2].distance);
  DescriptorIndex reverse;
  reverse.build(queries);
  const auto mutual = mutualBest(index.match(queries, 0.9f), reverse, train);
  ASSERT_EQ(mutual.size(), 1u);
  EXPECT_EQ(mutual[0].query, 0);
}

}  // namespace
}  // namespace sigma
