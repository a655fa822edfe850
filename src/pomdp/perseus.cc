#include "pomdp/perseus.h"

#include "pomdp/point_backup.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace sigma {
namespace pomdp {

Selection parseSelection(const std::string& name) {
  std::string n = name;
  for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (n == "su") return Selection::SU;
  if (n == "hm") return Selection::HM;
  if (n == "sm") return Selection::SM;
  throw std::invalid_argument("unknown selection heuristic '" + name + "' (su, hm or sm)");
}

const char* selectionName(Selection s) {
  return s == Selection::SU ? "su" : s == Selection::HM ? "hm" : "sm";
}

namespace {

// Fenwick tree over non-negative weights: point update, sample proportional to weight.
class Fenwick {
 public:
  explicit Fenwick(int n) : n_(n), t_(n + 1, 0.0), w_(n, 0.0) {}
  void set(int i, double v) {
    double d = v - w_[i];
    w_[i] = v;
    for (int k = i + 1; k <= n_; k += k & -k) t_[k] += d;
  }
  double total() const {
    double s = 0;
    for (int k = n_; k > 0; k -= k & -k) s += t_[k];
    return s;
  }
  int sample(double u) const {  // u in [0, total)
    int pos = 0, step = 1;
    while (step * 2 <= n_) step *= 2;
    for (; step; step /= 2)
      if (pos + step <= n_ && t_[pos + step] <= u) { pos += step; u -= t_[pos]; }
    return std::min(pos, n_ - 1);
  }
  double weight(int i) const { return w_[i]; }

 private:
  int n_;
  std::vector<double> t_, w_;
};

double elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

PerseusResult Perseus::operator()(const Model& m) const {
  return (*this)(m, sampleBeliefs(m, opts_.beliefs));
}

PerseusResult Perseus::operator()(const Model& m, const std::vector<SparseBelief>& B,
                                  const ValueFunction* init) const {
  if (m.discount >= 1.0) throw std::invalid_argument("Perseus: discount must be < 1");
  if (B.empty()) throw std::invalid_argument("Perseus: empty belief set");
  const auto t0 = std::chrono::steady_clock::now();
  const int nB = static_cast<int>(B.size()), nS = m.num_states;
  std::mt19937_64 rng(opts_.seed);
  PerseusResult res;

  // V_0: the smallest reward forever, min_{s,a} R(s,a) / (1 - g): a lower bound on any policy.
  const double r0 = m.R.minCoeff();
  std::vector<AlphaVector> V{{0, Eigen::VectorXd::Constant(nS, r0 / (1 - m.discount))}};
  if (init && !init->empty()) {
    if (init->numStates() != nS)
      throw std::invalid_argument("Perseus: initial value function has the wrong size");
    V = init->alphas();
  }
  std::vector<double> vn(nB, -HUGE_VAL), h(nB, 0.0), vnext(nB);
  std::vector<int> bestn(nB, 0), bestnext(nB);
  for (int i = 0; i < nB; ++i)
    for (size_t k = 0; k < V.size(); ++k) {
      double v = B[i].dot(V[k].values);
      if (v > vn[i]) { vn[i] = v; bestn[i] = static_cast<int>(k); }
    }
  const std::vector<double> v0 = vn;  // for the cumulative score
  PointBackup backup(m);
  RowMat At;
  std::vector<char> open(nB);
  bool out_of_time = false;

  auto valueB0 = [&](const std::vector<AlphaVector>& vs) {
    double best = -HUGE_VAL;
    for (const auto& a : vs) best = std::max(best, m.b0.dot(a.values));
    return best;
  };

  for (int it = 1; it <= opts_.max_iterations && !out_of_time; ++it) {
    At = PointBackup::columns(V);
    std::vector<AlphaVector> Vn;
    std::vector<int> addedOld(V.size(), -1);
    std::fill(vnext.begin(), vnext.end(), -HUGE_VAL);
    std::fill(open.begin(), open.end(), 1);
    std::vector<char> backedUp(opts_.strict_improvement ? nB : 0, 0);
    int numOpen = nB;
    // Original Perseus: b leaves B~ once V_{n+1}(b) >= V_n(b). Strict: only once V_{n+1}(b)
    // exceeds V_n(b), or b had its own backup in this stage.
    auto improved = [&](int i) {
      if (vnext[i] < vn[i]) return false;
      if (!opts_.strict_improvement || backedUp[i]) return true;
      return vnext[i] > vn[i] + 1e-10 * (1.0 + std::abs(vn[i]));
    };

    // Selection state for this stage.
    std::vector<int> pool(nB), order;
    std::iota(pool.begin(), pool.end(), 0);
    size_t hmPos = 0;
    Fenwick fw(opts_.selection == Selection::SM ? nB : 1);
    if (opts_.selection == Selection::HM) {
      order = pool;
      std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return h[x] > h[y]; });
    } else if (opts_.selection == Selection::SM) {
      double hmax = *std::max_element(h.begin(), h.end());
      double eps = hmax > 0 ? opts_.sm_epsilon * hmax : 1.0;
      for (int i = 0; i < nB; ++i) fw.set(i, std::max(h[i], 0.0) + eps);
    }
    auto select = [&]() -> int {
      switch (opts_.selection) {
        case Selection::SU:
          while (true) {
            size_t k = std::uniform_int_distribution<size_t>(0, pool.size() - 1)(rng);
            int b = pool[k];
            if (open[b]) return b;
            pool[k] = pool.back();
            pool.pop_back();
          }
        case Selection::HM:
          while (!open[order[hmPos]]) ++hmPos;
          return order[hmPos];
        case Selection::SM:
        default: {
          double tot = fw.total();
          int b = fw.sample(std::uniform_real_distribution<double>(0.0, tot)(rng));
          while (!open[b]) { fw.set(b, 0.0); b = fw.sample(std::uniform_real_distribution<double>(0.0, fw.total())(rng)); }
          return b;
        }
      }
    };
    auto addVector = [&](AlphaVector&& alpha) {
      int idx = static_cast<int>(Vn.size());
      for (int i = 0; i < nB; ++i) {
        double v = B[i].dot(alpha.values);
        if (v > vnext[i]) { vnext[i] = v; bestnext[i] = idx; }
        if (open[i] && improved(i)) {
          open[i] = 0;
          --numOpen;
          if (opts_.selection == Selection::SM) fw.set(i, 0.0);
        }
      }
      Vn.push_back(std::move(alpha));
    };

    while (numOpen > 0) {
      if (elapsed(t0) > opts_.time_limit) { out_of_time = true; break; }
      int b = select();
      AlphaVector alpha = backup(B[b], At, V);
      ++res.backups;
      if (opts_.strict_improvement) backedUp[b] = 1;
      if (B[b].dot(alpha.values) >= vn[b]) {
        addVector(std::move(alpha));
      } else {
        int old = bestn[b];
        if (addedOld[old] < 0) {
          addedOld[old] = static_cast<int>(Vn.size());
          addVector(AlphaVector(V[old]));
        } else {  // already in V_{n+1}; it gives b its old value
          if (open[b]) { open[b] = 0; --numOpen; if (opts_.selection == Selection::SM) fw.set(b, 0.0); }
        }
      }
    }
    if (out_of_time) {  // keep V_n's vectors for the points not yet improved: still a bound
      for (int i = 0; i < nB; ++i)
        if (open[i] && addedOld[bestn[i]] < 0) {
          addedOld[bestn[i]] = 1;
          addVector(AlphaVector(V[bestn[i]]));
        }
    }
    double maxGain = 0;
    for (int i = 0; i < nB; ++i) {
      const double gain = std::max(0.0, vnext[i] - vn[i]);
      h[i] = opts_.cumulative_score ? std::max(0.0, vnext[i] - v0[i]) : gain;
      maxGain = std::max(maxGain, gain);
    }
    vn = vnext;
    bestn = bestnext;
    V = std::move(Vn);
    res.iterations = it;
    double vb0 = valueB0(V);
    res.history.push_back({it, res.backups, elapsed(t0), vb0, static_cast<int>(V.size())});
    if (opts_.epsilon > 0 && maxGain <= opts_.epsilon) break;
    if (!std::isnan(opts_.target_value) && vb0 >= opts_.target_value) break;
  }
  res.seconds = elapsed(t0);
  res.value_b0 = valueB0(V);
  res.value_function = ValueFunction(std::move(V));
  return res;
}

}  // namespace pomdp
}  // namespace sigma
