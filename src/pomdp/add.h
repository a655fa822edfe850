// A compact algebraic decision diagram (ADD) package with multi-valued variables (Debian has
// no CUDD): hash-consed nodes (unique table), a lossy operation cache that grows with the node
// count, apply (+ - x / max min >=), restrict, sum-out / max-out, a fused sum-of-product
// (variable elimination step), renaming, evaluation, APRICODD-style leaf merging, and a
// compacting garbage collector.
//
// Variables are created in the order they are added: variable 0 is tested first (the root
// side). A node tests one variable and has one child per value (its arity); a leaf holds a
// double. Nodes are reduced (no node has all children equal) and unique, so equal functions
// have equal ids. Ids stay valid until collect(), which renumbers the nodes it keeps.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pomdp/huge_alloc.h"

namespace sigma {
namespace dd {

using NodeId = uint32_t;


struct NodeLimitExceeded : std::length_error {
  using std::length_error::length_error;
};

enum class Op : uint8_t { Add, Sub, Mul, Div, Max, Min, GreaterEq };

class Manager {
 public:
  Manager();

  // Appends a variable below all existing ones; returns its index (= its level).
  int addVar(const std::string& name, int arity);
  int numVars() const { return static_cast<int>(arity_.size()); }
  int arity(int var) const { return arity_[var]; }
  const std::string& varName(int var) const { return var_names_[var]; }

  NodeId constant(double v);
  // Leaf values are rounded to multiples of 2^-k, the largest power of two <= `step` (0 =
  // exact, the default), so that values equal up to floating-point round-off share one leaf;
  // |error| <= step / 2 per operation; integers stay exact.
  void setLeafSnap(double step) {
    snap_ = step > 0 ? std::ldexp(1.0, -(snap_exp_ = -std::ilogb(step))) : 0;
    if (step > 0 && snap_ > step) snap_ = std::ldexp(1.0, -(++snap_exp_));
  }
  double leafSnap() const { return snap_; }
  // The reduced, unique node testing `var` with these children (each child's variable must be
  // below `var`); returns children[0] when all children are equal.
  NodeId node(int var, const std::vector<NodeId>& children);
  // 1 where var == value, 0 elsewhere.
  NodeId indicator(int var, int value);

  bool isLeaf(NodeId f) const { return nodes_[f].var < 0; }
  double value(NodeId f) const { return nodes_[f].leafValue(); }
  int var(NodeId f) const { return nodes_[f].var; }
  // The first two children are stored in the node itself (one memory access for a binary
  // node), the others in children_.
  NodeId child(NodeId f, int i) const {
    const Node& n = nodes_[f];
    return i < 2 ? n.k[i] : children_[n.first + i - 2];
  }

  NodeId apply(Op op, NodeId f, NodeId g);
  NodeId add(NodeId f, NodeId g) { return apply(Op::Add, f, g); }
  NodeId mul(NodeId f, NodeId g) { return apply(Op::Mul, f, g); }
  NodeId max(NodeId f, NodeId g) { return apply(Op::Max, f, g); }
  NodeId min(NodeId f, NodeId g) { return apply(Op::Min, f, g); }
  NodeId scale(NodeId f, double c) { return mul(f, constant(c)); }

  // f with var fixed to value.
  NodeId restrict(NodeId f, int var, int value);
  // sum_v f|var=v and max_v f|var=v.
  NodeId sumOut(NodeId f, int var);
  NodeId maxOut(NodeId f, int var);
  // sum_v (f x g)|var=v without building f x g above var (the product-then-sum-out step of
  // variable elimination fused into one cached recursion).
  NodeId sumProduct(NodeId f, NodeId g, int var);
  // f with each variable v replaced by var_map[v] (any permutation-like map; -1 = keep).
  NodeId rename(NodeId f, const std::vector<int>& var_map);
  // Applies fn to every leaf (uncached between calls).
  NodeId mapLeaves(NodeId f, const std::function<double(double)>& fn);
  // APRICODD-style approximation: the sorted leaf values of f are split into groups whose range
  // is <= tolerance, and each leaf is replaced by its group's midpoint; the result differs
  // from f by at most tolerance / 2 everywhere; *max_error (if given) = the largest change
  // actually made (half the widest merged group's range).
  // grid = true: each leaf is rounded to the nearest multiple of 2^k, the largest power of two
  // <= tolerance, instead (also |change| <= tolerance / 2; integers stay exact when 2^k <= 1,
  // and sums of grid values stay on the grid, so additive value functions keep few distinct
  // partial sums).
  NodeId approximate(NodeId f, double tolerance, double* max_error = nullptr, bool grid = false);

  // f at a full assignment (indexed by variable; only the variables f tests are read).
  double evaluate(NodeId f, const std::vector<int>& assignment) const;
  // max_x |f(x) - g(x)| without building f - g (a memoised walk over the node pairs).
  double maxAbsDiff(NodeId f, NodeId g) const;
  // Largest and smallest leaf of f.
  double maxLeaf(NodeId f) const;
  double minLeaf(NodeId f) const;
  // True if f tests var.
  bool dependsOn(NodeId f, int var) const;
  // Variables f tests (sorted).
  std::vector<int> support(NodeId f) const;

  size_t size(NodeId f) const;                        // nodes + leaves reachable from f
  size_t size(const std::vector<NodeId>& roots) const;  // shared count
  size_t numNodes() const { return nodes_.size(); }
  // Node budget: creating a node while numNodes() >= limit throws NodeLimitExceeded (the
  // manager stays consistent; collect() and retry, or give up). 0 = no limit.
  void setNodeLimit(size_t limit) { node_limit_ = limit; }
  size_t nodeLimit() const { return node_limit_; }
  size_t peakNodes() const { return peak_nodes_; }

  // Keeps only what is reachable from *roots, renumbering them in place; clears the cache
  // (and sizes it to the live nodes). Returns the number of nodes kept.
  size_t collect(const std::vector<NodeId*>& roots);
  // Operation-cache statistics since construction (lookups, hits).
  size_t cacheLookups() const { return cache_lookups_; }
  size_t cacheHits() const { return cache_hits_; }

 private:
  struct Node {
    int32_t var;     // -1 for a leaf
    uint32_t first;  // index in children_ of child 2 (arity > 2)
    NodeId k[2];     // children 0 and 1; a leaf's value (the bits of a double)
    double leafValue() const {
      double v;
      std::memcpy(&v, k, sizeof v);
      return v;
    }
  };
  struct CacheEntry {
    NodeId f = 0, g = 0, result = 0;
    uint32_t tag = 0;  // op | (extra << 8), 0 = empty
  };
  uint64_t hashNode(int var, const NodeId* kids, double v) const;
  NodeId findOrAdd(int var, const NodeId* kids, double v);
  void growTable();
  void rehash();  // inserts every node into the (empty) table_
  bool cacheLookup(uint32_t tag, NodeId f, NodeId g, NodeId* out);
  // Hints the CPU to load the nodes and the cache slot a coming apply(f, g) reads.
  void prefetch(uint32_t tag, NodeId f, NodeId g) const;
  void resizeCache(size_t entries);
  // node() without the argument checks (internal callers build valid children).
  NodeId makeNode(int var, const NodeId* kids);
  void cacheStore(uint32_t tag, NodeId f, NodeId g, NodeId r);
  NodeId abstract(NodeId f, int var, bool sum);
  static double applyLeaf(Op op, double a, double b);

  std::vector<int> arity_;
  std::vector<std::string> var_names_;
  HugeVector<Node> nodes_;
  HugeVector<NodeId> children_;
  // Open addressing; each slot holds a node id and the high 32 bits of its hash (so most
  // mismatching probes never touch nodes_); id kEmpty = free.
  HugeVector<std::pair<NodeId, uint32_t>> table_;
  size_t table_used_ = 0;
  HugeVector<CacheEntry> cache_;  // power-of-two size, grows with the node count
  size_t peak_nodes_ = 0;
  size_t node_limit_ = 0;
  size_t cache_lookups_ = 0, cache_hits_ = 0;
  double snap_ = 0;
  int snap_exp_ = 0;
};

}  // namespace dd
}  // namespace sigma
