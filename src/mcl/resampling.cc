#include "mcl/resampling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sigma {
namespace mcl {

std::vector<int> lowVarianceResample(const std::vector<double>& weights, int n,
                                     std::mt19937_64& rng) {
  std::vector<int> out;
  if (weights.empty() || n <= 0) return out;
  double total = 0;
  for (double w : weights) total += (std::isfinite(w) && w > 0) ? w : 0;
  const bool uniform = !(total > 0) || !std::isfinite(total);
  const size_t m = weights.size();
  auto w_of = [&](size_t i) {
    if (uniform) return 1.0 / m;
    const double w = weights[i];
    return (std::isfinite(w) && w > 0 ? w : 0) / total;
  };
  std::uniform_real_distribution<double> U(0.0, 1.0 / n);
  const double r = U(rng);
  double c = w_of(0);
  size_t i = 0;
  out.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double u = r + double(k) / n;
    while (u > c && i + 1 < m) c += w_of(++i);
    out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<double> normalizeLogWeights(const std::vector<double>& log_w) {
  std::vector<double> w(log_w.size(), 0.0);
  if (log_w.empty()) return w;
  double m = -std::numeric_limits<double>::infinity();
  for (double v : log_w) m = std::max(m, v);
  if (!std::isfinite(m)) {
    std::fill(w.begin(), w.end(), 1.0 / w.size());
    return w;
  }
  double s = 0;
  for (size_t i = 0; i < w.size(); ++i) s += (w[i] = std::exp(log_w[i] - m));
  for (double& v : w) v /= s;
  return w;
}

double effectiveSampleSize(const std::vector<double>& w) {
  double s = 0;
  for (double v : w) s += v * v;
  return s > 0 ? 1.0 / s : 0.0;
}

}  // namespace mcl
}  // namespace sigma
