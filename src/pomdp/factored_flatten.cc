#include "pomdp/factored_flatten.h"

#include <functional>
#include <stdexcept>

namespace sigma {
namespace pomdp {

namespace {

// Largest dd variable a factor reads, as a position in `order` (the order the DFS assigns).
int readyDepth(const dd::Manager& mg, dd::NodeId f, const std::vector<int>& position) {
  int d = -1;
  for (int v : mg.support(f))
    if (position[v] >= 0) d = std::max(d, position[v]);
  return d;
}

// Enumerates the joint assignments of the dd variables `order` (given values of the others in
// `assign`) with weight prod factors; calls emit(index, weight) for nonzero weights. The index
// is mixed radix over `order`, first most significant.
void enumerateProduct(const dd::Manager& mg, const std::vector<dd::NodeId>& factors,
                      const std::vector<int>& order, const std::vector<std::vector<int>>& at_depth,
                      const std::vector<int>& early, std::vector<int>* assign,
                      const std::function<void(long long, double)>& emit) {
  double w0 = 1.0;
  for (int f : early) w0 *= mg.evaluate(factors[f], *assign);
  if (w0 == 0.0) return;
  std::function<void(size_t, long long, double)> rec = [&](size_t d, long long idx, double w) {
    if (d == order.size()) {
      emit(idx, w);
      return;
    }
    const int v = order[d];
    for (int k = 0; k < mg.arity(v); ++k) {
      (*assign)[v] = k;
      double wk = w;
      for (int f : at_depth[d]) {
        wk *= mg.evaluate(factors[f], *assign);
        if (wk == 0.0) break;
      }
      if (wk != 0.0) rec(d + 1, idx * mg.arity(v) + k, wk);
    }
    (*assign)[v] = -1;
  };
  rec(0, 0, w0);
}

struct ProductPlan {
  std::vector<std::vector<int>> at_depth;
  std::vector<int> early;
};

ProductPlan plan(const dd::Manager& mg, const std::vector<dd::NodeId>& factors,
                 const std::vector<int>& order) {
  std::vector<int> position(mg.numVars(), -1);
  for (size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  ProductPlan p;
  p.at_depth.resize(order.size());
  for (size_t f = 0; f < factors.size(); ++f) {
    int d = readyDepth(mg, factors[f], position);
    (d < 0 ? p.early : p.at_depth[d]).push_back(static_cast<int>(f));
  }
  return p;
}

}  // namespace

std::vector<int> stateValues(const FactoredModel& fm, long long s) {
  std::vector<int> vals(fm.vars.size());
  for (int i = static_cast<int>(fm.vars.size()) - 1; i >= 0; --i) {
    const int ar = static_cast<int>(fm.vars[i].values.size());
    vals[i] = static_cast<int>(s % ar);
    s /= ar;
  }
  return vals;
}

std::vector<int> stateAssignment(const FactoredModel& fm, long long s) {
  std::vector<int> a(fm.mgr->numVars(), -1);
  std::vector<int> vals = stateValues(fm, s);
  for (size_t i = 0; i < vals.size(); ++i) a[fm.vars[i].cur] = vals[i];
  return a;
}

long long stateIndex(const FactoredModel& fm, const std::vector<int>& values) {
  long long s = 0;
  for (size_t i = 0; i < fm.vars.size(); ++i) s = s * fm.vars[i].values.size() + values.at(i);
  return s;
}

int observationIndex(const FactoredModel& fm, const std::vector<int>& values) {
  long long z = 0;
  for (size_t i = 0; i < fm.obs.size(); ++i) z = z * fm.obs[i].values.size() + values.at(i);
  return static_cast<int>(z);
}

dd::NodeId addFromTable(const FactoredModel& fm, const std::vector<double>& f) {
  dd::Manager& mg = *fm.mgr;
  std::function<dd::NodeId(size_t, long long)> rec = [&](size_t i, long long prefix) {
    if (i == fm.vars.size()) return mg.constant(f.at(prefix));
    std::vector<dd::NodeId> kids(fm.vars[i].values.size());
    for (size_t k = 0; k < kids.size(); ++k)
      kids[k] = rec(i + 1, prefix * kids.size() + k);
    // Any dd order (VarOrder): sum_k [x_i = k] kids[k].
    dd::NodeId r = mg.constant(0.0);
    for (size_t k = 0; k < kids.size(); ++k)
      r = mg.add(r, mg.mul(mg.indicator(fm.vars[i].cur, static_cast<int>(k)), kids[k]));
    return r;
  };
  return rec(0, 0);
}

Model flatten(const FactoredModel& fm, const FlattenOptions& opts) {
  const dd::Manager& mg = *fm.mgr;
  const double ns_d = fm.numStates();
  if (ns_d > opts.max_states)
    throw std::length_error(fm.source + ": " + std::to_string(ns_d) +
                            " states is more than the flattening limit " +
                            std::to_string(opts.max_states));
  double nz_d = 1;
  for (const auto& o : fm.obs) nz_d *= o.values.size();
  const int ns = static_cast<int>(ns_d), nz = static_cast<int>(nz_d);
  Model m;
  m.num_states = ns;
  m.num_actions = static_cast<int>(fm.actions.size());
  m.num_observations = nz;
  m.discount = opts.discount_override > 0 ? opts.discount_override : fm.discount;
  for (int s = 0; s < ns; ++s) {
    std::string name;
    std::vector<int> v = stateValues(fm, s);
    for (size_t i = 0; i < v.size(); ++i) name += (i ? "." : "") + fm.vars[i].values[v[i]];
    m.state_names.push_back(name);
  }
  for (const auto& a : fm.actions) m.action_names.push_back(a.name);
  for (int z = 0; z < nz; ++z) {
    std::string name;
    long long rest = z;
    for (int j = static_cast<int>(fm.obs.size()) - 1; j >= 0; --j) {
      const int ar = static_cast<int>(fm.obs[j].values.size());
      name = fm.obs[j].values[rest % ar] + (name.empty() ? "" : "." + name);
      rest /= ar;
    }
    m.observation_names.push_back(nz == 1 && fm.obs.empty() ? "none" : name);
  }
  std::vector<int> next_order, obs_order;
  for (const auto& v : fm.vars) next_order.push_back(v.next);
  for (const auto& o : fm.obs) obs_order.push_back(o.next);

  m.R.resize(ns, m.num_actions);
  for (int a = 0; a < m.num_actions; ++a) {
    const FactoredAction& act = fm.actions[a];
    ProductPlan tp = plan(mg, act.cpt, next_order);
    ProductPlan op = plan(mg, act.obs, obs_order);
    std::vector<Eigen::Triplet<double>> t_trip, o_trip;
    for (int s = 0; s < ns; ++s) {
      std::vector<int> assign = stateAssignment(fm, s);
      m.R(s, a) = mg.evaluate(fm.reward, assign) - mg.evaluate(act.cost, assign);
      enumerateProduct(mg, act.cpt, next_order, tp.at_depth, tp.early, &assign,
                       [&](long long sn, double w) {
                         t_trip.emplace_back(s, static_cast<int>(sn), w);
                       });
      if (static_cast<double>(t_trip.size()) * m.num_actions > opts.max_entries)
        throw std::length_error(fm.source + ": flattened T would exceed " +
                                std::to_string(opts.max_entries) + " entries");
    }
    if (fm.obs.empty()) {
      for (int s = 0; s < ns; ++s) o_trip.emplace_back(s, 0, 1.0);
    } else {
      for (int sn = 0; sn < ns; ++sn) {
        std::vector<int> assign(mg.numVars(), -1);
        std::vector<int> v = stateValues(fm, sn);
        for (size_t i = 0; i < v.size(); ++i) assign[fm.vars[i].next] = v[i];
        enumerateProduct(mg, act.obs, obs_order, op.at_depth, op.early, &assign,
                         [&](long long z, double w) {
                           o_trip.emplace_back(sn, static_cast<int>(z), w);
                         });
        if (static_cast<double>(o_trip.size() + t_trip.size()) * m.num_actions >
            opts.max_entries)
          throw std::length_error(fm.source + ": flattened T and O would exceed " +
                                  std::to_string(opts.max_entries) + " entries");
      }
    }
    SpMat T(ns, ns), O(ns, nz);
    T.setFromTriplets(t_trip.begin(), t_trip.end());
    O.setFromTriplets(o_trip.begin(), o_trip.end());
    m.T.push_back(std::move(T));
    m.O.push_back(std::move(O));
  }
  m.b0.resize(ns);
  for (int s = 0; s < ns; ++s) m.b0(s) = mg.evaluate(fm.init, stateAssignment(fm, s));
  m.b0 /= m.b0.sum();
  m.finalize();
  return m;
}

}  // namespace pomdp
}  // namespace sigma
