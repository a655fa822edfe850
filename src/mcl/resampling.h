// Low-variance (systematic) resampling (Thrun, Burgard & Fox, Probabilistic Robotics, Table
// 4.4): one uniform draw r in [0, 1/n), then the particles at r + k/n of the cumulative weight.
// Unbiased (each particle is drawn w_i * n times in expectation) with minimal variance.
#pragma once
#include <random>
#include <vector>

namespace sigma {
namespace mcl {

// Returns n indices into weights (non-negative, need not be normalised; all-zero or
// non-finite sums fall back to uniform weights).
std::vector<int> lowVarianceResample(const std::vector<double>& weights, int n,
                                     std::mt19937_64& rng);
// Normalised weights from log weights (max subtracted first: underflow-safe).
std::vector<double> normalizeLogWeights(const std::vector<double>& log_w);
// Effective sample size 1 / sum w_i^2 of normalised weights.
double effectiveSampleSize(const std::vector<double>& w);

}  // namespace mcl
}  // namespace sigma
