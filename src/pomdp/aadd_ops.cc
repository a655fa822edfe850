// AADD operations (Sanner & McAllester 2005): each binary operation normalises its operands
// to the nodes' [0, 1] functions plus the few numbers that relate them, so one cache entry
// serves every pair of edges into the same two nodes in the same relation.
#include <algorithm>
#include <cmath>

#include "pomdp/aadd.h"

namespace sigma {
namespace aadd {

namespace {
constexpr int kInline = 16;
// Child edges of one recursion level (on the stack for the usual small arities).
struct Kids {
  explicit Kids(int k) : big(k > kInline ? k : 0) { p = k > kInline ? big.data() : small; }
  Edge small[kInline];
  std::vector<Edge> big;
  Edge* p;
};
}  // namespace

Edge Manager::complement(NodeId f) {  // the edge for 1 - f_f
  Edge r;
  if (lookup(kCompl, f, 0, 0, 0, &r)) return r;
  const int v = nodes_[f].var, k = arity_[v];
  Kids kids(k);
  for (int i = 0; i < k; ++i) {
    const Edge e = kids_[nodes_[f].first + i];
    kids.p[i] = e.n ? compose(Edge{1 - e.c - e.b, e.b, 0}, complement(e.n))
                    : Edge{1 - e.c, 0, 0};
  }
  r = makeNode(v, kids.p);
  store(kCompl, f, 0, 0, 0, r);
  return r;
}

Edge Manager::positive(Edge f) {
  if (!f.n || f.b > 0) return f;
  return compose(Edge{f.c + f.b, -f.b, 0}, complement(f.n));
}

Edge Manager::add(Edge f, Edge g) {
  if (!g.n) return Edge{f.c + g.c, f.n ? f.b : 0, f.n};
  if (!f.n) return Edge{f.c + g.c, g.b, g.n};
  if (f.n == g.n) {
    const double b = f.b + g.b;
    if (std::fabs(b) <= 1e-13 * (std::fabs(f.b) + std::fabs(g.b))) return constant(f.c + g.c);
    return Edge{f.c + g.c, b, f.n};
  }
  // Factor out a positive scale where there is one (so the result edge has b > 0 unless both
  // do not), then the lower node id (one cache entry for f + g and g + f).
  if ((f.b < 0) != (g.b < 0) ? f.b < 0 : f.n > g.n) std::swap(f, g);
  // f + g = c_f + c_g + b_f (F + r G)
  const Edge h = addRec(f.n, g.n, g.b / f.b);
  return compose(Edge{f.c + g.c, f.b, 0}, h);
}

Edge Manager::addRec(NodeId f, NodeId g, double r) {
  Edge res;
  if (lookup(kAdd, f, g, r, 0, &res)) return res;
  const Edge F{0, 1, f}, G{0, 1, g};
  const int v = std::min(top(F), top(G)), k = arity_[v];
  Kids kids(k);
  for (int i = 0; i < k; ++i) kids.p[i] = add(cofactor(F, v, i), scale(cofactor(G, v, i), r));
  res = makeNode(v, kids.p);
  store(kAdd, f, g, r, 0, res);
  return res;
}

Edge Manager::mul(Edge f, Edge g) {
  if (!f.n) return scale(g, f.c);
  if (!g.n) return scale(f, g.c);
  if (f.n > g.n) std::swap(f, g);
  // f g = b_f b_g (c_f / b_f + F)(c_g / b_g + G)
  const Edge h = mulRec(f.n, f.c / f.b, g.n, g.c / g.b);
  return scale(h, f.b * g.b);
}

Edge Manager::mulRec(NodeId f, double p, NodeId g, double q) {
  Edge res;
  if (lookup(kMul, f, g, p, q, &res)) return res;
  const Edge F{0, 1, f}, G{0, 1, g};
  const int v = std::min(top(F), top(G)), k = arity_[v];
  Kids kids(k);
  for (int i = 0; i < k; ++i)
    kids.p[i] = mul(plus(cofactor(F, v, i), p), plus(cofactor(G, v, i), q));
  res = makeNode(v, kids.p);
  store(kMul, f, g, p, q, res);
  return res;
}

Edge Manager::extremum(Edge f, Edge g, bool is_max) {
  if (!f.n && !g.n) return constant(is_max ? std::max(f.c, g.c) : std::min(f.c, g.c));
  const double flo = minValue(f), fhi = maxValue(f), glo = minValue(g), ghi = maxValue(g);
  // Early termination: the ranges do not overlap.
  if (is_max ? flo >= ghi : fhi <= glo) return f;
  if (is_max ? glo >= fhi : ghi <= flo) return g;
  if (f == g) return f;
  // ext(f, g) = g + ext(f - g, 0): f - g is small where f and g share structure (the Q_a of
  // two actions that differ in a few CPTs), and the recursion against a constant keys on one
  // node and one offset (traffic_inst backup 3: max_a Q_a 13 CPU s -> see docs).
  if (f.n && g.n) return add(g, extremum(sub(f, g), constant(0), is_max));
  if (!f.n) std::swap(f, g);
  // ext(c + s F, g) = c + s ext'(F, (g - c) / s), ext' = the other extremum when s < 0.
  const double s = f.b;
  const Edge gn = g.n ? Edge{(g.c - f.c) / s, g.b / s, g.n} : Edge{(g.c - f.c) / s, 0, 0};
  return compose(Edge{f.c, s, 0}, extremumRec(f.n, gn, s > 0 ? is_max : !is_max));
}

Edge Manager::extremumRec(NodeId f, Edge g, bool is_max) {
  Edge res;
  const uint32_t tag = is_max ? kMax : kMin;
  if (lookup(tag, f, g.n, g.c, g.b, &res)) return res;
  const Edge F{0, 1, f};
  const int v = std::min(top(F), top(g)), k = arity_[v];
  Kids kids(k);
  for (int i = 0; i < k; ++i) kids.p[i] = extremum(cofactor(F, v, i), cofactor(g, v, i), is_max);
  res = makeNode(v, kids.p);
  store(tag, f, g.n, g.c, g.b, res);
  return res;
}

Edge Manager::greaterEq(Edge f, Edge g) {
  const double tie =
      1e-9 * std::max({1.0, std::fabs(minValue(f)), std::fabs(maxValue(f)), std::fabs(minValue(g)),
                       std::fabs(maxValue(g))});
  const Edge d = sub(f, g);  // 1 where d >= -tie
  if (minValue(d) >= -tie) return constant(1);
  if (maxValue(d) < -tie) return constant(0);
  // d = c + s D, s > 0 (d is not constant here): D >= (-tie - c) / s.
  if (d.b > 0) return thresholdRec(d.n, (-tie - d.c) / d.b);
  // s < 0: D <= t  <=>  1 - D >= 1 - t, and 1 - D = h.c + h.b H.
  const double t = (-tie - d.c) / d.b;
  const Edge h = complement(d.n);
  if (!h.n) return constant(h.c >= 1 - t ? 1 : 0);
  return thresholdRec(h.n, (1 - t - h.c) / h.b);
}

Edge Manager::thresholdRec(NodeId f, double t) {  // 1 where f_f >= t
  if (t <= 0) return constant(1);
  if (t > 1) return constant(0);
  if (!f) return constant(0 >= t ? 1 : 0);
  Edge res;
  if (lookup(kGe, f, 0, t, 0, &res)) return res;
  const int v = nodes_[f].var, k = arity_[v];
  Kids kids(k);
  for (int i = 0; i < k; ++i) {
    const Edge e = kids_[nodes_[f].first + i];
    kids.p[i] = e.n ? thresholdRec(e.n, (t - e.c) / e.b) : constant(e.c >= t ? 1 : 0);
  }
  res = makeNode(v, kids.p);
  store(kGe, f, 0, t, 0, res);
  return res;
}

Edge Manager::restrict(Edge f, int var, int value) {
  if (top(f) > var) return f;
  if (top(f) == var) return cofactor(f, var, value);
  return compose(f, restrictRec(f.n, var, value));
}

Edge Manager::restrictRec(NodeId f, int var, int value) {
  Edge res;
  if (lookup(kRestrict, f, NodeId(var), double(value), 0, &res)) return res;
  const int v = nodes_[f].var, k = arity_[v];
  Kids kids(k);
  for (int i = 0; i < k; ++i) kids.p[i] = restrict(kids_[nodes_[f].first + i], var, value);
  res = makeNode(v, kids.p);
  store(kRestrict, f, NodeId(var), double(value), 0, res);
  return res;
}

Edge Manager::sumOut(Edge f, int var) {
  const double k = arity_.at(var);
  if (top(f) > var) return scale(f, k);
  return compose(Edge{f.c * k, f.b, 0}, sumOutRec(f.n, var));
}

Edge Manager::sumOutRec(NodeId f, int var) {
  Edge res;
  if (lookup(kSumOut, f, NodeId(var), 0, 0, &res)) return res;
  const int v = nodes_[f].var, k = arity_[v];
  if (v == var) {
    res = kids_[nodes_[f].first];
    for (int i = 1; i < k; ++i) res = add(res, Edge(kids_[nodes_[f].first + i]));
  } else {
    Kids kids(k);
    for (int i = 0; i < k; ++i) kids.p[i] = sumOut(kids_[nodes_[f].first + i], var);
    res = makeNode(v, kids.p);
  }
  store(kSumOut, f, NodeId(var), 0, 0, res);
  return res;
}

Edge Manager::sumProduct(Edge f, Edge g, int var) {
  // sum_v f_v g_v = (sum_v g_v) f_0 + sum_{v>0} g_v (f_v - f_0): when the g_v sum to a
  // constant (a CPT of var), the products are of the differences f_v - f_0, which are small
  // when f is additive in var (the products f_v g_v themselves are not additive: traffic_inst
  // 12k-node products of a 1.2k-node partial sum, the differences 10x fewer nodes).
  const int k = arity_.at(var);
  Edge total = constant(0);
  for (int i = 0; i < k; ++i) total = add(total, restrict(g, var, i));
  if (!total.n) {
    const Edge f0 = restrict(f, var, 0);
    Edge s = scale(f0, total.c);
    for (int i = 1; i < k; ++i)
      s = add(s, mul(restrict(g, var, i), sub(restrict(f, var, i), f0)));
    return s;
  }
  Edge s = constant(0);
  for (int i = 0; i < arity_.at(var); ++i)
    s = add(s, mul(restrict(f, var, i), restrict(g, var, i)));
  return s;
}

Edge Manager::rename(Edge f, const std::vector<int>& map) {
  std::vector<int> full(numVars());
  int last = -1;
  for (int v = 0; v < numVars(); ++v) {
    const bool mapped = v < int(map.size()) && map[v] >= 0;
    full[v] = mapped ? map[v] : v;
    if (full[v] >= numVars() || (mapped && full[v] <= last))
      throw std::invalid_argument("aadd::Manager::rename: the map must keep the variable order");
    if (mapped) last = full[v];
  }
  rename_map_ = &full;
  ++rename_serial_;  // the cache entries of earlier maps do not apply
  const Edge r = f.n ? compose(f, renameRec(f.n)) : f;
  rename_map_ = nullptr;
  return r;
}

Edge Manager::renameRec(NodeId f) {
  Edge res;
  if (lookup(kRename, f, rename_serial_, 0, 0, &res)) return res;
  const int v = nodes_[f].var, k = arity_[v];
  Kids kids(k);
  for (int i = 0; i < k; ++i) {
    const Edge e = kids_[nodes_[f].first + i];
    kids.p[i] = e.n ? compose(e, renameRec(e.n)) : e;
  }
  const int nv = (*rename_map_)[v];
  for (int i = 0; i < k; ++i)
    if (top(kids.p[i]) <= nv)
      throw std::invalid_argument("aadd::Manager::rename: the map must keep the variable order");
  res = makeNode(nv, kids.p);
  store(kRename, f, rename_serial_, 0, 0, res);
  return res;
}

double Manager::maxAbsDiff(Edge f, Edge g) {
  const Edge d = sub(f, g);
  return std::max(std::fabs(minValue(d)), std::fabs(maxValue(d)));
}

}  // namespace aadd
}  // namespace sigma
