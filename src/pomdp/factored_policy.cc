#include "pomdp/factored_policy.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace sigma {
namespace pomdp {

void writeFactoredPolicy(const std::string& path, const FactoredModel& m, dd::NodeId value,
                         dd::NodeId policy, double value_init) {
  const dd::Manager& mg = *m.mgr;
  std::vector<int> state_var(mg.numVars(), -1);
  for (size_t i = 0; i < m.vars.size(); ++i) state_var[m.vars[i].cur] = static_cast<int>(i);
  std::map<dd::NodeId, int> ids;
  std::ostringstream body;
  body.precision(17);
  // Post-order numbering (children first).
  std::vector<std::pair<dd::NodeId, bool>> stack{{value, false}, {policy, false}};
  while (!stack.empty()) {
    auto [f, expanded] = stack.back();
    stack.pop_back();
    if (ids.count(f)) continue;
    if (!mg.isLeaf(f) && !expanded) {
      if (state_var[mg.var(f)] < 0)
        throw std::invalid_argument("writeFactoredPolicy: ADD tests a non-state variable " +
                                    mg.varName(mg.var(f)));
      stack.push_back({f, true});
      for (int i = 0; i < mg.arity(mg.var(f)); ++i) stack.push_back({mg.child(f, i), false});
      continue;
    }
    const int id = static_cast<int>(ids.size());
    ids[f] = id;
    if (mg.isLeaf(f)) {
      body << id << " L " << mg.value(f) << "\n";
    } else {
      body << id << " N " << state_var[mg.var(f)];
      for (int i = 0; i < mg.arity(mg.var(f)); ++i) body << " " << ids.at(mg.child(f, i));
      body << "\n";
    }
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(tmp + ": cannot write");
    out.precision(17);
    out << "sigma_factored_policy 1\nsource " << m.source << "\nvariables " << m.vars.size()
        << "\n";
    for (const auto& v : m.vars) {
      out << v.name << " " << v.values.size();
      for (const auto& s : v.values) out << " " << s;
      out << "\n";
    }
    out << "actions " << m.actions.size();
    for (const auto& a : m.actions) out << " " << a.name;
    out << "\nvalue_init " << value_init << "\nnodes " << ids.size() << "\n"
        << body.str() << "value " << ids.at(value) << "\npolicy " << ids.at(policy) << "\n";
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot rename " + tmp);
}

double FactoredPolicyFile::lookup(int root, const std::vector<int>& values) const {
  int n = root;
  while (nodes.at(n).var >= 0) n = nodes[n].kids.at(values.at(nodes[n].var));
  return nodes[n].value;
}

FactoredPolicyFile readFactoredPolicy(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  FactoredPolicyFile p;
  std::string key, src;
  int version = 0;
  auto bad = [&](const std::string& what) {
    throw std::runtime_error(path + ": " + what);
  };
  if (!(in >> key >> version) || key != "sigma_factored_policy" || version != 1)
    bad("not a sigma_factored_policy 1 file");
  size_t n = 0;
  in >> key >> src >> key >> n;
  if (key != "variables") bad("expected 'variables'");
  for (size_t i = 0; i < n; ++i) {
    FactoredVar v;
    size_t k = 0;
    in >> v.name >> k;
    v.values.resize(k);
    for (auto& s : v.values) in >> s;
    p.vars.push_back(v);
  }
  in >> key >> n;
  if (key != "actions") bad("expected 'actions'");
  p.actions.resize(n);
  for (auto& a : p.actions) in >> a;
  in >> key >> p.value_init >> key >> n;
  if (key != "nodes") bad("expected 'nodes'");
  p.nodes.resize(n);
  for (size_t i = 0; i < n; ++i) {
    size_t id;
    std::string kind;
    in >> id >> kind;
    if (id != i) bad("node ids out of order");
    if (kind == "L") {
      in >> p.nodes[i].value;
    } else {
      in >> p.nodes[i].var;
      if (p.nodes[i].var < 0 || p.nodes[i].var >= static_cast<int>(p.vars.size()))
        bad("bad variable index");
      p.nodes[i].kids.resize(p.vars[p.nodes[i].var].values.size());
      for (auto& c : p.nodes[i].kids) {
        in >> c;
        if (c < 0 || c >= static_cast<int>(i)) bad("child id not below its parent");
      }
    }
  }
  in >> key >> p.value_root >> key >> p.policy_root;
  if (!in || key != "policy") bad("truncated file");
  return p;
}

dd::NodeId valueFromPolicyFile(FactoredModel* m, const FactoredPolicyFile& p,
                               const std::string& path) {
  if (p.vars.size() != m->vars.size())
    throw std::runtime_error(path + ": " + std::to_string(p.vars.size()) +
                             " variables, the model has " + std::to_string(m->vars.size()));
  for (size_t i = 0; i < p.vars.size(); ++i)
    if (p.vars[i].name != m->vars[i].name || p.vars[i].values != m->vars[i].values)
      throw std::runtime_error(path + ": variable " + std::to_string(i) + " is '" +
                               p.vars[i].name + "', the model's is '" + m->vars[i].name + "'");
  dd::Manager& mg = *m->mgr;
  std::vector<dd::NodeId> ids(p.nodes.size());
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    const auto& n = p.nodes[i];
    if (n.var < 0) {
      ids[i] = mg.constant(n.value);
    } else {
      std::vector<dd::NodeId> kids;
      for (int c : n.kids) kids.push_back(ids[c]);
      ids[i] = mg.node(m->vars[n.var].cur, kids);
    }
  }
  return ids.at(p.value_root);
}

}  // namespace pomdp
}  // namespace sigma
