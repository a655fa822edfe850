#include "mcl/resampling.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

using namespace sigma::mcl;

TEST(Resampling, KeepsCountAndIsUnbiased) {
  std::mt19937_64 rng(7);
  const std::vector<double> w = {0.5, 0.01, 0.2, 0.0, 0.09, 0.2};
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  for (int n : {1, 7, 100, 500}) {
    std::vector<double> mean(w.size(), 0);
    const int trials = 4000;
    for (int t = 0; t < trials; ++t) {
      const auto idx = lowVarianceResample(w, n, rng);
      ASSERT_EQ(static_cast<int>(idx.size()), n);
      std::vector<int> count(w.size(), 0);
      for (int i : idx) ++count[i];
      for (size_t i = 0; i < w.size(); ++i) {
        // Low variance: every particle is copied floor or ceil of n * w_i times.
        const double e = n * w[i] / total;
        EXPECT_GE(count[i], std::floor(e - 1e-9));
        EXPECT_LE(count[i], std::ceil(e + 1e-9));
        mean[i] += double(count[i]) / trials;
      }
    }
    for (size_t i = 0; i < w.size(); ++i) {
      // Unbiased: E[count_i] = n w_i (standard error < 0.5 / sqrt(trials) * ... ~ 0.008).
      EXPECT_NEAR(mean[i], n * w[i] / total, 0.03) << "n " << n << " particle " << i;
    }
    EXPECT_EQ(mean[3], 0.0);
  }
}

TEST(Resampling, DegenerateWeightsFallBackToUniform) {
  std::mt19937_64 rng(1);
  const auto idx = lowVarianceResample({0, 0, 0, 0}, 8, rng);
  ASSERT_EQ(idx.size(), 8u);
  std::vector<int> count(4, 0);
  for (int i : idx) ++count[i];
  for (int c : count) EXPECT_EQ(c, 2);
  const auto w = normalizeLogWeights({-1e6, -1e6 - std::log(3.0)});
  EXPECT_NEAR(w[0], 0.75, 1e-9);
  EXPECT_NEAR(effectiveSampleSize({0.25, 0.25, 0.25, 0.25}), 4.0, 1e-12);
}
