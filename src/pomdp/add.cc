#include "pomdp/add.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <unordered_map>

namespace sigma {
namespace dd {

namespace {
constexpr NodeId kEmpty = 0xffffffffu;
// Lossy operation cache: one entry per slot, 16 bytes. It starts small (fits the CPU caches)
// and doubles with the unique table up to kMaxCache entries (256 MB).
constexpr size_t kMinCache = size_t(1) << 14;
constexpr size_t kMaxCache = size_t(1) << 24;
enum Tag : uint32_t { kApply = 1, kRestrict = 16, kSum = 17, kMax = 18, kSumProduct = 19 };
// Children buffers for the recursions: on the stack up to this arity.
constexpr int kInlineArity = 8;
struct Kids {
  NodeId small[kInlineArity];
  std::vector<NodeId> big;
  NodeId* p;
  explicit Kids(int n) : p(small) {
    if (n > kInlineArity) {
      big.resize(n);
      p = big.data();
    }
  }
};

uint64_t mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}
uint64_t fmix(uint64_t k) {  // MurmurHash3's finaliser: spreads every input bit
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ull;
  k ^= k >> 33;
  return k;
}
uint64_t bitsOf(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
}  // namespace

Manager::Manager()
    : table_(1 << 12, {kEmpty, 0}), cache_(kMinCache) {}

void Manager::resizeCache(size_t entries) {
  entries = std::min(std::max(entries, kMinCache), kMaxCache);
  if (entries == cache_.size()) return;
  HugeVector<CacheEntry> old(entries);
  old.swap(cache_);
  // Keep what fits (the slot depends on the size); entries are lossy anyway.
  for (const CacheEntry& e : old)
    if (e.tag) cacheStore(e.tag, e.f, e.g, e.result);
}

int Manager::addVar(const std::string& name, int arity) {
  if (arity < 1) throw std::invalid_argument("dd::Manager::addVar: variable '" + name +
                                             "' needs at least one value");
  arity_.push_back(arity);
  var_names_.push_back(name);
  return numVars() - 1;
}

uint64_t Manager::hashNode(int var, const NodeId* kids, double v) const {
  if (var < 0) return fmix(mix(0x51ed27ull, bitsOf(v)));
  uint64_t h = mix(0x1234567ull, static_cast<uint64_t>(var));
  for (int i = 0; i < arity_[var]; ++i) h = mix(h, kids[i]);
  return fmix(h);
}

void Manager::growTable() {
  HugeVector<std::pair<NodeId, uint32_t>> t(table_.size() * 2, {kEmpty, 0});
  table_.swap(t);
  rehash();
}

void Manager::rehash() {
  const size_t mask = table_.size() - 1;
  std::vector<NodeId> kids;
  for (NodeId id = 0; id < nodes_.size(); ++id) {
    const Node& n = nodes_[id];
    uint64_t full;
    if (n.var < 0) {
      full = hashNode(-1, nullptr, n.leafValue());
    } else {
      kids.assign(n.k, n.k + 2);
      kids.insert(kids.end(), children_.begin() + n.first,
                  children_.begin() + n.first + arity_[n.var] - 2);
      full = hashNode(n.var, kids.data(), 0.0);
    }
    size_t h = full & mask;
    while (table_[h].first != kEmpty) h = (h + 1) & mask;
    table_[h] = {id, static_cast<uint32_t>(full >> 32)};
  }
}

NodeId Manager::findOrAdd(int var, const NodeId* kids, double v) {
  const size_t mask = table_.size() - 1;
  const uint64_t full = hashNode(var, kids, v);
  const uint32_t tag = static_cast<uint32_t>(full >> 32);
  size_t h = full & mask;
  const int ar = var < 0 ? 0 : arity_[var];
  for (; table_[h].first != kEmpty; h = (h + 1) & mask) {
    if (table_[h].second != tag) continue;
    const Node& n = nodes_[table_[h].first];
    if (n.var != var) continue;
    if (var < 0) {
      if (bitsOf(n.leafValue()) == bitsOf(v)) return table_[h].first;
    } else if (n.k[0] == kids[0] && n.k[1] == kids[1] &&
               std::equal(kids + 2, kids + ar, &children_[n.first])) {
      return table_[h].first;
    }
  }
  if (nodes_.size() >= kEmpty - 1) throw std::length_error("dd::Manager: too many nodes");
  if (node_limit_ && nodes_.size() >= node_limit_)
    throw NodeLimitExceeded("dd::Manager: node budget of " + std::to_string(node_limit_) +
                            " nodes exceeded");
  NodeId id = static_cast<NodeId>(nodes_.size());
  Node n{var, static_cast<uint32_t>(children_.size()), {0, 0}};
  if (var < 0) {
    std::memcpy(n.k, &v, sizeof v);
  } else {
    n.k[0] = kids[0];
    n.k[1] = kids[1];
    children_.insert(children_.end(), kids + 2, kids + ar);
  }
  nodes_.push_back(n);
  table_[h] = {id, tag};
  peak_nodes_ = std::max(peak_nodes_, nodes_.size());
  if (++table_used_ * 2 > table_.size()) {
    growTable();
    if (cache_.size() < table_.size() / 2) resizeCache(table_.size() / 2);
  }
  return id;
}

NodeId Manager::makeNode(int var, const NodeId* kids) {
  const int ar = arity_[var];
  for (int i = 1; i < ar; ++i)
    if (kids[i] != kids[0]) return findOrAdd(var, kids, 0.0);
  return kids[0];
}

NodeId Manager::constant(double v) {
  if (std::isnan(v)) throw std::domain_error("dd::Manager: NaN leaf");
  // A power-of-two step keeps the rounding exact for integers (action indices, 0/1 masks).
  if (snap_ > 0 && std::fabs(v) < 4.5e15) v = std::ldexp(std::nearbyint(std::ldexp(v, snap_exp_)), -snap_exp_);
  if (v == 0.0) v = 0.0;  // one zero (no -0)
  return findOrAdd(-1, nullptr, v);
}

NodeId Manager::node(int var, const std::vector<NodeId>& kids) {
  if (var < 0 || var >= numVars() || static_cast<int>(kids.size()) != arity_[var])
    throw std::invalid_argument("dd::Manager::node: bad variable or child count");
  bool same = true;
  for (NodeId k : kids) {
    if (k >= nodes_.size() || (!isLeaf(k) && nodes_[k].var <= var))
      throw std::invalid_argument("dd::Manager::node: child not below variable " +
                                  var_names_[var]);
    same = same && k == kids[0];
  }
  if (same) return kids[0];
  return findOrAdd(var, kids.data(), 0.0);
}

NodeId Manager::indicator(int var, int value) {
  std::vector<NodeId> kids(arity_.at(var), constant(0.0));
  kids.at(value) = constant(1.0);
  return node(var, kids);
}

double Manager::applyLeaf(Op op, double a, double b) {
  switch (op) {
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return b == 0.0 ? (a == 0.0 ? 0.0 : throw std::domain_error(
                                                          "dd: division by zero")) : a / b;
    case Op::Max: return std::max(a, b);
    case Op::Min: return std::min(a, b);
    case Op::GreaterEq: return a >= b ? 1.0 : 0.0;
  }
  return 0.0;
}

void Manager::prefetch(uint32_t tag, NodeId f, NodeId g) const {
  __builtin_prefetch(&nodes_[f]);
  __builtin_prefetch(&nodes_[g]);
  __builtin_prefetch(&cache_[fmix(mix(mix(tag, f), g)) & (cache_.size() - 1)]);
}

bool Manager::cacheLookup(uint32_t tag, NodeId f, NodeId g, NodeId* out) {
  ++cache_lookups_;
  const CacheEntry& e = cache_[fmix(mix(mix(tag, f), g)) & (cache_.size() - 1)];
  if (e.tag == tag && e.f == f && e.g == g) {
    *out = e.result;
    ++cache_hits_;
    return true;
  }
  return false;
}

void Manager::cacheStore(uint32_t tag, NodeId f, NodeId g, NodeId r) {
  CacheEntry& e = cache_[fmix(mix(mix(tag, f), g)) & (cache_.size() - 1)];
  e.tag = tag;
  e.f = f;
  e.g = g;
  e.result = r;
}

NodeId Manager::apply(Op op, NodeId f, NodeId g) {
  bool lf = isLeaf(f), lg = isLeaf(g);
  if (lf && lg) return constant(applyLeaf(op, value(f), value(g)));
  switch (op) {
    case Op::Add:
      if (lf && value(f) == 0.0) return g;
      if (lg && value(g) == 0.0) return f;
      break;
    case Op::Sub:
      if (lg && value(g) == 0.0) return f;
      break;
    case Op::Mul:
      if ((lf && value(f) == 0.0) || (lg && value(g) == 0.0)) return constant(0.0);
      if (lf && value(f) == 1.0) return g;
      if (lg && value(g) == 1.0) return f;
      break;
    case Op::Div:
      if (lg && value(g) == 1.0) return f;
      break;
    case Op::Max:
    case Op::Min:
      if (f == g) return f;
      break;
    case Op::GreaterEq:
      if (f == g) return constant(1.0);
      break;
  }
  if ((op == Op::Add || op == Op::Mul || op == Op::Max || op == Op::Min) && f > g) {
    std::swap(f, g);
    std::swap(lf, lg);
  }
  const uint32_t tag = kApply + static_cast<uint32_t>(op);
  NodeId r;
  if (cacheLookup(tag, f, g, &r)) return r;
  const int vf = lf ? INT_MAX : var(f), vg = lg ? INT_MAX : var(g);
  const int top = std::min(vf, vg);
  const int ar = arity_[top];
  Kids kids(ar), kg(ar);
  const bool comm = op == Op::Add || op == Op::Mul || op == Op::Max || op == Op::Min;
  for (int i = 0; i < ar; ++i) {  // the cofactors first, so their memory loads overlap
    kids.p[i] = vf == top ? child(f, i) : f;
    kg.p[i] = vg == top ? child(g, i) : g;
    prefetch(tag, comm ? std::min(kids.p[i], kg.p[i]) : kids.p[i],
             comm ? std::max(kids.p[i], kg.p[i]) : kg.p[i]);
  }
  for (int i = 0; i < ar; ++i) kids.p[i] = apply(op, kids.p[i], kg.p[i]);
  r = makeNode(top, kids.p);
  cacheStore(tag, f, g, r);
  return r;
}

NodeId Manager::sumProduct(NodeId f, NodeId g, int v) {
  bool lf = isLeaf(f), lg = isLeaf(g);
  if ((lf && value(f) == 0.0) || (lg && value(g) == 0.0)) return constant(0.0);
  const int vf = lf ? INT_MAX : var(f), vg = lg ? INT_MAX : var(g);
  const int top = std::min(vf, vg);
  if (top > v) return scale(mul(f, g), arity_[v]);  // neither tests v
  if (lf && value(f) == 1.0) return sumOut(g, v);
  if (lg && value(g) == 1.0) return sumOut(f, v);
  if (f > g) std::swap(f, g);
  const uint32_t tag = kSumProduct | (static_cast<uint32_t>(v) << 8);
  NodeId r;
  if (cacheLookup(tag, f, g, &r)) return r;
  const int ar = arity_[top];
  const bool tf = !isLeaf(f) && var(f) == top, tg = !isLeaf(g) && var(g) == top;
  if (top == v) {
    r = mul(tf ? child(f, 0) : f, tg ? child(g, 0) : g);
    for (int i = 1; i < ar; ++i) r = add(r, mul(tf ? child(f, i) : f, tg ? child(g, i) : g));
  } else {
    Kids kids(ar), kg(ar);
    for (int i = 0; i < ar; ++i) {
      kids.p[i] = tf ? child(f, i) : f;
      kg.p[i] = tg ? child(g, i) : g;
      prefetch(tag, std::min(kids.p[i], kg.p[i]), std::max(kids.p[i], kg.p[i]));
    }
    for (int i = 0; i < ar; ++i) kids.p[i] = sumProduct(kids.p[i], kg.p[i], v);
    r = makeNode(top, kids.p);
  }
  cacheStore(tag, f, g, r);
  return r;
}

NodeId Manager::restrict(NodeId f, int v, int val) {
  if (isLeaf(f) || var(f) > v) return f;
  if (var(f) == v) return child(f, val);
  const uint32_t tag = kRestrict | (static_cast<uint32_t>(v) << 8);
  NodeId r;
  if (cacheLookup(tag, f, static_cast<NodeId>(val), &r)) return r;
  const int top = var(f);
  Kids kids(arity_[top]);
  for (int i = 0; i < arity_[top]; ++i) kids.p[i] = restrict(child(f, i), v, val);
  r = makeNode(top, kids.p);
  cacheStore(tag, f, static_cast<NodeId>(val), r);
  return r;
}

NodeId Manager::abstract(NodeId f, int v, bool sum) {
  if (isLeaf(f) || var(f) > v) return sum ? scale(f, arity_[v]) : f;
  const uint32_t tag = (sum ? kSum : kMax) | (static_cast<uint32_t>(v) << 8);
  NodeId r;
  if (cacheLookup(tag, f, 0, &r)) return r;
  const int top = var(f);
  if (top == v) {
    r = child(f, 0);
    for (int i = 1; i < arity_[top]; ++i)
      r = apply(sum ? Op::Add : Op::Max, r, child(f, i));
  } else {
    Kids kids(arity_[top]);
    for (int i = 0; i < arity_[top]; ++i) kids.p[i] = abstract(child(f, i), v, sum);
    r = makeNode(top, kids.p);
  }
  cacheStore(tag, f, 0, r);
  return r;
}

NodeId Manager::sumOut(NodeId f, int v) { return abstract(f, v, true); }
NodeId Manager::maxOut(NodeId f, int v) { return abstract(f, v, false); }

NodeId Manager::rename(NodeId f, const std::vector<int>& var_map) {
  // Fast path: if the map keeps the order of f's variables, the diagram is rebuilt node by
  // node; otherwise each node is re-expanded through indicators (any order).
  auto target = [&](int v) {
    return v < static_cast<int>(var_map.size()) && var_map[v] >= 0 ? var_map[v] : v;
  };
  bool monotone = true;
  int prev = -1;
  for (int v : support(f)) {
    if (target(v) <= prev || arity_[target(v)] != arity_[v]) monotone = false;
    prev = target(v);
  }
  std::unordered_map<NodeId, NodeId> memo;
  if (monotone) {
    std::function<NodeId(NodeId)> direct = [&](NodeId x) -> NodeId {
      if (isLeaf(x)) return x;
      auto it = memo.find(x);
      if (it != memo.end()) return it->second;
      std::vector<NodeId> kids(arity_[var(x)]);
      for (int i = 0; i < arity_[var(x)]; ++i) kids[i] = direct(child(x, i));
      NodeId r = node(target(var(x)), kids);
      memo[x] = r;
      return r;
    };
    return direct(f);
  }
  std::function<NodeId(NodeId)> rec = [&](NodeId x) -> NodeId {
    if (isLeaf(x)) return x;
    auto it = memo.find(x);
    if (it != memo.end()) return it->second;
    const int v = var(x);
    const int to = v < static_cast<int>(var_map.size()) && var_map[v] >= 0 ? var_map[v] : v;
    if (arity_[to] != arity_[v])
      throw std::invalid_argument("dd::Manager::rename: arity of " + var_names_[v] +
                                  " and " + var_names_[to] + " differ");
    NodeId r = constant(0.0);
    for (int i = 0; i < arity_[v]; ++i) r = add(r, mul(indicator(to, i), rec(child(x, i))));
    memo[x] = r;
    return r;
  };
  return rec(f);
}

NodeId Manager::mapLeaves(NodeId f, const std::function<double(double)>& fn) {
  std::unordered_map<NodeId, NodeId> memo;
  std::function<NodeId(NodeId)> rec = [&](NodeId x) -> NodeId {
    auto it = memo.find(x);
    if (it != memo.end()) return it->second;
    NodeId r;
    if (isLeaf(x)) {
      r = constant(fn(value(x)));
    } else {
      std::vector<NodeId> kids(arity_[var(x)]);
      for (int i = 0; i < arity_[var(x)]; ++i) kids[i] = rec(child(x, i));
      r = node(var(x), kids);
    }
    memo[x] = r;
    return r;
  };
  return rec(f);
}

NodeId Manager::approximate(NodeId f, double tolerance, double* max_error, bool grid) {
  if (max_error) *max_error = 0;
  if (tolerance <= 0 || isLeaf(f)) return f;
  std::vector<NodeId> order, leaf_ids;  // internal nodes and leaves reachable from f
  {
    std::vector<char> seen(nodes_.size(), 0);
    std::vector<NodeId> stack{f};
    while (!stack.empty()) {
      NodeId x = stack.back();
      stack.pop_back();
      if (seen[x]) continue;
      seen[x] = 1;
      if (isLeaf(x)) {
        leaf_ids.push_back(x);
      } else {
        order.push_back(x);
        for (int i = 0; i < arity_[var(x)]; ++i) stack.push_back(child(x, i));
      }
    }
  }
  std::vector<double> leaves;
  for (NodeId x : leaf_ids) leaves.push_back(value(x));
  std::sort(leaves.begin(), leaves.end());
  std::vector<double> mid(leaves.size());
  double err = 0;
  // Grid steps are powers of two (the largest <= tolerance): integer-valued costs stay exact
  // and sums of grid values stay on the grid.
  if (grid) tolerance = std::ldexp(1.0, std::ilogb(tolerance));
  for (size_t i = 0; grid && i < leaves.size(); ++i) {
    mid[i] = std::nearbyint(leaves[i] / tolerance) * tolerance;
    err = std::max(err, std::fabs(mid[i] - leaves[i]));
  }
  for (size_t i = 0; !grid && i < leaves.size();) {
    size_t j = i;
    while (j + 1 < leaves.size() && leaves[j + 1] - leaves[i] <= tolerance) ++j;
    const double m = 0.5 * (leaves[i] + leaves[j]);
    for (size_t k = i; k <= j; ++k) mid[k] = m;
    err = std::max(err, std::max(m - leaves[i], leaves[j] - m));
    i = j + 1;
  }
  // The midpoints are leaves too, so the snapping of constant() may move them by snap / 2.
  if (max_error) *max_error = err + 0.5 * snap_;
  // Rebuild bottom-up in id order (a child's id is below its parent's), memo by old id.
  std::sort(order.begin(), order.end());
  std::unordered_map<NodeId, NodeId> leaf_map;
  for (NodeId x : leaf_ids)
    leaf_map.emplace(x, constant(mid[std::lower_bound(leaves.begin(), leaves.end(), value(x)) -
                                     leaves.begin()]));
  std::vector<NodeId> memo(order.empty() ? 0 : order.back() + 1, kEmpty);
  auto mapped = [&](NodeId x) { return isLeaf(x) ? leaf_map.at(x) : memo[x]; };
  std::vector<NodeId> kids;
  for (NodeId x : order) {
    const int v = var(x);
    kids.resize(arity_[v]);
    for (int i = 0; i < arity_[v]; ++i) kids[i] = mapped(child(x, i));
    memo[x] = makeNode(v, kids.data());
  }
  return mapped(f);
}


size_t Manager::collect(const std::vector<NodeId*>& roots) {
  std::vector<char> live(nodes_.size(), 0);
  std::vector<NodeId> stack;
  for (NodeId* r : roots) stack.push_back(*r);
  while (!stack.empty()) {
    NodeId x = stack.back();
    stack.pop_back();
    if (live[x]) continue;
    live[x] = 1;
    if (!isLeaf(x))
      for (int i = 0; i < arity_[var(x)]; ++i) stack.push_back(child(x, i));
  }
  // Children always have smaller ids than their parents, so one pass in id order renumbers,
  // in place (a kept node's new id is never above its old one).
  std::vector<NodeId> remap(nodes_.size(), kEmpty);
  size_t kept = 0, kids = 0;
  for (NodeId id = 0; id < nodes_.size(); ++id) {
    if (!live[id]) continue;
    Node n = nodes_[id];
    if (n.var >= 0) {
      const uint32_t first = static_cast<uint32_t>(kids);
      n.k[0] = remap[n.k[0]];
      n.k[1] = remap[n.k[1]];
      for (int i = 2; i < arity_[n.var]; ++i) children_[kids++] = remap[children_[n.first + i - 2]];
      n.first = first;
    }
    remap[id] = static_cast<NodeId>(kept);
    nodes_[kept++] = n;
  }
  nodes_.resize(kept);
  children_.resize(kids);
  // The table keeps its size (the next collection comes when as many nodes exist again), so
  // no growth steps are repeated between collections; it only grows past that.
  size_t cap = table_.size();
  while (cap < nodes_.size() * 2 + 2) cap *= 2;
  if (cap == table_.size())
    std::fill(table_.begin(), table_.end(), std::make_pair(kEmpty, uint32_t(0)));
  else
    table_.assign(cap, {kEmpty, 0});
  table_used_ = nodes_.size();
  rehash();
  // Results in the cache name dead or renumbered nodes: start it afresh, sized to what lives.
  const size_t entries = std::min(std::max(table_.size() / 2, kMinCache), kMaxCache);
  if (entries == cache_.size())
    std::fill(cache_.begin(), cache_.end(), CacheEntry());
  else
    HugeVector<CacheEntry>(entries).swap(cache_);
  for (NodeId* r : roots) *r = remap[*r];
  return nodes_.size();
}

}  // namespace dd
}  // namespace sigma
