#include "pomdp/belief_set.h"

#include <cmath>
#include <random>
#include <unordered_set>

namespace sigma {
namespace pomdp {

SparseBelief SparseBelief::fromDense(const Eigen::VectorXd& b, double tol) {
  SparseBelief out;
  for (int s = 0; s < b.size(); ++s)
    if (b[s] > tol) {
      out.idx.push_back(s);
      out.val.push_back(b[s]);
    }
  return out;
}

Eigen::VectorXd SparseBelief::toDense(int n) const {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (size_t k = 0; k < idx.size(); ++k) b[idx[k]] = val[k];
  return b;
}

void successors(const Model& m, const Eigen::VectorXd& b, int a, std::vector<Successor>* out) {
  out->clear();
  const Eigen::VectorXd y = m.Tt[a] * b;
  std::vector<int> slot(m.num_observations, -1);
  for (int sp = 0; sp < m.num_states; ++sp) {
    if (y[sp] <= 0) continue;
    for (SpMat::InnerIterator it(m.O[a], sp); it; ++it) {
      const double w = y[sp] * it.value();
      if (w <= 0) continue;
      const int z = static_cast<int>(it.col());
      if (slot[z] < 0) {
        slot[z] = static_cast<int>(out->size());
        out->push_back({z, 0.0, {}});
      }
      Successor& s = (*out)[slot[z]];
      s.p += w;
      s.b.idx.push_back(sp);  // states visited in increasing order: stays sorted
      s.b.val.push_back(w);
    }
  }
  for (Successor& s : *out)
    for (double& v : s.b.val) v /= s.p;
}

static uint64_t beliefHash(const SparseBelief& b) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t x) { h = (h ^ x) * 1099511628211ull; };
  for (size_t k = 0; k < b.idx.size(); ++k) {
    mix(static_cast<uint64_t>(b.idx[k]));
    mix(static_cast<uint64_t>(std::llround(b.val[k] * 1e9)));
  }
  return h;
}

std::vector<SparseBelief> sampleBeliefs(const Model& m, const BeliefSamplingOptions& opts,
                                        const ValueFunction* guide) {
  std::mt19937_64 rng(opts.seed);
  std::uniform_int_distribution<int> randomAction(0, m.num_actions - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SparseBelief> out;
  std::unordered_set<uint64_t> seen;
  auto add = [&](const Eigen::VectorXd& b) {
    SparseBelief sb = SparseBelief::fromDense(b, 1e-12);
    double sum = 0;
    for (double v : sb.val) sum += v;
    for (double& v : sb.val) v /= sum;
    if (seen.insert(beliefHash(sb)).second) out.push_back(std::move(sb));
  };
  add(m.b0);
  const long long max_steps =
      opts.max_steps > 0 ? opts.max_steps : 1000LL * std::max(1, opts.num_beliefs);
  long long steps = 0;
  Eigen::VectorXd b, next;
  while (static_cast<int>(out.size()) < opts.num_beliefs && steps < max_steps) {
    b = m.b0;
    int s = m.sampleState(b, rng);
    for (int t = 0; t < opts.trajectory_length && static_cast<int>(out.size()) < opts.num_beliefs;
         ++t) {
      ++steps;
      int a = (guide && unit(rng) >= opts.epsilon) ? guide->action(b) : randomAction(rng);
      int sn = m.sampleNext(s, a, rng);
      int z = m.sampleObservation(a, sn, rng);
      if (m.updateBelief(b, a, z, &next) <= 0) break;  // numerically impossible: restart
      add(next);
      b.swap(next);
      s = sn;
    }
  }
  return out;
}

}  // namespace pomdp
}  // namespace sigma
