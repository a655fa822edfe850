#include "pomdp/perseus_rounds.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "pomdp/belief_collection.h"
#include "pomdp/hsvi.h"
#include "pomdp/point_backup.h"
#include "pomdp/upper_bound.h"

namespace sigma {
namespace pomdp {

Collection parseCollection(const std::string& name) {
  if (name == "random") return Collection::Random;
  if (name == "qmdp") return Collection::Qmdp;
  if (name == "expand") return Collection::Expand;
  throw std::invalid_argument("unknown belief collection '" + name + "' (random, qmdp, expand)");
}

const char* collectionName(Collection c) {
  return c == Collection::Random ? "random" : c == Collection::Qmdp ? "qmdp" : "expand";
}

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

ValueFunction fibPolicy(const FibResult& fib) {
  std::vector<AlphaVector> v;
  for (int a = 0; a < fib.Q.cols(); ++a) v.push_back({a, fib.Q.col(a)});
  return ValueFunction(std::move(v));
}

// Backs up B[first..] last point first (trajectories are stored in visiting order, so a
// reward found at a trajectory's end reaches its start in one sweep, as along an HSVI trial);
// adds every vector that raises V at its point. Returns the number of backups.
template <class Stop>
long long reverseSweep(const Model& m, const std::vector<SparseBelief>& B, size_t first,
                       ValueFunction* V, Stop stop) {
  std::vector<AlphaVector> vs = V->alphas();
  if (vs.empty() || first >= B.size()) return 0;
  RowMat At(m.num_states, 2 * vs.size() + 16);
  for (size_t i = 0; i < vs.size(); ++i) At.col(static_cast<int>(i)) = vs[i].values;
  PointBackup backup(m);
  long long n = 0;
  for (size_t k = B.size(); k-- > first;) {
    if (stop()) break;
    const SparseBelief& b = B[k];
    Eigen::RowVectorXd acc = Eigen::RowVectorXd::Zero(static_cast<int>(vs.size()));
    for (size_t j = 0; j < b.idx.size(); ++j)
      acc.noalias() += b.val[j] * At.row(b.idx[j]).head(static_cast<int>(vs.size()));
    AlphaVector alpha = backup(b, At, vs);
    ++n;
    if (b.dot(alpha.values) <= acc.maxCoeff() + 1e-12 * (1 + std::abs(acc.maxCoeff()))) continue;
    if (static_cast<int>(vs.size()) == At.cols()) {
      RowMat grown(m.num_states, 2 * At.cols());
      grown.leftCols(At.cols()) = At;
      At.swap(grown);
    }
    At.col(static_cast<int>(vs.size())) = alpha.values;
    vs.push_back(std::move(alpha));
  }
  *V = ValueFunction(std::move(vs));
  return n;
}

bool flat(double before, double after) { return after - before <= 1e-9 * (1 + std::abs(after)); }

}  // namespace

RoundsResult solvePerseusRounds(const Model& m, const RoundsOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  const double total = opts.perseus.time_limit;
  const double solveTime = total * (1 - opts.upper_share);
  RoundsResult res;
  FibResult fib = fastInformedBound(m, 1e-7, 5000, 0.1 * total);
  res.upper_b0 = fib.value(m.b0);
  const ValueFunction guide = fibPolicy(fib);
  auto largeGap = [&](double v) {
    return res.upper_b0 - v > opts.stall_gap * std::max({std::abs(res.upper_b0), std::abs(v), 1e-9});
  };

  PerseusOptions po = opts.perseus;
  const double scale = 1 + (m.R.maxCoeff() - m.R.minCoeff()) / (1 - m.discount);
  BeliefSamplingOptions bo = po.beliefs;
  std::vector<SparseBelief> B;
  if (opts.collection == Collection::Random) {
    B = sampleBeliefs(m, bo);
  } else if (opts.collection == Collection::Qmdp) {
    bo.epsilon = opts.explore;
    B = sampleBeliefs(m, bo, &guide);
  } else {
    bo.num_beliefs = std::max(1, po.beliefs.num_beliefs / 2);
    B = sampleBeliefs(m, bo);
    bo.epsilon = opts.explore;
    bo.seed = po.beliefs.seed + 1000003;
    appendNew(&B, sampleBeliefs(m, bo, &guide), po.beliefs.num_beliefs);
  }

  if (opts.collection != Collection::Expand) {
    // One Perseus run on the fixed set; its stages grouped into blocks for the stall check.
    po.time_limit = solveTime - since(t0);
    if (opts.target_gap > 0)
      po.target_value = std::isnan(po.target_value) ? res.upper_b0 - opts.target_gap
                                                    : std::min(po.target_value,
                                                               res.upper_b0 - opts.target_gap);
    res.perseus = Perseus(po)(m, B);
    const auto& h = res.perseus.history;
    const int k = std::max(1, opts.round_iterations);
    double before = h.empty() ? 0 : h[0].value_b0;
    for (size_t i = 0; i < h.size(); ++i) {
      const bool end = (i + 1) % k == 0 || i + 1 == h.size();
      if (!end) continue;
      const bool stalled = i + 1 > static_cast<size_t>(k) && flat(before, h[i].value_b0) &&
                           largeGap(h[i].value_b0);
      res.rounds.push_back({static_cast<int>(res.rounds.size()) + 1, h[i].iteration, h[i].backups,
                            h[i].seconds, h[i].value_b0, res.upper_b0, static_cast<int>(B.size()),
                            stalled});
      res.stalled_stages += stalled;
      before = h[i].value_b0;
    }
  } else {
    const int maxBeliefs =
        opts.max_beliefs > 0 ? opts.max_beliefs : 4 * std::max(1, po.beliefs.num_beliefs);
    // Start from the blind-policy vectors (lower bounds above min R / (1 - g)) and sweep the
    // initial set backwards once, so bound-guided trajectories that met the reward carry it.
    ValueFunction V(blindPolicyVectors(m));
    if (opts.reverse_sweep)
      res.perseus.backups += reverseSweep(m, B, 0, &V, [&] { return since(t0) >= solveTime; });
    double before = -HUGE_VAL;
    int round = 0;
    while (res.perseus.iterations < opts.perseus.max_iterations) {
      const double left = solveTime - since(t0);
      if (left <= 0) break;
      ++round;
      po.time_limit = left;
      po.max_iterations = std::min(opts.round_iterations,
                                   opts.perseus.max_iterations - res.perseus.iterations);
      po.epsilon = opts.perseus.epsilon > 0 ? opts.perseus.epsilon : 1e-10 * scale;
      po.seed = opts.perseus.seed + 7919ULL * round;
      PerseusResult r = Perseus(po)(m, B, V.empty() ? nullptr : &V);
      const bool converged = r.iterations < po.max_iterations && since(t0) < solveTime;
      for (auto h : r.history) {
        h.iteration += res.perseus.iterations;
        h.backups += res.perseus.backups;
        h.seconds = since(t0) - r.seconds + h.seconds;
        res.perseus.history.push_back(h);
      }
      res.perseus.iterations += r.iterations;
      res.perseus.backups += r.backups;
      V = r.value_function;
      const double v = r.value_b0;
      const bool stalled = round > 1 && flat(before, v) && largeGap(v);
      res.stalled_stages += stalled;
      res.rounds.push_back({round, res.perseus.iterations, res.perseus.backups, since(t0), v,
                            res.upper_b0, static_cast<int>(B.size()), stalled});
      before = std::max(before, v);
      if (opts.target_gap > 0 && res.upper_b0 - v <= opts.target_gap) break;
      if (!std::isnan(opts.perseus.target_value) && v >= opts.perseus.target_value) break;
      // Grow the set: trajectories on the current policy (epsilon-greedy; more exploration
      // after a stall), then the farthest successors of a sample of the set.
      int added = 0;
      if (static_cast<int>(B.size()) < maxBeliefs) {
        const int want = std::min(maxBeliefs - static_cast<int>(B.size()),
                                  std::max(16, static_cast<int>(B.size()) / 4));
        BeliefSamplingOptions g = po.beliefs;
        g.num_beliefs = want / 2 + 1;
        g.epsilon = stalled ? std::min(1.0, 2 * opts.explore) : opts.explore;
        g.seed = po.beliefs.seed + 104729ULL * round;
        const size_t firstNew = B.size();
        added += appendNew(&B, sampleBeliefs(m, g, &V), maxBeliefs);
        if (since(t0) < solveTime)
          added += appendNew(&B, expandFarthest(m, B, want - want / 2, g.seed + 1,
                                                1e-6, solveTime - since(t0)),
                             maxBeliefs);
        if (opts.reverse_sweep) {
          res.perseus.backups += reverseSweep(m, B, firstNew, &V, [&] {
            return since(t0) >= solveTime;
          });
        }
      }
      if (converged && added == 0) break;  // Perseus converged on a set that cannot grow
    }
    res.perseus.value_function = V;
    res.perseus.value_b0 = V.empty() ? -HUGE_VAL : V.value(m.b0);
  }
  // Tighten the upper bound (FIB is loose where information matters, e.g. Tiger) with
  // upper-bound-only HSVI trials against the final lower bound, in the time left, at most
  // upper_share of the limit; the stall flags use the better bound.
  const double left = std::min(total - since(t0), opts.upper_share * total);
  if (left > 0 && !res.perseus.value_function.empty()) {
    HsviOptions ho;
    ho.time_limit = left;
    ho.max_trials = opts.upper_trials;
    ho.initial_lower = res.perseus.value_function.alphas();
    ho.lower_backups = false;
    HsviResult hr = Hsvi(ho)(m);
    res.upper_b0 = std::min(res.upper_b0, hr.upper_b0);
    for (Round& r : res.rounds) {
      r.upper_b0 = res.upper_b0;
      if (r.stalled && !largeGap(r.value_b0)) { r.stalled = false; --res.stalled_stages; }
    }
  }
  res.beliefs = static_cast<int>(B.size());
  res.perseus.seconds = since(t0);
  res.seconds = res.perseus.seconds;
  // The lower bound can never exceed the upper one (up to rounding): keep gap >= 0 honest.
  res.gap = res.upper_b0 - res.perseus.value_b0;
  res.stalled = !res.rounds.empty() && res.rounds.back().stalled;
  return res;
}

}  // namespace pomdp
}  // namespace sigma
