#include "pomdp/spudd_vi.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace sigma {
namespace pomdp {

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
double maxAbs(const dd::Manager& mg, dd::NodeId f) {
  return std::max(std::fabs(mg.maxLeaf(f)), std::fabs(mg.minLeaf(f)));
}
}  // namespace

int effectiveHorizon(const FactoredModel& m, const ValueIterationOptions& o) {
  return o.horizon >= 0 ? o.horizon : m.horizon;
}

double effectiveEpsilon(const FactoredModel& m, const ValueIterationOptions& o) {
  if (o.epsilon > 0) return o.epsilon;
  return m.tolerance > 0 ? m.tolerance : 1e-3;
}

double expectOverInit(FactoredModel* m, dd::NodeId f) {
  dd::Manager& mg = *m->mgr;
  dd::NodeId p = mg.mul(m->init, f);
  for (const auto& v : m->vars) p = mg.sumOut(p, v.cur);
  return mg.value(p);
}

std::vector<dd::NodeId> spuddBackup(FactoredModel* m, dd::NodeId V, double deadline) {
  dd::Manager& mg = *m->mgr;
  const dd::NodeId Vp = mg.rename(V, m->primeMap());
  std::vector<int> next_vars;
  for (const auto& v : m->vars) next_vars.push_back(v.next);
  std::sort(next_vars.rbegin(), next_vars.rend());  // bottom-up elimination
  std::vector<dd::NodeId> Q;
  for (auto& act : m->actions) {
    // A CPT enters before its own x_i' is summed out, even when it does not test x_i'
    // (P(x_i') constant = 1/arity), or before any next variable it tests.
    std::vector<std::pair<dd::NodeId, std::vector<int>>> factors;
    for (size_t i = 0; i < act.cpt.size(); ++i) {
      factors.emplace_back(act.cpt[i], mg.support(act.cpt[i]));
      factors.back().second.push_back(m->vars[i].next);
    }
    std::vector<char> used(factors.size(), 0);
    dd::NodeId acc = Vp;
    for (int x : next_vars) {
      for (size_t f = 0; f < factors.size(); ++f) {
        if (used[f]) continue;
        const auto& sup = factors[f].second;
        if (std::find(sup.begin(), sup.end(), x) == sup.end()) continue;
        acc = mg.mul(acc, factors[f].first);
        used[f] = 1;
      }
      acc = mg.sumOut(acc, x);
      if (deadline > 0 && now() > deadline) return {};
    }
    dd::NodeId q = mg.apply(dd::Op::Sub, m->reward, act.cost);
    Q.push_back(mg.add(q, mg.scale(acc, m->discount)));
  }
  return Q;
}

SpuddSolution spuddValueIteration(FactoredModel* m, const ValueIterationOptions& opts) {
  dd::Manager& mg = *m->mgr;
  const double t0 = now();
  const int horizon = effectiveHorizon(*m, opts);
  const double eps = effectiveEpsilon(*m, opts);
  const double g = m->discount;
  if (horizon == 0 && g >= 1)
    throw std::invalid_argument(m->source + ": discount 1 needs a finite horizon");
  const double threshold = g > 0 ? eps * (1 - g) / g : HUGE_VAL;
  const int max_it = horizon > 0 ? std::min(horizon, opts.max_iterations) : opts.max_iterations;
  SpuddSolution sol;
  sol.value = mg.constant(0.0);
  sol.policy = mg.constant(0.0);
  std::vector<dd::NodeId> Q;
  const double deadline = opts.time_limit > 0 ? t0 + opts.time_limit : 0;
  for (int it = 1; it <= max_it; ++it) {
    std::vector<dd::NodeId> next = spuddBackup(m, sol.value, deadline);
    if (next.empty()) break;  // out of time: keep V_{it-1} and its policy
    Q.swap(next);
    dd::NodeId V = Q[0];
    for (size_t a = 1; a < Q.size(); ++a) V = mg.max(V, Q[a]);
    if (opts.approx_tolerance > 0) V = mg.approximate(V, opts.approx_tolerance);
    sol.bellman_error = maxAbs(mg, mg.apply(dd::Op::Sub, V, sol.value));
    sol.value = V;
    sol.iterations = it;
    if (horizon > 0) {
      sol.converged = it == horizon;
    } else if (sol.bellman_error < threshold) {
      sol.converged = true;
      break;
    }
    if (deadline > 0 && now() > deadline) break;
    if (mg.numNodes() > opts.gc_nodes) {
      std::vector<dd::NodeId*> roots = m->roots();
      roots.push_back(&sol.value);
      for (auto& q : Q) roots.push_back(&q);  // the final policy is built from the last Q
      mg.collect(roots);
    }
  }
  // The greedy policy of the last backup: the first action whose Q attains max_a Q_a.
  if (!Q.empty()) {
    dd::NodeId Vmax = Q[0];
    for (size_t a = 1; a < Q.size(); ++a) Vmax = mg.max(Vmax, Q[a]);
    dd::NodeId pol = mg.constant(0.0);
    for (int a = static_cast<int>(Q.size()) - 1; a >= 0; --a) {
      dd::NodeId is_max = mg.apply(dd::Op::GreaterEq, Q[a], Vmax);
      dd::NodeId diff = mg.apply(dd::Op::Sub, mg.constant(a), pol);
      pol = mg.add(pol, mg.mul(is_max, diff));
    }
    sol.policy = pol;
  }
  sol.seconds = now() - t0;
  sol.value_nodes = mg.size(sol.value);
  sol.policy_nodes = mg.size(sol.policy);
  sol.peak_nodes = mg.peakNodes();
  sol.value_init = expectOverInit(m, sol.value);
  return sol;
}

FlatSolution flatValueIteration(const Model& m, int horizon, double epsilon, int max_iterations,
                                double time_limit) {
  const double t0 = now();
  const double g = m.discount;
  if (horizon <= 0 && g >= 1)
    throw std::invalid_argument("flatValueIteration: discount 1 needs a finite horizon");
  const double threshold = g > 0 ? epsilon * (1 - g) / g : HUGE_VAL;
  const int max_it = horizon > 0 ? std::min(horizon, max_iterations) : max_iterations;
  FlatSolution sol;
  sol.U = Eigen::VectorXd::Zero(m.num_states);
  sol.policy.assign(m.num_states, 0);
  for (int it = 1; it <= max_it; ++it) {
    Eigen::VectorXd best = Eigen::VectorXd::Constant(m.num_states, -HUGE_VAL);
    for (int a = 0; a < m.num_actions; ++a) {
      Eigen::VectorXd q = m.R.col(a) + g * (m.T[a] * sol.U);
      for (int s = 0; s < m.num_states; ++s)
        if (q(s) > best(s)) {
          best(s) = q(s);
          sol.policy[s] = a;
        }
    }
    sol.bellman_error = (best - sol.U).cwiseAbs().maxCoeff();
    sol.U = best;
    sol.iterations = it;
    if (horizon > 0) {
      sol.converged = it == horizon;
    } else if (sol.bellman_error < threshold) {
      sol.converged = true;
      break;
    }
    if (time_limit > 0 && now() - t0 > time_limit) break;
  }
  sol.seconds = now() - t0;
  return sol;
}

}  // namespace pomdp
}  // namespace sigma
