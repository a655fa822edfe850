// AADD core: normalised unique nodes, the operation cache, garbage collection, queries and
// the conversions from / to ADDs. The operations are in aadd_ops.cc.
#include "pomdp/aadd.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace sigma {
namespace aadd {

namespace {
uint64_t mix(uint64_t h, uint64_t x) {
  h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xbf58476d1ce4e5b9ULL;
  return h ^ (h >> 29);
}
uint64_t bits(double d) {
  uint64_t u;
  d += 0.0;  // -0 -> +0
  std::memcpy(&u, &d, sizeof u);
  return u;
}
constexpr int kInline = 16;
}  // namespace

Manager::Manager(std::vector<int> arities) : arity_(std::move(arities)) {
  for (int a : arity_)
    if (a < 2) throw std::invalid_argument("aadd::Manager: every variable needs arity >= 2");
  nodes_.push_back(Node{-1, 0});  // the terminal
  table_.assign(size_t(1) << 12, 0);
  cache_.resize(size_t(1) << 14);
  setTolerance(std::ldexp(1.0, -36));
}

std::vector<int> Manager::aritiesOf(const dd::Manager& m) {
  std::vector<int> a;
  for (int v = 0; v < m.numVars(); ++v) a.push_back(m.arity(v));
  return a;
}

void Manager::setTolerance(double tol) {
  if (!(tol > 0) || tol > 1.0 / 1024)
    throw std::invalid_argument("aadd::Manager: tolerance in (0, 1/1024]");
  tol_ = tol;
  int k = -std::ilogb(64 * tol);  // hash grid: the power of two <= 64 tol
  if (std::ldexp(1.0, -k) > 64 * tol) ++k;
  inv_grid_ = std::ldexp(1.0, k);
}

uint64_t Manager::hashNode(int var, const Edge* kids, const int64_t* cells) const {
  uint64_t h = uint64_t(var) * 0x2545F4914F6CDD1DULL;
  for (int i = 0; i < arity_[var]; ++i)
    h = mix(mix(mix(h, uint64_t(cells[2 * i])), uint64_t(cells[2 * i + 1])), kids[i].n);
  return h;
}

void Manager::insert(NodeId id) {
  const Node& nd = nodes_[id];
  const int k = arity_[nd.var];
  std::vector<int64_t> cells(2 * k);
  for (int i = 0; i < k; ++i) {
    cells[2 * i] = int64_t(std::floor(kids_[nd.first + i].c * inv_grid_));
    cells[2 * i + 1] = int64_t(std::floor(kids_[nd.first + i].b * inv_grid_));
  }
  const size_t mask = table_.size() - 1;
  size_t s = hashNode(nd.var, &kids_[nd.first], cells.data()) & mask;
  while (table_[s]) s = (s + 1) & mask;
  table_[s] = id;
  ++table_used_;
}

void Manager::growTable() {
  table_.assign(table_.size() * 2, 0);
  table_used_ = 0;
  for (NodeId id = 1; id < nodes_.size(); ++id) insert(id);
}

// Tolerance-aware lookup: a node matches when its children have the same ids and
// coefficients within tol_. The hash uses the grid cell of each coefficient; a coefficient
// within tol_ of a cell boundary is also looked up in the neighbouring cell (up to 2^6 probe
// sequences), so a match is found whichever side of the boundary round-off put it.
NodeId Manager::findOrAdd(int var, const Edge* kids) {
  const int k = arity_[var];
  int64_t cells_small[2 * kInline];
  std::vector<int64_t> cells_big;
  int64_t* cells = cells_small;
  if (k > kInline) {
    cells_big.resize(2 * k);
    cells = cells_big.data();
  }
  int alt_at[6], alt_by[6], n_alt = 0;
  for (int j = 0; j < 2 * k; ++j) {
    const double x = (j % 2 ? kids[j / 2].b : kids[j / 2].c) * inv_grid_;
    cells[j] = int64_t(std::floor(x));
    const double frac = x - double(cells[j]), near = tol_ * inv_grid_;
    if (n_alt < 6 && (frac < near || frac > 1 - near)) {
      alt_at[n_alt] = j;
      alt_by[n_alt++] = frac < near ? -1 : 1;
    }
  }
  const size_t mask = table_.size() - 1;
  size_t home = 0;
  for (int combo = 0; combo < (1 << n_alt); ++combo) {
    for (int a = 0; a < n_alt; ++a)
      if (combo >> a & 1) cells[alt_at[a]] += alt_by[a];
    size_t s = hashNode(var, kids, cells) & mask;
    for (int a = 0; a < n_alt; ++a)
      if (combo >> a & 1) cells[alt_at[a]] -= alt_by[a];
    if (combo == 0) home = s;
    for (; table_[s]; s = (s + 1) & mask) {
      const Node& nd = nodes_[table_[s]];
      if (nd.var != var) continue;
      bool same = true;
      for (int i = 0; i < k && same; ++i) {
        const Edge& e = kids_[nd.first + i];
        same = e.n == kids[i].n && std::fabs(e.c - kids[i].c) <= tol_ &&
               std::fabs(e.b - kids[i].b) <= tol_;
      }
      if (same) return table_[s];
    }
    if (combo == 0) {
      size_t t = home;
      while (table_[t]) t = (t + 1) & mask;
      home = t;  // the free slot of the home sequence
    }
  }
  size_t s = home;
  if (node_limit_ && nodes_.size() >= node_limit_)
    throw dd::NodeLimitExceeded("aadd::Manager: node budget of " + std::to_string(node_limit_) +
                                " nodes exceeded");
  const NodeId id = NodeId(nodes_.size());
  nodes_.push_back(Node{var, uint32_t(kids_.size())});
  kids_.insert(kids_.end(), kids, kids + k);
  table_[s] = id;
  peak_nodes_ = std::max(peak_nodes_, nodes_.size());
  if (++table_used_ * 2 > table_.size()) growTable();
  if (nodes_.size() > cache_.size() && cache_.size() < (size_t(1) << 23)) sizeCache();
  return id;
}

Edge Manager::makeNode(int var, const Edge* in) {
  const int k = arity_[var];
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (int i = 0; i < k; ++i) {
    lo = std::min(lo, minValue(in[i]));
    hi = std::max(hi, maxValue(in[i]));
  }
  const double r = hi - lo;
  if (!(r > zero_range_ + 1e-13 * std::max(std::fabs(lo), std::fabs(hi))))
    return Edge{lo, 0, 0};
  Edge buf_small[kInline];
  std::vector<Edge> buf_big;
  Edge* buf = buf_small;
  if (k > kInline) {
    buf_big.resize(k);
    buf = buf_big.data();
  }
  // The coefficients keep the range exactly [0, 1] (a child attaining lo gets c = 0,
  // one attaining hi gets c + b = 1, no child exceeds 1), so minValue / maxValue stay exact
  // and a function rebuilt from this node normalises to the same coefficients again.
  int imin = -1, imax = -1;
  for (int i = 0; i < k; ++i) {
    if (imin < 0 && minValue(in[i]) == lo) imin = i;
    if (imax < 0 && maxValue(in[i]) == hi) imax = i;
  }
  for (int i = 0; i < k; ++i) {
    Edge e = in[i];
    if (e.n && e.b < 0) e = compose(Edge{e.c + e.b, -e.b, 0}, complement(e.n));
      double c = i == imin ? 0.0 : (e.c - lo) / r, b = e.n ? e.b / r : 0;
    c = std::min(1.0, std::max(0.0, c)) + 0.0;
    if (i == imax) {
      if (e.n)
        b = 1 - c;
      else
        c = 1;
    }
    b = std::min(b, 1 - c);
    // A child whose variation is within the tolerance of this node's range is a constant
    // (round-off left over from a cancellation; kept, it would split equal functions).
    if (e.n && b <= tol_) {
      c = i == imax ? 1.0 : i == imin ? 0.0 : c + b / 2;
      b = 0;
    }
    buf[i] = e.n && b > 0 ? Edge{c, b, e.n} : Edge{c, 0, 0};
  }
  // Children equal within the tolerance are equal.
  bool same = true;
  const double tol = tol_;
  for (int i = 1; i < k && same; ++i)
    same = buf[i].n == buf[0].n && std::fabs(buf[i].c - buf[0].c) <= tol &&
           std::fabs(buf[i].b - buf[0].b) <= tol;
  if (same) return Edge{lo + r * buf[0].c, buf[0].n ? r * buf[0].b : 0, buf[0].n};
  return Edge{lo, r, findOrAdd(var, buf)};
}

Edge Manager::node(int var, const std::vector<Edge>& kids) {
  if (var < 0 || var >= numVars())
    throw std::invalid_argument("aadd::Manager::node: no variable " + std::to_string(var));
  if (int(kids.size()) != arity_[var])
    throw std::invalid_argument("aadd::Manager::node: wrong number of children");
  for (const Edge& e : kids)
    if (top(e) <= var) throw std::invalid_argument("aadd::Manager::node: child not below var");
  return makeNode(var, kids.data());
}

Edge Manager::indicator(int var, int value) {
  std::vector<Edge> kids(arity_.at(var), constant(0));
  kids.at(value) = constant(1);
  return node(var, kids);
}

Edge Manager::cofactor(const Edge& f, int v, int i) const {
  if (top(f) != v) return f;
  return compose(f, kids_[nodes_[f.n].first + i]);
}

void Manager::sizeCache() {
  size_t want = size_t(1) << 14;
  while (want < nodes_.size() && want < (size_t(1) << 23)) want <<= 1;
  cache_.assign(want, CacheEntry());
}

namespace {
size_t slot(uint32_t tag, NodeId f, NodeId g, double p, double q, size_t mask) {
  return mix(mix(mix(uint64_t(tag) << 32 | f, g), bits(p)), bits(q)) & mask;
}
}  // namespace

bool Manager::lookup(uint32_t tag, NodeId f, NodeId g, double p, double q, Edge* out) {
  ++lookups_;
  const CacheEntry& e = cache_[slot(tag, f, g, p, q, cache_.size() - 1)];
  if (e.tag == tag && e.f == f && e.g == g && bits(e.p) == bits(p) && bits(e.q) == bits(q)) {
    ++hits_;
    *out = e.r;
    return true;
  }
  return false;
}

void Manager::store(uint32_t tag, NodeId f, NodeId g, double p, double q, const Edge& r) {
  CacheEntry& e = cache_[slot(tag, f, g, p, q, cache_.size() - 1)];
  e.tag = tag;
  e.f = f;
  e.g = g;
  e.p = p + 0.0;
  e.q = q + 0.0;
  e.r = r;
}

size_t Manager::collect(const std::vector<Edge*>& roots) {
  std::vector<char> keep(nodes_.size(), 0);
  keep[0] = 1;
  for (Edge* r : roots) keep[r->n] = 1;
  // Children have smaller ids than their parents (nodes are created bottom-up).
  for (size_t id = nodes_.size() - 1; id > 0; --id)
    if (keep[id])
      for (int i = 0; i < arity_[nodes_[id].var]; ++i) keep[kids_[nodes_[id].first + i].n] = 1;
  std::vector<NodeId> remap(nodes_.size(), 0);
  size_t out = 1, kout = 0;
  for (size_t id = 1; id < nodes_.size(); ++id) {
    if (!keep[id]) continue;
    const Node nd = nodes_[id];
    const int k = arity_[nd.var];
    for (int i = 0; i < k; ++i) {
      Edge e = kids_[nd.first + i];
      e.n = remap[e.n];
      kids_[kout + i] = e;
    }
    nodes_[out] = Node{nd.var, uint32_t(kout)};
    kout += k;
    remap[id] = NodeId(out++);
  }
  nodes_.resize(out);
  kids_.resize(kout);
  for (Edge* r : roots) r->n = remap[r->n];
  std::fill(table_.begin(), table_.end(), 0);
  table_used_ = 0;
  for (NodeId id = 1; id < nodes_.size(); ++id) insert(id);
  sizeCache();
  return nodes_.size();
}

double Manager::evaluate(Edge f, const std::vector<int>& a) const {
  double v = f.c, scale = f.b;
  for (NodeId n = f.n; n;) {
    const Edge& e = kids_[nodes_[n].first + a.at(nodes_[n].var)];
    v += scale * e.c;
    scale *= e.b;
    n = e.n;
  }
  return v;
}

size_t Manager::size(const std::vector<Edge>& roots) const {
  std::vector<char> seen(nodes_.size(), 0);
  std::vector<NodeId> stack;
  size_t count = 0;
  for (const Edge& r : roots) stack.push_back(r.n);
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    if (seen[n]) continue;
    seen[n] = 1;
    ++count;
    if (n)
      for (int i = 0; i < arity_[nodes_[n].var]; ++i) stack.push_back(kids_[nodes_[n].first + i].n);
  }
  return count;
}

size_t Manager::size(Edge f) const { return size(std::vector<Edge>{f}); }

double Manager::meanProduct(Edge f, Edge g) const {
  std::unordered_map<NodeId, double> mean;                // mean of f_n
  std::unordered_map<uint64_t, double> pair;              // mean of f_n f_m
  std::function<double(NodeId)> A = [&](NodeId n) -> double {
    if (!n) return 0;
    auto it = mean.find(n);
    if (it != mean.end()) return it->second;
    const int k = arity_[nodes_[n].var];
    double s = 0;
    for (int i = 0; i < k; ++i) {
      const Edge e = kids_[nodes_[n].first + i];
      s += e.c + e.b * A(e.n);
    }
    return mean[n] = s / k;
  };
  std::function<double(NodeId, NodeId)> M = [&](NodeId a, NodeId b) -> double {
    if (!a || !b) return 0;
    const uint64_t key = uint64_t(a) << 32 | b;
    auto it = pair.find(key);
    if (it != pair.end()) return it->second;
    const Edge F{0, 1, a}, G{0, 1, b};
    const int v = std::min(top(F), top(G)), k = arity_[v];
    double s = 0;
    for (int i = 0; i < k; ++i) {
      const Edge x = cofactor(F, v, i), y = cofactor(G, v, i);
      s += x.c * y.c + x.c * y.b * A(y.n) + x.b * y.c * A(x.n) + x.b * y.b * M(x.n, y.n);
    }
    return pair[key] = s / k;
  };
  return f.c * g.c + f.c * g.b * A(g.n) + f.b * g.c * A(f.n) + f.b * g.b * M(f.n, g.n);
}

Edge Manager::fromAdd(const dd::Manager& m, dd::NodeId f) {
  if (m.numVars() != numVars()) throw std::invalid_argument("aadd::fromAdd: other variables");
  std::unordered_map<dd::NodeId, Edge> memo;
  std::vector<Edge> kids;
  std::function<Edge(dd::NodeId)> rec = [&](dd::NodeId x) -> Edge {
    if (m.isLeaf(x)) return constant(m.value(x));
    auto it = memo.find(x);
    if (it != memo.end()) return it->second;
    std::vector<Edge> k(m.arity(m.var(x)));
    for (size_t i = 0; i < k.size(); ++i) k[i] = rec(m.child(x, int(i)));
    return memo[x] = makeNode(m.var(x), k.data());
  };
  return rec(f);
}

dd::NodeId Manager::toAdd(dd::Manager* m, Edge f) {
  if (m->numVars() != numVars()) throw std::invalid_argument("aadd::toAdd: other variables");
  std::unordered_map<NodeId, dd::NodeId> memo;  // f_n as an ADD
  std::function<dd::NodeId(NodeId)> rec = [&](NodeId n) -> dd::NodeId {
    if (!n) return m->constant(0);
    auto it = memo.find(n);
    if (it != memo.end()) return it->second;
    std::vector<dd::NodeId> k(arity_[nodes_[n].var]);
    for (size_t i = 0; i < k.size(); ++i) {
      const Edge e = kids_[nodes_[n].first + i];
      k[i] = m->add(m->constant(e.c), m->scale(rec(e.n), e.b));
    }
    return memo[n] = m->node(nodes_[n].var, k);
  };
  return m->add(m->constant(f.c), m->scale(rec(f.n), f.b));
}

}  // namespace aadd
}  // namespace sigma
