#include "pomdp/spudd_vi.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace sigma {
namespace pomdp {

double viSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool backupEnds(int it, int horizon, double bellman_error, double threshold, double deadline,
                bool* converged) {
  if (horizon > 0) {
    *converged = it == horizon;
  } else if (bellman_error < threshold) {
    *converged = true;
    return true;
  }
  return deadline > 0 && viSeconds() > deadline;
}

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

PrefixPlan planSharedPrefixes(const FactoredModel& m, const Schedule& sched) {
  const size_t steps = sched.order.size(), nA = m.actions.size();
  PrefixPlan pp;
  pp.needed.assign(nA * steps, 0);
  pp.start.assign(nA, -1);
  auto ids = [&](size_t act, size_t k) {
    std::vector<dd::NodeId> out;
    for (size_t i : sched.factors[act][k]) out.push_back(m.actions[act].cpt[i]);
    std::sort(out.begin(), out.end());
    return out;
  };
  for (size_t a = 1; a < nA; ++a) {
    long best = -1;
    size_t best_b = 0;
    for (size_t b = 0; b < a; ++b) {
      long K = -1;
      while (K + 1 < long(steps) && ids(a, K + 1) == ids(b, K + 1)) ++K;
      if (K > best) {
        best = K;
        best_b = b;
      }
    }
    if (best >= 0) {
      pp.start[a] = long(best_b * steps) + best;
      pp.needed[pp.start[a]] = 1;
    }
  }
  return pp;
}

Schedule makeSchedule(FactoredModel* m, bool bottom_up, bool shared_first) {
  dd::Manager& mg = *m->mgr;
  Schedule s;
  for (const auto& v : m->vars) s.order.push_back(v.next);
  std::sort(s.order.begin(), s.order.end());
  if (bottom_up) std::reverse(s.order.begin(), s.order.end());
  if (shared_first) {
    std::vector<char> shared(mg.numVars(), 1);
    for (size_t i = 0; i < m->vars.size(); ++i)
      for (const auto& act : m->actions)
        if (act.cpt[i] != m->actions[0].cpt[i]) shared[m->vars[i].next] = 0;
    std::stable_partition(s.order.begin(), s.order.end(), [&](int v) { return shared[v]; });
  }
  auto position = [&](int var) {
    return size_t(std::find(s.order.begin(), s.order.end(), var) - s.order.begin());
  };
  for (auto& act : m->actions) {
    std::vector<std::vector<size_t>> steps(s.order.size());
    std::vector<char> closed(s.order.size(), 0);
    size_t open_until = 0;  // the last step at which an entered CPT's own variable is summed
    for (size_t i = 0; i < act.cpt.size(); ++i) {
      std::vector<int> sup = mg.support(act.cpt[i]);
      sup.push_back(m->vars[i].next);
      for (size_t k = 0; k < s.order.size(); ++k)
        if (std::find(sup.begin(), sup.end(), s.order[k]) != sup.end()) {
          steps[k].push_back(i);
          break;
        }
    }
    for (size_t k = 0; k < s.order.size(); ++k) {
      for (size_t i : steps[k]) open_until = std::max(open_until, position(m->vars[i].next));
      closed[k] = open_until <= k;
    }
    s.factors.push_back(steps);
    s.closed.push_back(closed);
  }
  return s;
}

namespace {
struct Backup {
  Backup(FactoredModel* model, const Schedule& schedule, size_t gc, size_t* live_nodes)
      : m(model), sched(schedule), gc_nodes(gc), live(live_nodes) {}
  FactoredModel* m;
  const Schedule& sched;
  size_t gc_nodes;
  size_t* live;  // nodes kept by the last collection
  std::vector<dd::NodeId*> extra;
  const std::function<void(int, int, size_t, size_t)>* trace = nullptr;
  double step_tolerance = 0;
  bool grid = false, relative = false;
  double tol(dd::NodeId f) const {
    return relative ? step_tolerance * (m->mgr->maxLeaf(f) - m->mgr->minLeaf(f)) : step_tolerance;
  }

  // acc[a * steps + k] = the partial sum of action a after step k and err[.] the largest
  // change the merges made to it so far. An action whose factors at steps 0..K equal an
  // earlier action's starts from that action's step-K result (the longest such prefix), so
  // only those prefix ends, and the partial sum in hand, are kept alive (stale ids are never
  // read again).
  std::vector<dd::NodeId> acc;
  std::vector<double> err;
  std::vector<char> needed;           // acc[i] is a prefix end a later action starts from
  std::vector<long> start;            // [action] index into acc to start from, -1 = V'
  // keep_q: every Q_a is kept (spuddBackup); otherwise only the running max and argmax.
  bool keep_q = false;
  std::vector<dd::NodeId> Q;
  dd::NodeId Vmax = 0, policy = 0;    // max_a Q_a and the first action attaining it so far
  double max_err = 0;                 // bound on |Q_a - exact regression of this V|, max over a
  dd::NodeId Vp = 0;
  size_t cur = 0;                     // the action being computed
  dd::NodeId q = 0;                   // its Q_a once computed (a root while have_q)
  bool have_q = false;

  void collect(dd::NodeId* V, size_t upto, bool force) {
    dd::Manager& mg = *m->mgr;
    if (!force && mg.numNodes() <= std::max(gc_nodes, 2 * *live)) return;
    std::vector<dd::NodeId*> roots = m->roots();
    roots.insert(roots.end(), extra.begin(), extra.end());
    roots.push_back(V);
    roots.push_back(&Vp);
    if (cur > 0) {
      roots.push_back(&Vmax);
      roots.push_back(&policy);
    }
    if (have_q) roots.push_back(&q);
    for (auto& q : Q) roots.push_back(&q);
    for (size_t i = 0; i < upto; ++i)
      if (needed[i] || i + 1 == upto) roots.push_back(&acc[i]);
    *live = mg.collect(roots);
  }

  // Runs op; if it hits the manager's node budget, collects garbage and runs it once more.
  template <class Op>
  dd::NodeId budgeted(dd::NodeId* V, size_t upto, const char* what, int a, int k, Op op) {
    try {
      return op();
    } catch (const dd::NodeLimitExceeded&) {
      collect(V, upto, true);
    }
    try {
      return op();
    } catch (const dd::NodeLimitExceeded& e) {
      throw std::runtime_error(
          m->source + ": " + e.what() + " in " + what + " of action " +
          m->actions[a].name + (k >= 0 ? " (elimination step " + std::to_string(k) + ")" : "") +
          " with " + std::to_string(*live) + " nodes live after garbage collection; raise the "
          "budget or approximate more (--approx, --approx-steps)");
    }
  }

  void plan() {
    PrefixPlan pp = planSharedPrefixes(*m, sched);
    start = std::move(pp.start);
    needed = std::move(pp.needed);
  }

  bool run(dd::NodeId* V, double deadline) {
    dd::Manager& mg = *m->mgr;
    const size_t steps = sched.order.size(), nA = m->actions.size();
    Vp = mg.rename(*V, m->primeMap());
    acc.assign(nA * steps, 0);
    err.assign(nA * steps, 0.0);
    plan();
    Q.assign(keep_q ? nA : 0, 0);
    max_err = 0;
    for (size_t a = 0; a < nA; ++a) {
      cur = a;
      size_t k0 = 0;
      if (start[a] >= 0) {
        const size_t from = size_t(start[a]), K = from % steps;
        acc[a * steps + K] = acc[from];
        err[a * steps + K] = err[from];
        k0 = K + 1;
      }
      for (size_t k = k0; k < steps; ++k) {
        const size_t at = a * steps + k;
        acc[at] = budgeted(V, at, "an elimination step", int(a), int(k), [&] {
          const dd::NodeId in = k == 0 ? Vp : acc[at - 1];  // (renumbered by a collection)
          dd::NodeId prod = mg.constant(1.0);
          for (size_t i : sched.factors[a][k]) prod = mg.mul(prod, m->actions[a].cpt[i]);
          return mg.sumProduct(in, prod, sched.order[k]);
        });
        err[at] = k == 0 ? 0.0 : err[at - 1];
        if (step_tolerance > 0 && sched.closed[a][k]) {
          double e = 0;
          acc[at] = budgeted(V, at + 1, "the partial-sum merge", int(a), int(k), [&] {
            return mg.approximate(acc[at], tol(acc[at]), &e, grid);
          });
          err[at] += e;
        }
        if (trace && *trace) (*trace)(int(a), int(k), mg.size(acc[at]), mg.numNodes());
        if (deadline > 0 && viSeconds() > deadline) return false;
        collect(V, at + 1, false);
      }
      const FactoredAction& act = m->actions[a];
      const size_t last = (a + 1) * steps;
      have_q = false;
      q = budgeted(V, last, "Q_a", int(a), -1, [&] {
        dd::NodeId r = mg.apply(dd::Op::Sub, m->reward, act.cost);
        return mg.add(r, mg.scale(steps ? acc[last - 1] : Vp, m->discount));
      });
      have_q = true;
      double qe = steps ? std::fabs(m->discount) * err[last - 1] : 0.0;
      if (step_tolerance > 0) {
        double e = 0;
        q = budgeted(V, last, "the Q_a merge", int(a), -1,
                     [&] { return mg.approximate(q, tol(q), &e, grid); });
        qe += e;
      }
      max_err = std::max(max_err, qe);
      if (trace && *trace) (*trace)(int(a), -1, mg.size(q), mg.numNodes());
      if (keep_q) Q[a] = q;
      // Running max and argmax (strictly better replaces: ties go to the first action).
      if (a == 0) {
        Vmax = q;
        policy = mg.constant(0.0);
      } else {
        dd::NodeId new_policy = 0;
        const dd::NodeId new_max = budgeted(V, last, "max_a Q_a", int(a), -1, [&] {
          const dd::NodeId better =
              mg.apply(dd::Op::Sub, mg.constant(1.0), mg.apply(dd::Op::GreaterEq, Vmax, q));
          const dd::NodeId diff = mg.apply(dd::Op::Sub, mg.constant(double(a)), policy);
          new_policy = mg.add(policy, mg.mul(better, diff));
          return mg.max(Vmax, q);
        });
        Vmax = new_max;
        policy = new_policy;
      }
    }
    return true;
  }
};
}  // namespace

std::vector<dd::NodeId> spuddBackup(FactoredModel* m, dd::NodeId V, double deadline) {
  Schedule sched = makeSchedule(m, false);
  size_t live = 0;
  Backup b{m, sched, SIZE_MAX, &live};
  b.keep_q = true;
  if (!b.run(&V, deadline)) return {};
  return b.Q;
}

SpuddSolution spuddValueIteration(FactoredModel* m, const ValueIterationOptions& opts) {
  dd::Manager& mg = *m->mgr;
  const double t0 = viSeconds();
  const int horizon = effectiveHorizon(*m, opts);
  const double eps = effectiveEpsilon(*m, opts);
  const double g = m->discount;
  if (horizon == 0 && g >= 1)
    throw std::invalid_argument(m->source + ": discount 1 needs a finite horizon");
  const double threshold = g > 0 ? eps * (1 - g) / g : HUGE_VAL;
  const int max_it = horizon > 0 ? std::min(horizon, opts.max_iterations) : opts.max_iterations;
  SpuddSolution sol;
  sol.value = opts.start_iteration > 0 ? opts.start_value : mg.constant(0.0);
  sol.iterations = std::max(0, opts.start_iteration);
  sol.policy = mg.constant(0.0);
  const double deadline = opts.time_limit > 0 ? t0 + opts.time_limit : 0;
  const Schedule sched = makeSchedule(m, opts.bottom_up, opts.shared_first);
  const double old_snap = mg.leafSnap();
  mg.setLeafSnap(opts.leaf_snap);
  const size_t old_limit = mg.nodeLimit();
  mg.setNodeLimit(opts.max_nodes);
  size_t live = mg.numNodes();
  auto collectAll = [&]() {
    std::vector<dd::NodeId*> roots = m->roots();
    roots.push_back(&sol.value);
    roots.push_back(&sol.policy);  // the greedy policy of the last complete backup
    live = mg.collect(roots);
  };
  try {
    for (int it = sol.iterations + 1; it <= max_it; ++it) {
      Backup b{m, sched, opts.gc_nodes, &live};
      b.trace = &opts.trace;
      b.step_tolerance = opts.approx_step_tolerance;
      b.grid = opts.approx_grid;
      b.relative = opts.approx_relative;
      b.extra.push_back(&sol.policy);
      if (!b.run(&sol.value, deadline)) break;  // out of time: keep V_{it-1} and its policy
      // The greedy policy of this backup: the first action whose Q_a attains max_a Q_a.
      sol.policy = b.policy;
      dd::NodeId V = b.Vmax;
      double e_n = b.max_err;  // the error this backup adds (max over actions, plus V's merge)
      if (opts.trace) opts.trace(-1, -2, mg.size(V), mg.numNodes());
      if (opts.approx_tolerance > 0) {
        double e = 0;
        const double t = opts.approx_relative
                             ? opts.approx_tolerance * (mg.maxLeaf(V) - mg.minLeaf(V))
                             : opts.approx_tolerance;
        V = mg.approximate(V, t, &e, opts.approx_grid);
        e_n += e;
      }
      sol.approx_error_bound = std::fabs(g) * sol.approx_error_bound + e_n;
      sol.bellman_error = mg.maxAbsDiff(V, sol.value);
      sol.value = V;
      sol.iterations = it;
      sol.value_nodes = mg.size(sol.value);
      if (opts.progress) opts.progress(sol, viSeconds() - t0);
      if (backupEnds(it, horizon, sol.bellman_error, threshold, deadline, &sol.converged)) break;
      if (mg.numNodes() > std::max(opts.gc_nodes, 2 * live)) collectAll();
    }
  } catch (const dd::NodeLimitExceeded& e) {
    mg.setNodeLimit(old_limit);
    throw std::runtime_error(m->source + ": " + e.what() + " in backup " +
                             std::to_string(sol.iterations + 1) +
                             "; raise the budget or approximate more");
  } catch (...) {
    mg.setNodeLimit(old_limit);
    throw;
  }
  mg.setNodeLimit(old_limit);
  mg.setLeafSnap(old_snap);
  sol.seconds = viSeconds() - t0;
  sol.value_nodes = mg.size(sol.value);
  sol.policy_nodes = mg.size(sol.policy);
  sol.peak_nodes = mg.peakNodes();
  sol.value_init = expectOverInit(m, sol.value);
  return sol;
}

FlatSolution flatValueIteration(const Model& m, int horizon, double epsilon, int max_iterations,
                                double time_limit) {
  const double t0 = viSeconds();
  const double g = m.discount;
  if (horizon <= 0 && g >= 1)
    throw std::invalid_argument("flatValueIteration: discount 1 needs a finite horizon");
  const double threshold = g > 0 ? epsilon * (1 - g) / g : HUGE_VAL;
  const int max_it = horizon > 0 ? std::min(horizon, max_iterations) : max_iterations;
  FlatSolution sol;
  sol.U = Eigen::VectorXd::Zero(m.num_states);
  sol.policy.assign(m.num_states, 0);
  for (int it = sol.iterations + 1; it <= max_it; ++it) {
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
    if (time_limit > 0 && viSeconds() - t0 > time_limit) break;
  }
  sol.seconds = viSeconds() - t0;
  return sol;
}

}  // namespace pomdp
}  // namespace sigma
