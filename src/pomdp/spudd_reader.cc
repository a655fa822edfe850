#include "pomdp/spudd_reader.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "pomdp/pomdp_reader.h"  // ParseError
#include "pomdp/text_tokens.h"

namespace sigma {
namespace pomdp {

namespace {

bool isNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(*v);
}

bool isSymbol(const std::string& s) { return s == "(" || s == ")" || s == "[" || s == "]"; }

class Parser {
 public:
  Parser(const std::string& text, const std::string& source, std::vector<size_t> dd_order = {})
      : toks_(tokenize(text, "()[]", "//")), source_(source), dd_order_(std::move(dd_order)) {
    m_.source = source;
    m_.mgr = std::make_shared<dd::Manager>();
  }

  FactoredModel run() {
    bool have_discount = false;
    while (pos_ < toks_.size()) {
      const Token& t = toks_[pos_];
      if (t.text == "(" && pos_ + 1 < toks_.size() &&
          (toks_[pos_ + 1].text == "variables" || toks_[pos_ + 1].text == "observations")) {
        pos_ += 2;
        parseVarList(toks_[pos_ - 1].text == "observations", t.line);
      } else if (t.text == "variables") {
        ++pos_;
        parseBinaryVars(t.line);
      } else if (t.text == "dd") {
        ++pos_;
        requireVars(t);
        const Token& name = word("a dd name");
        if (dds_.count(name.text)) fail(name, "dd '" + name.text + "' defined twice");
        dd::NodeId f = parseDD(0);
        expect("enddd");
        dds_[name.text] = f;
      } else if (t.text == "action") {
        ++pos_;
        requireVars(t);
        parseAction();
      } else if (t.text == "reward") {
        ++pos_;
        requireVars(t);
        if (have_reward_) fail(t, "reward given twice");
        have_reward_ = true;
        m_.reward = parseDD(0);
        checkSupport(m_.reward, false, -1, -1, t, "reward");
      } else if (t.text == "init") {
        ++pos_;
        requireVars(t);
        if (m_.has_init) fail(t, "init given twice");
        m_.has_init = true;
        m_.init = parseDD(0);
        checkSupport(m_.init, false, -1, -1, t, "init");
        if (m_.mgr->minLeaf(m_.init) < 0) fail(t, "init has a negative probability");
        double total = sumAll(m_.init);
        if (!(total > 0)) fail(t, "init sums to 0");
        m_.init = m_.mgr->scale(m_.init, 1.0 / total);
      } else if (t.text == "discount") {
        ++pos_;
        m_.discount = number("a discount");
        if (!(m_.discount > 0 && m_.discount <= 1)) fail(t, "discount must be in (0, 1]");
        have_discount = true;
      } else if (t.text == "tolerance") {
        ++pos_;
        m_.tolerance = number("a tolerance");
        if (!(m_.tolerance > 0)) fail(t, "tolerance must be > 0");
      } else if (t.text == "horizon") {
        ++pos_;
        double h = number("a horizon");
        if (!(h >= 1 && h <= 1e7 && h == std::floor(h))) fail(t, "horizon must be an integer >= 1");
        m_.horizon = static_cast<int>(h);
      } else if (t.text == "unnormalised" || t.text == "unnormalized") {
        ++pos_;
        unnormalised_ = true;
      } else {
        fail(t, "unexpected '" + t.text + "' (expected variables, observations, dd, action, "
                "reward, init, discount, tolerance or horizon)");
      }
    }
    const int end_line = toks_.empty() ? 1 : toks_.back().line;
    if (m_.vars.empty()) failAt(end_line, "no variables declared");
    if (m_.actions.empty()) failAt(end_line, "no actions");
    if (!have_discount) failAt(end_line, "no discount");
    if (m_.discount >= 1 && m_.horizon == 0)
      failAt(end_line, "discount 1 needs a horizon");
    if (!have_reward_) m_.reward = m_.mgr->constant(0.0);
    if (!m_.has_init) {
      m_.init = m_.mgr->constant(1.0);
      for (const auto& v : m_.vars) m_.init = m_.mgr->scale(m_.init, 1.0 / v.values.size());
    }
    return std::move(m_);
  }

 private:
  [[noreturn]] void failAt(int line, const std::string& what) {
    std::ostringstream s;
    s << source_ << ":" << line << ": " << what;
    throw ParseError(s.str(), line, "");
  }
  [[noreturn]] void fail(const Token& t, const std::string& what) { failAt(t.line, what); }
  const Token& peek(size_t k = 0) {
    if (pos_ + k >= toks_.size())
      failAt(toks_.empty() ? 1 : toks_.back().line, "unexpected end of file");
    return toks_[pos_ + k];
  }
  const Token& next() {
    const Token& t = peek();
    ++pos_;
    return t;
  }
  void expect(const std::string& s) {
    const Token& t = next();
    if (t.text != s) fail(t, "expected '" + s + "', got '" + t.text + "'");
  }
  const Token& word(const std::string& what) {
    const Token& t = next();
    if (isSymbol(t.text)) fail(t, "expected " + what + ", got '" + t.text + "'");
    return t;
  }
  double number(const std::string& what) {
    const Token& t = next();
    double v;
    if (!isNumber(t.text, &v)) fail(t, "expected " + what + " (a number), got '" + t.text + "'");
    return v;
  }
  void requireVars(const Token& t) {
    if (m_.vars.empty()) fail(t, "'" + t.text + "' before the variables are declared");
    if (!vars_created_) createDdVars();
  }
  void addVar(bool observation, const Token& name, std::vector<std::string> values) {
    if (vars_created_) fail(name, "variables must be declared before any dd, action or reward");
    if (names_.count(name.text)) fail(name, "variable '" + name.text + "' declared twice");
    if (values.empty()) fail(name, "variable '" + name.text + "' has no values");
    for (size_t i = 0; i < values.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (values[i] == values[j])
          fail(name, "variable '" + name.text + "': value '" + values[i] + "' listed twice");
    names_[name.text] = 1;
    (observation ? m_.obs : m_.vars).push_back(FactoredVar{name.text, std::move(values), -1, -1});
  }
  void parseVarList(bool observation, int line) {
    while (peek().text != ")") {
      expect("(");
      const Token& name = word("a variable name");
      std::vector<std::string> values;
      while (peek().text != ")") values.push_back(word("a value name").text);
      ++pos_;
      addVar(observation, name, values);
    }
    ++pos_;
    if ((observation ? m_.obs : m_.vars).empty())
      failAt(line, observation ? "empty observations list" : "empty variables list");
  }
  void parseBinaryVars(int line) {
    expect("(");
    while (peek().text != ")") addVar(false, word("a variable name"), {"true", "false"});
    ++pos_;
    if (m_.vars.empty()) failAt(line, "empty variables list");
    m_.binary_dialect = true;
  }
  void createDdVars() {
    vars_created_ = true;
    std::vector<size_t> order = dd_order_;
    if (order.size() != m_.vars.size()) {
      order.clear();
      for (size_t i = 0; i < m_.vars.size(); ++i) order.push_back(i);
    }
    for (size_t i : order) {
      FactoredVar& v = m_.vars[i];
      v.cur = m_.mgr->addVar(v.name, v.values.size());
      v.next = m_.mgr->addVar(v.name + "'", v.values.size());
    }
    for (auto& o : m_.obs) o.next = m_.mgr->addVar(o.name + "'", o.values.size());
  }

  // dd variable for a name in a tree: x, x', o' (or o); -1 if unknown.
  int ddVar(const std::string& name, const FactoredVar** var) {
    bool primed = !name.empty() && name.back() == '\'';
    std::string base = primed ? name.substr(0, name.size() - 1) : name;
    for (const auto& v : m_.vars)
      if (v.name == base) { *var = &v; return primed ? v.next : v.cur; }
    for (const auto& o : m_.obs)
      if (o.name == base) { *var = &o; return o.next; }
    return -1;
  }
  static int valueIndex(const FactoredVar& v, const std::string& value) {
    for (size_t i = 0; i < v.values.size(); ++i)
      if (v.values[i] == value) return static_cast<int>(i);
    return -1;
  }

  dd::NodeId reference(const Token& t) {
    auto it = dds_.find(t.text);
    if (it != dds_.end()) return it->second;
    dd::Manager& mg = *m_.mgr;
    if (t.text.rfind("SAME", 0) == 0) {
      for (const auto& v : m_.vars)
        if (v.name == t.text.substr(4)) {
          dd::NodeId r = mg.constant(0.0);
          for (size_t i = 0; i < v.values.size(); ++i)
            r = mg.add(r, mg.mul(mg.indicator(v.cur, i), mg.indicator(v.next, i)));
          return r;
        }
    }
    const FactoredVar* best = nullptr;
    int best_value = -1;
    for (const auto* list : {&m_.vars, &m_.obs})
      for (const auto& v : *list)
        if (t.text.size() > v.name.size() && t.text.compare(0, v.name.size(), v.name) == 0 &&
            (!best || v.name.size() > best->name.size())) {
          int k = valueIndex(v, t.text.substr(v.name.size()));
          if (k >= 0) { best = &v; best_value = k; }
        }
    if (best) return mg.indicator(best->next, best_value);
    fail(t, "unknown dd '" + t.text + "' (not a dd, SAMEx or x<value>)");
  }

  dd::NodeId parseDD(int depth) {
    if (depth > 400) fail(peek(), "decision diagram nested too deeply");
    dd::Manager& mg = *m_.mgr;
    const Token& open = next();
    if (open.text == "[") {
      const Token& op = word("'+' or '*'");
      if (op.text != "+" && op.text != "*")
        fail(op, "unknown operator '" + op.text + "' (expected + or *)");
      const bool sum = op.text == "+";
      dd::NodeId r = mg.constant(sum ? 0.0 : 1.0);
      int n = 0;
      while (peek().text != "]") {
        dd::NodeId f = parseDD(depth + 1);
        r = sum ? mg.add(r, f) : mg.mul(r, f);
        ++n;
      }
      ++pos_;
      if (n == 0) fail(op, "'[" + op.text + "' with no operands");
      return r;
    }
    if (open.text != "(") fail(open, "expected '(' or '[', got '" + open.text + "'");
    const Token& head = word("a number, a name or a variable");
    double v;
    if (isNumber(head.text, &v)) {
      expect(")");
      return mg.constant(v);
    }
    if (peek().text == ")") {
      ++pos_;
      return reference(head);
    }
    const FactoredVar* var = nullptr;
    const int dv = ddVar(head.text, &var);
    if (dv < 0) fail(head, "unknown variable '" + head.text + "'");
    const int arity = static_cast<int>(var->values.size());
    std::vector<dd::NodeId> kids(arity);
    std::vector<char> given(arity, 0);
    if (peek().text == "(" && valueIndex(*var, peek(1).text) >= 0) {
      while (peek().text == "(") {
        ++pos_;
        const Token& val = word("a value of " + var->name);
        int k = valueIndex(*var, val.text);
        if (k < 0) fail(val, "'" + val.text + "' is not a value of " + var->name);
        if (given[k]) fail(val, "value '" + val.text + "' of " + var->name + " given twice");
        kids[k] = parseDD(depth + 1);
        given[k] = 1;
        expect(")");
      }
      for (int k = 0; k < arity; ++k)
        if (!given[k]) fail(head, "variable " + head.text + ": no branch for '" +
                                  var->values[k] + "'");
    } else {
      for (int k = 0; k < arity; ++k) {
        if (peek().text == ")")
          fail(peek(), "variable " + head.text + " needs " + std::to_string(arity) +
                           " branches, got " + std::to_string(k));
        kids[k] = parseDD(depth + 1);
      }
      // Sanner's binary reader reads the first two branches and ignores the rest
      // (traffic_dual3.spudd has a three-branch node); so do we, with a warning.
      for (int extra = 0; m_.binary_dialect && peek().text == "("; ++extra) {
        if (extra == 0)
          m_.warnings.push_back(source_ + ":" + std::to_string(peek().line) +
                                ": extra branch of " + head.text + " ignored");
        parseDD(depth + 1);
      }
    }
    if (peek().text != ")")
      fail(peek(), "expected ')' after the branches of " + head.text + ", got '" +
                       peek().text + "'");
    ++pos_;
    dd::NodeId r = mg.constant(0.0);
    for (int k = 0; k < arity; ++k) r = mg.add(r, mg.mul(mg.indicator(dv, k), kids[k]));
    return r;
  }

  double sumAll(dd::NodeId f) {
    for (const auto& v : m_.vars) f = m_.mgr->sumOut(f, v.cur);
    return m_.mgr->value(f);
  }

  // Allowed support: current variables (next == false) or next-state variables (next == true),
  // plus the extra dd variables a and b.
  void checkSupport(dd::NodeId f, bool next, int a, int b, const Token& where,
                    const std::string& what) {
    for (int v : m_.mgr->support(f)) {
      if (v == a || v == b) continue;
      bool ok = false;
      for (const auto& x : m_.vars)
        ok = ok || (next ? x.next == v : x.cur == v) || (b == -2 && x.next == v);
      if (!ok)
        fail(where, what + " depends on " + m_.mgr->varName(v) + " (allowed: " +
                        (next ? "next-state" : "current-state") + " variables" +
                        (a >= 0 ? std::string(" and ") + m_.mgr->varName(a) : "") +
                        (b == -2 ? " and next-state variables" : "") + ")");
    }
  }

  // Checks/normalises a conditional distribution over dd variable `out`.
  dd::NodeId normalise(dd::NodeId f, int out, const Token& where, const std::string& what) {
    dd::Manager& mg = *m_.mgr;
    if (mg.minLeaf(f) < 0) fail(where, what + " has a negative probability");
    dd::NodeId s = mg.sumOut(f, out);
    if (mg.minLeaf(s) <= 0) fail(where, what + " sums to 0 for some parent values");
    if (!unnormalised_ && (mg.minLeaf(s) < 1 - 1e-4 || mg.maxLeaf(s) > 1 + 1e-4)) {
      std::ostringstream m;
      m << what << " does not sum to 1 over " << mg.varName(out) << " (sums range "
        << mg.minLeaf(s) << " .. " << mg.maxLeaf(s) << "; add 'unnormalised' to normalise)";
      fail(where, m.str());
    }
    return mg.apply(dd::Op::Div, f, s);
  }

  void parseAction() {
    dd::Manager& mg = *m_.mgr;
    const Token& name = word("an action name");
    for (const auto& a : m_.actions)
      if (a.name == name.text) fail(name, "action '" + name.text + "' defined twice");
    FactoredAction act;
    act.name = name.text;
    act.cpt.assign(m_.vars.size(), 0);
    act.obs.assign(m_.obs.size(), 0);
    std::vector<char> have(m_.vars.size(), 0), have_obs(m_.obs.size(), 0);
    bool have_cost = false;
    while (true) {
      const Token& t = word("a variable, observe, cost or endaction");
      if (t.text == "endaction") break;
      if (t.text == "cost") {
        if (have_cost) fail(t, "action " + act.name + ": cost given twice");
        have_cost = true;
        act.cost = parseDD(0);
        checkSupport(act.cost, false, -1, -1, t, "cost of " + act.name);
        continue;
      }
      if (t.text == "observe") {
        if (m_.obs.empty()) fail(t, "observe block but no observations declared");
        while (true) {
          const Token& o = word("an observation variable or endobserve");
          if (o.text == "endobserve") break;
          int k = -1;
          for (size_t i = 0; i < m_.obs.size(); ++i)
            if (m_.obs[i].name == o.text) k = static_cast<int>(i);
          if (k < 0) fail(o, "unknown observation variable '" + o.text + "'");
          if (have_obs[k]) fail(o, "observation " + o.text + " given twice in " + act.name);
          have_obs[k] = 1;
          dd::NodeId f = parseDD(0);
          checkSupport(f, true, m_.obs[k].next, -1, o, "observation CPT of " + o.text);
          act.obs[k] = normalise(f, m_.obs[k].next, o,
                                 "observation CPT of " + o.text + " in " + act.name);
        }
        continue;
      }
      int k = -1;
      for (size_t i = 0; i < m_.vars.size(); ++i)
        if (m_.vars[i].name == t.text) k = static_cast<int>(i);
      if (k < 0) fail(t, "action " + act.name + ": unknown variable '" + t.text + "'");
      if (have[k]) fail(t, "action " + act.name + ": CPT of " + t.text + " given twice");
      have[k] = 1;
      const FactoredVar& x = m_.vars[k];
      dd::NodeId f = parseDD(0);
      if (m_.binary_dialect && !mg.dependsOn(f, x.next)) {
        if (mg.minLeaf(f) < 0 || mg.maxLeaf(f) > 1)
          fail(t, "CPT of " + x.name + " in " + act.name + ": P(true) outside [0, 1]");
        dd::NodeId t1 = mg.indicator(x.next, 0), t0 = mg.indicator(x.next, 1);
        f = mg.add(mg.mul(t1, f), mg.mul(t0, mg.apply(dd::Op::Sub, mg.constant(1.0), f)));
      }
      checkSupport(f, false, x.next, -2, t, "CPT of " + x.name + " in " + act.name);
      act.cpt[k] = normalise(f, x.next, t, "CPT of " + x.name + " in " + act.name);
    }
    for (size_t i = 0; i < m_.vars.size(); ++i)
      if (!have[i]) act.cpt[i] = reference(Token{"SAME" + m_.vars[i].name, name.line});
    for (size_t i = 0; i < m_.obs.size(); ++i)
      if (!have_obs[i]) act.obs[i] = mg.constant(1.0 / m_.obs[i].values.size());
    if (!have_cost) act.cost = mg.constant(0.0);
    m_.actions.push_back(std::move(act));
  }

  std::vector<Token> toks_;
  std::string source_;
  std::vector<size_t> dd_order_;  // state variables (file indices) in dd order; empty = file
  size_t pos_ = 0;
  FactoredModel m_;
  std::map<std::string, dd::NodeId> dds_;
  std::map<std::string, int> names_;
  bool vars_created_ = false, unnormalised_ = false, have_reward_ = false;
};

}  // namespace

double FactoredModel::numStates() const {
  double n = 1;
  for (const auto& v : vars) n *= v.values.size();
  return n;
}

std::vector<dd::NodeId*> FactoredModel::roots() {
  std::vector<dd::NodeId*> r{&reward, &init};
  for (auto& a : actions) {
    r.push_back(&a.cost);
    for (auto& c : a.cpt) r.push_back(&c);
    for (auto& o : a.obs) r.push_back(&o);
  }
  return r;
}

std::vector<int> FactoredModel::primeMap() const {
  std::vector<int> m(mgr->numVars(), -1);
  for (const auto& v : vars) m[v.cur] = v.next;
  return m;
}

std::vector<int> FactoredModel::unprimeMap() const {
  std::vector<int> m(mgr->numVars(), -1);
  for (const auto& v : vars) m[v.next] = v.cur;
  return m;
}

int FactoredModel::actionIndex(const std::string& name) const {
  for (size_t i = 0; i < actions.size(); ++i)
    if (actions[i].name == name) return static_cast<int>(i);
  return -1;
}

int FactoredModel::varIndex(const std::string& name) const {
  for (size_t i = 0; i < vars.size(); ++i)
    if (vars[i].name == name) return static_cast<int>(i);
  return -1;
}

FactoredModel parseSpudd(const std::string& text, const std::string& source, VarOrder order) {
  FactoredModel m = Parser(text, source).run();
  if (order == VarOrder::File) return m;
  // Controlled first: the variables whose CPT differs between actions, closed under "its CPT
  // tests" (the current-state variables those CPTs depend on, transitively), in file order;
  // then the others in file order.
  std::vector<int> var_of(m.mgr->numVars(), -1);
  for (size_t i = 0; i < m.vars.size(); ++i) var_of[m.vars[i].cur] = static_cast<int>(i);
  std::vector<char> top(m.vars.size(), 0);
  std::vector<size_t> work;
  for (size_t i = 0; i < m.vars.size(); ++i)
    for (const auto& a : m.actions)
      if (a.cpt[i] != m.actions[0].cpt[i] && !top[i]) {
        top[i] = 1;
        work.push_back(i);
      }
  while (!work.empty()) {
    const size_t i = work.back();
    work.pop_back();
    for (const auto& a : m.actions)
      for (int v : m.mgr->support(a.cpt[i]))
        if (var_of[v] >= 0 && !top[var_of[v]]) {
          top[var_of[v]] = 1;
          work.push_back(var_of[v]);
        }
  }
  // The rest by depth-first search over the interaction graph (x -- y when a CPT of x tests
  // y), from the first unvisited variable in file order, neighbours in file order: a chain
  // of variables that test each other (a road of traffic cells) stays contiguous.
  std::vector<std::vector<size_t>> nbr(m.vars.size());
  for (const auto& a : m.actions)
    for (size_t i = 0; i < m.vars.size(); ++i)
      for (int v : m.mgr->support(a.cpt[i]))
        if (var_of[v] >= 0 && size_t(var_of[v]) != i) {
          nbr[i].push_back(var_of[v]);
          nbr[var_of[v]].push_back(i);
        }
  for (auto& n : nbr) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  std::vector<size_t> dd_order;
  for (size_t i = 0; i < m.vars.size(); ++i)
    if (top[i]) dd_order.push_back(i);
  std::vector<char> seen(top.begin(), top.end());
  std::function<void(size_t)> visit = [&](size_t i) {
    seen[i] = 1;
    dd_order.push_back(i);
    for (size_t j : nbr[i])
      if (!seen[j]) visit(j);
  };
  for (size_t i = 0; i < m.vars.size(); ++i)
    if (!seen[i]) visit(i);
  return Parser(text, source, dd_order).run();
}

FactoredModel readSpuddFile(const std::string& path, VarOrder order) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseSpudd(ss.str(), path, order);
}

}  // namespace pomdp
}  // namespace sigma
