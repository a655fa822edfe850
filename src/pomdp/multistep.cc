#include "pomdp/multistep.h"

#include <algorithm>
#include <stdexcept>

namespace sigma {
namespace pomdp {

namespace {

// A deep copy: the derived model gets its own manager, so garbage collection in one model
// never invalidates the other's node ids.
FactoredModel copyModel(const FactoredModel& dx) {
  FactoredModel m = dx;
  m.mgr = std::make_shared<dd::Manager>(*dx.mgr);
  return m;
}

void check(const FactoredModel& dx, const MultiStepOptions& opts) {
  if (opts.max_steps.size() != dx.actions.size())
    throw std::invalid_argument(dx.source + ": multi-step: " + std::to_string(
        opts.max_steps.size()) + " durations for " + std::to_string(dx.actions.size()) +
        " actions");
  for (size_t a = 0; a < opts.max_steps.size(); ++a)
    if (opts.max_steps[a] < 1)
      throw std::invalid_argument(dx.source + ": multi-step: K of " + dx.actions[a].name +
                                  " must be >= 1");
}

int addStateVar(FactoredModel* m, const std::string& name, std::vector<std::string> values) {
  if (m->varIndex(name) >= 0) throw std::invalid_argument(m->source + ": variable " + name +
                                                          " already exists");
  FactoredVar v{name, std::move(values), -1, -1};
  v.cur = m->mgr->addVar(name, v.values.size());
  v.next = m->mgr->addVar(name + "'", v.values.size());
  m->vars.push_back(v);
  for (auto& a : m->actions) a.cpt.push_back(0);  // filled by the caller
  return static_cast<int>(m->vars.size()) - 1;
}

dd::NodeId same(dd::Manager& mg, const FactoredVar& v) {
  dd::NodeId r = mg.constant(0.0);
  for (size_t i = 0; i < v.values.size(); ++i)
    r = mg.add(r, mg.mul(mg.indicator(v.cur, i), mg.indicator(v.next, i)));
  return r;
}

// Mixes the CPTs of the first n_orig variables of action `act` with their identities, with
// effect probability beta (an ADD over current variables); fire >= 0: joint mixture via the
// ms_fire variable (index fire).
void mix(FactoredModel* m, FactoredAction* act, size_t n_orig, dd::NodeId beta, int fire) {
  dd::Manager& mg = *m->mgr;
  const dd::NodeId one = mg.constant(1.0);
  const dd::NodeId stay = mg.apply(dd::Op::Sub, one, beta);
  if (fire < 0) {
    for (size_t i = 0; i < n_orig; ++i)
      act->cpt[i] = mg.add(mg.mul(stay, same(mg, m->vars[i])), mg.mul(beta, act->cpt[i]));
    return;
  }
  const FactoredVar& f = m->vars[fire];
  const dd::NodeId yes = mg.indicator(f.next, 0), no = mg.indicator(f.next, 1);
  act->cpt[fire] = mg.add(mg.mul(beta, yes), mg.mul(stay, no));
  for (size_t i = 0; i < n_orig; ++i)
    act->cpt[i] = mg.add(mg.mul(yes, act->cpt[i]), mg.mul(no, same(mg, m->vars[i])));
}

int addFire(FactoredModel* m) {
  int fire = addStateVar(m, "ms_fire", {"yes", "no"});
  m->init = m->mgr->mul(m->init, m->mgr->indicator(m->vars[fire].cur, 1));
  return fire;
}

}  // namespace

double stepBeta(int k, int K) { return std::min(1.0, static_cast<double>(k) / K); }

FactoredModel deriveStepModel(const FactoredModel& dx, const MultiStepOptions& opts, int k) {
  check(dx, opts);
  if (k < 1) throw std::invalid_argument("deriveStepModel: k must be >= 1");
  FactoredModel m = copyModel(dx);
  const size_t n = m.vars.size();
  const int fire = opts.mixture == Mixture::Joint ? addFire(&m) : -1;
  for (size_t a = 0; a < m.actions.size(); ++a)
    mix(&m, &m.actions[a], n, m.mgr->constant(stepBeta(k, opts.max_steps[a])), fire);
  return m;
}

FactoredModel addStepCounter(const FactoredModel& dx, const MultiStepOptions& opts) {
  check(dx, opts);
  FactoredModel m = copyModel(dx);
  dd::Manager& mg = *m.mgr;
  const size_t n = m.vars.size();
  const int na = static_cast<int>(m.actions.size());
  const int kmax = *std::max_element(opts.max_steps.begin(), opts.max_steps.end());
  std::vector<std::string> last_values, k_values;
  for (const auto& a : m.actions) last_values.push_back(a.name);
  last_values.push_back("none");
  for (int k = 0; k <= kmax; ++k) k_values.push_back(std::to_string(k));
  const int last = addStateVar(&m, "ms_last", last_values);
  const int kv = addStateVar(&m, "ms_k", k_values);
  const int fire = opts.mixture == Mixture::Joint ? addFire(&m) : -1;
  const FactoredVar L = m.vars[last], K = m.vars[kv];
  m.init = mg.mul(m.init, mg.mul(mg.indicator(L.cur, na), mg.indicator(K.cur, 0)));
  for (int a = 0; a < na; ++a) {
    FactoredAction& act = m.actions[a];
    const int Ka = opts.max_steps[a];
    dd::NodeId k_cpt = mg.constant(0.0), beta = mg.constant(0.0);
    for (int l = 0; l <= na; ++l)
      for (int k = 0; k <= kmax; ++k) {
        const int k_new = l == a ? std::min(k + 1, Ka) : 1;
        dd::NodeId here = mg.mul(mg.indicator(L.cur, l), mg.indicator(K.cur, k));
        k_cpt = mg.add(k_cpt, mg.mul(here, mg.indicator(K.next, k_new)));
        beta = mg.add(beta, mg.scale(here, stepBeta(k_new, Ka)));
      }
    act.cpt[last] = mg.indicator(L.next, a);
    act.cpt[kv] = k_cpt;
    mix(&m, &act, n, beta, fire);
  }
  return m;
}

}  // namespace pomdp
}  // namespace sigma
