#include "pomdp/spudd_vi_affine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace sigma {
namespace pomdp {

namespace {
struct AffineModel {
  std::vector<std::vector<aadd::Edge>> cpt;  // [action][state variable]
  std::vector<aadd::Edge> rc;                // [action] R - C_a
  aadd::Edge init;
  void roots(std::vector<aadd::Edge*>* out) {
    for (auto& a : cpt)
      for (auto& e : a) out->push_back(&e);
    for (auto& e : rc) out->push_back(&e);
    out->push_back(&init);
  }
};
}  // namespace

aadd::Edge roundCoefficients(aadd::Manager* am, aadd::Edge V, double step, double* max_change) {
  int k = -std::ilogb(step);
  if (std::ldexp(1.0, -k) > step) ++k;
  const double q = std::ldexp(1.0, -k), inv = std::ldexp(1.0, k);
  auto rnd = [&](double x) { return std::nearbyint(x * inv) * q; };
  // f_n rounded (an edge) and a bound on |f_n - that| (normalised units).
  std::unordered_map<aadd::NodeId, std::pair<aadd::Edge, double>> memo;
  std::function<std::pair<aadd::Edge, double>(aadd::NodeId)> rec = [&](aadd::NodeId n) {
    if (!n) return std::make_pair(aadd::Manager::constant(0), 0.0);
    auto it = memo.find(n);
    if (it != memo.end()) return it->second;
    const int v = am->var(n), ar = am->arity(v);
    std::vector<aadd::Edge> kids(ar);
    double err = 0;
    for (int i = 0; i < ar; ++i) {
      const aadd::Edge e = am->child(n, i);
      const auto sub = rec(e.n);
      const double c = rnd(e.c), b = e.n ? rnd(e.b) : 0;
      const aadd::Edge base{c, b, 0};
      kids[i] = e.n && b > 0 ? aadd::Edge{c + b * sub.first.c, b * sub.first.b, sub.first.n}
                             : base;
      if (kids[i].n == 0) kids[i].b = 0;
      err = std::max(err, std::fabs(c - e.c) + std::fabs(b - e.b) + b * sub.second);
    }
    return memo[n] = std::make_pair(am->node(v, kids), err);
  };
  if (!V.n) {
    *max_change = 0;
    return V;
  }
  const auto r = rec(V.n);
  *max_change = std::fabs(V.b) * r.second;
  const aadd::Edge& h = r.first;
  return h.n ? aadd::Edge{V.c + V.b * h.c, V.b * h.b, h.n} : aadd::Edge{V.c + V.b * h.c, 0, 0};
}

AffineSolution affineValueIteration(
    FactoredModel* m, aadd::Manager* am, const ValueIterationOptions& opts,
    const std::function<void(const AffineSolution&, double)>& progress) {
  dd::Manager& mg = *m->mgr;
  const double t0 = viSeconds();
  const int horizon = effectiveHorizon(*m, opts);
  const double eps = effectiveEpsilon(*m, opts), g = m->discount;
  if (horizon == 0 && g >= 1)
    throw std::invalid_argument(m->source + ": discount 1 needs a finite horizon");
  const double threshold = g > 0 ? eps * (1 - g) / g : HUGE_VAL;
  const int max_it = horizon > 0 ? std::min(horizon, opts.max_iterations) : opts.max_iterations;
  const double deadline = opts.time_limit > 0 ? t0 + opts.time_limit : 0;
  const Schedule sched = makeSchedule(m, opts.bottom_up, opts.shared_first);
  const size_t nA = m->actions.size(), steps = sched.order.size();
  am->setZeroRange(opts.leaf_snap);

  AffineModel am_model;
  for (const auto& act : m->actions) {
    std::vector<aadd::Edge> c;
    for (dd::NodeId p : act.cpt) c.push_back(am->fromAdd(mg, p));
    am_model.cpt.push_back(c);
    am_model.rc.push_back(am->fromAdd(mg, mg.apply(dd::Op::Sub, m->reward, act.cost)));
  }
  am_model.init = am->fromAdd(mg, m->init);

  // Prefix sharing (as in the ADD path): action a starts after step K of an earlier action b
  // when their CPTs at steps 0..K are the same ADDs.
  const PrefixPlan prefixes = planSharedPrefixes(*m, sched);
  const std::vector<long>& start = prefixes.start;
  const std::vector<char>& needed = prefixes.needed;

  AffineSolution sol;
  sol.value = opts.start_iteration > 0 ? am->fromAdd(mg, opts.start_value) : am->constant(0);
  sol.iterations = std::max(0, opts.start_iteration);
  sol.policy = am->constant(0);
  am->setNodeLimit(opts.max_nodes);
  size_t live = am->numNodes();
  std::vector<aadd::Edge> acc(nA * steps);
  aadd::Edge Vp, Vmax, policy, q;
  size_t upto = 0;  // acc[0..upto) may be live
  int phase = 0;    // 0: steps, 1: Q_a computed (q live), for the collector
  size_t cur = 0;
  auto collect = [&](bool force) {
    if (!force && am->numNodes() <= std::max(opts.gc_nodes, 2 * live)) return;
    std::vector<aadd::Edge*> roots;
    am_model.roots(&roots);
    roots.push_back(&sol.value);
    roots.push_back(&sol.policy);
    roots.push_back(&Vp);
    if (cur > 0) {
      roots.push_back(&Vmax);
      roots.push_back(&policy);
    }
    if (phase == 1) roots.push_back(&q);
    for (size_t i = 0; i < upto; ++i)
      if (needed[i] || i + 1 == upto) roots.push_back(&acc[i]);
    live = am->collect(roots);
  };
  auto budgeted = [&](const char* what, size_t a, long k, const std::function<aadd::Edge()>& op) {
    try {
      return op();
    } catch (const dd::NodeLimitExceeded&) {
      collect(true);
    }
    try {
      return op();
    } catch (const dd::NodeLimitExceeded& e) {
      throw std::runtime_error(
          m->source + ": " + e.what() + " in " + what + " of action " + m->actions[a].name +
          (k >= 0 ? " (elimination step " + std::to_string(k) + ")" : "") + " with " +
          std::to_string(live) + " nodes live after garbage collection (backup " +
          std::to_string(sol.iterations + 1) + "); raise the budget or approximate more");
    }
  };

  for (int it = sol.iterations + 1; it <= max_it; ++it) {
    bool out_of_time = false;
    // The greedy policy (a running argmax, costlier than the max itself) is built in every
    // backup of an infinite-horizon run, but only in the last one of a finite horizon.
    const bool want_policy = horizon == 0 || it == max_it || opts.time_limit > 0;
    phase = 0;
    cur = 0;
    upto = 0;
    Vp = am->rename(sol.value, m->primeMap());
    for (size_t a = 0; a < nA && !out_of_time; ++a) {
      cur = a;
      size_t k0 = 0;
      if (start[a] >= 0) {
        const size_t from = size_t(start[a]), K = from % steps;
        acc[a * steps + K] = acc[from];
        k0 = K + 1;
      }
      for (size_t k = k0; k < steps; ++k) {
        const size_t at = a * steps + k;
        upto = at;
        acc[at] = budgeted("an elimination step", a, long(k), [&] {
          const aadd::Edge in = k == 0 ? Vp : acc[at - 1];
          aadd::Edge prod = am->constant(1);
          for (size_t i : sched.factors[a][k]) prod = am->mul(prod, am_model.cpt[a][i]);
          return am->sumProduct(in, prod, sched.order[k]);
        });
        upto = at + 1;
        if (opts.trace) opts.trace(int(a), int(k), am->size(acc[at]), am->numNodes());
        if (deadline > 0 && viSeconds() > deadline) {
          out_of_time = true;
          break;
        }
        collect(false);
      }
      if (out_of_time) break;
      const size_t last = (a + 1) * steps;
      q = budgeted("Q_a", a, -1, [&] {
        return am->add(am_model.rc[a], aadd::Manager::scale(steps ? acc[last - 1] : Vp, g));
      });
      phase = 1;
      if (opts.trace) opts.trace(int(a), -1, am->size(q), am->numNodes());
      if (a == 0) {
        Vmax = q;
        policy = am->constant(0);
      } else {
        aadd::Edge new_policy;
        const aadd::Edge new_max = budgeted("max_a Q_a", a, -1, [&] {
          if (want_policy) {
            const aadd::Edge better = am->sub(am->constant(1), am->greaterEq(Vmax, q));
            new_policy =
                am->add(policy, am->mul(better, am->sub(am->constant(double(a)), policy)));
          } else {
            new_policy = policy;
          }
          return am->max(Vmax, q);
        });
        Vmax = new_max;
        policy = new_policy;
      }
      phase = 0;
    }
    if (out_of_time) break;  // keep V_{it-1} and its policy
    cur = 0;
    upto = 0;
    sol.policy = policy;
    aadd::Edge V = Vmax;
    if (opts.trace) opts.trace(-1, -2, am->size(V), am->numNodes());
    double e_n = 0;
    if (opts.approx_tolerance > 0) V = roundCoefficients(am, V, opts.approx_tolerance, &e_n);
    sol.approx_error_bound = std::fabs(g) * sol.approx_error_bound + e_n;
    sol.bellman_error = am->maxAbsDiff(V, sol.value);
    sol.value = V;
    sol.iterations = it;
    sol.value_nodes = am->size(sol.value);
    if (progress) progress(sol, viSeconds() - t0);
    if (backupEnds(it, horizon, sol.bellman_error, threshold, deadline, &sol.converged)) break;
    Vp = am->constant(0);
    collect(false);
  }
  am->setNodeLimit(0);
  sol.seconds = viSeconds() - t0;
  sol.value_nodes = am->size(sol.value);
  sol.policy_nodes = am->size(sol.policy);
  sol.peak_nodes = am->peakNodes();
  double states = 1;  // init and V test the current-state variables only
  for (const auto& v : m->vars) states *= double(v.values.size());
  sol.value_init = states * am->meanProduct(am_model.init, sol.value);
  return sol;
}

}  // namespace pomdp
}  // namespace sigma
