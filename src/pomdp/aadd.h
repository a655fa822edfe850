// Affine algebraic decision diagrams (AADDs; Sanner & McAllester, IJCAI 2005) beside the ADD
// package (pomdp/add.h), over the same variables (index = level, 0 on top, any arity).
//
// An edge <c, b, n> denotes c + b * f_n. There is one terminal (id 0, f_0 = 0, its edges
// carry b = 0). Every other node is normalised: the functions its child edges denote have
// minimum 0 and maximum 1 over all assignments (so f_n ranges exactly over [0, 1] and an
// edge's range is [c, c + b]), and every child edge has b >= 0 (a child that would need a
// negative scale is stored as its complement 1 - f). The unique table matches the normalised
// c and b of the child edges within a tolerance (setTolerance; hashed by grid cell, both cells
// probed near a cell boundary), so functions equal up to round-off share one node; nodes are
// unique, so equal normalised functions have equal ids. (Rounding the stored coefficients to a
// grid instead does not work: the rounding error itself reaches the coefficients of the nodes
// built from them, which then round to neighbouring grid points, and traffic_inst's partial
// sums grew 1000x.) Sums of terms on
// different variables cost one node per variable (an ADD needs one leaf per distinct sum).
//
// The operations normalise their operands before the cache lookup, as the paper does:
// f + g = c_f + c_g + b_f (F + (b_g / b_f) G); f x g = b_f b_g (c_f/b_f + F)(c_g/b_g + G);
// max / min / >= shift and scale g by f's edge; max / min return at once when the ranges of
// the operands do not overlap. Node ids stay valid until collect(), which renumbers.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pomdp/add.h"

namespace sigma {
namespace aadd {

using NodeId = uint32_t;

struct Edge {
  double c = 0, b = 0;
  NodeId n = 0;  // 0 = the terminal: the constant c
};
inline bool operator==(const Edge& x, const Edge& y) {
  return x.n == y.n && x.c == y.c && x.b == y.b;
}

class Manager {
 public:
  // One entry per variable: its arity (>= 2).
  explicit Manager(std::vector<int> arities);
  // The variables (arities) of an ADD manager.
  static std::vector<int> aritiesOf(const dd::Manager& m);

  int numVars() const { return int(arity_.size()); }
  int arity(int v) const { return arity_[v]; }

  // Two nodes are the same when their child edges have the same ids and normalised c, b
  // within tol (default 2^-36 ~ 1.5e-11); the error this adds at a node is <= 2 tol of the
  // range of the edge above it.
  void setTolerance(double tol);

  static Edge constant(double v) { return Edge{v, 0, 0}; }
  // The unique normalised node testing var with these children (each child's variables below
  // var), as an edge; returns the child itself when all children are equal.
  Edge node(int var, const std::vector<Edge>& kids);
  // A node whose children's range is <= zero_range + 1e-13 x its magnitude is a constant.
  void setZeroRange(double r) { zero_range_ = r; }
  Edge indicator(int var, int value);  // 1 where var == value

  bool isConstant(const Edge& f) const { return f.n == 0; }
  int var(NodeId n) const { return nodes_[n].var; }
  // Child edge i of node n (normalised, b >= 0).
  const Edge& child(NodeId n, int i) const { return kids_[nodes_[n].first + i]; }

  Edge add(Edge f, Edge g);
  Edge sub(Edge f, Edge g) { return add(f, scale(g, -1.0)); }
  Edge mul(Edge f, Edge g);
  Edge max(Edge f, Edge g) { return extremum(f, g, true); }
  Edge min(Edge f, Edge g) { return extremum(f, g, false); }
  // 1 where f >= g - tie, else 0; tie = 1e-9 x max(1, |f|, |g|) absorbs the round-off
  // between values that are equal in exact arithmetic.
  Edge greaterEq(Edge f, Edge g);
  static Edge scale(Edge f, double s) {
    return s == 0 || f.n == 0 ? Edge{f.c * s, 0, 0} : Edge{f.c * s, f.b * s, f.n};
  }
  // The same function with b >= 0 (the canonical form: one node per function up to c + b f).
  Edge positive(Edge f);
  static Edge plus(Edge f, double s) { return Edge{f.c + s, f.b, f.n}; }

  Edge restrict(Edge f, int var, int value);
  Edge sumOut(Edge f, int var);
  // sum_v f|var=v x g|var=v (one variable-elimination step).
  Edge sumProduct(Edge f, Edge g, int var);
  // Each variable v replaced by map[v] (-1 = keep); the map must keep the order of the
  // variables f tests (e.g. x -> x' with x' right below x), else std::invalid_argument.
  Edge rename(Edge f, const std::vector<int>& map);

  double evaluate(Edge f, const std::vector<int>& assignment) const;
  // Exact range of f (every node ranges over exactly [0, 1]).
  static double maxValue(const Edge& f) { return f.n ? f.c + (f.b > 0 ? f.b : 0) : f.c; }
  static double minValue(const Edge& f) { return f.n ? f.c + (f.b < 0 ? f.b : 0) : f.c; }
  // The mean of f x g over all assignments (uniformly weighted), by a memoised recursion over
  // node pairs (no product diagram: init x V summed out over 2^32 states would multiply the
  // product's round-off by 2^32).
  double meanProduct(Edge f, Edge g) const;
  // max_x |f(x) - g(x)|.
  double maxAbsDiff(Edge f, Edge g);

  // Conversions: an ADD of the same variables (dd variable i = AADD variable i).
  Edge fromAdd(const dd::Manager& m, dd::NodeId f);
  dd::NodeId toAdd(dd::Manager* m, Edge f);

  size_t size(Edge f) const;                    // nodes + the terminal reachable from f
  size_t size(const std::vector<Edge>& roots) const;
  size_t numNodes() const { return nodes_.size(); }
  size_t peakNodes() const { return peak_nodes_; }
  // Creating a node while numNodes() >= limit throws dd::NodeLimitExceeded (0 = no limit).
  void setNodeLimit(size_t limit) { node_limit_ = limit; }
  // Keeps what is reachable from *roots (renumbered in place); clears the cache. Returns the
  // number of nodes kept.
  size_t collect(const std::vector<Edge*>& roots);
  size_t cacheLookups() const { return lookups_; }
  size_t cacheHits() const { return hits_; }

 private:
  struct Node {
    int32_t var;     // -1 for the terminal
    uint32_t first;  // index of child 0 in kids_
  };
  enum OpTag : uint32_t {
    kAdd = 1, kMul, kMax, kMin, kGe, kLe, kRestrict, kSumOut, kCompl, kRename
  };
  struct CacheEntry {
    uint32_t tag = 0;  // 0 = empty
    NodeId f = 0, g = 0;
    double p = 0, q = 0;
    Edge r;
  };
  NodeId findOrAdd(int var, const Edge* kids);
  Edge makeNode(int var, const Edge* kids);  // node() without the argument checks
  void growTable();
  void insert(NodeId id);
  uint64_t hashNode(int var, const Edge* kids, const int64_t* cells) const;
  bool lookup(uint32_t tag, NodeId f, NodeId g, double p, double q, Edge* out);
  void store(uint32_t tag, NodeId f, NodeId g, double p, double q, const Edge& r);
  void sizeCache();
  // Child edge i of f at variable v (f itself when f does not test v), scaled by f's edge.
  Edge cofactor(const Edge& f, int v, int i) const;
  int top(const Edge& f) const { return f.n ? nodes_[f.n].var : 1 << 30; }

  Edge addRec(NodeId f, NodeId g, double r);
  Edge mulRec(NodeId f, double p, NodeId g, double q);
  Edge extremum(Edge f, Edge g, bool is_max);
  Edge extremumRec(NodeId f, Edge g, bool is_max);
  Edge thresholdRec(NodeId f, double t);  // 1 where f_n >= t
  Edge complement(NodeId f);
  Edge restrictRec(NodeId f, int var, int value);
  Edge sumOutRec(NodeId f, int var);
  Edge renameRec(NodeId f);
  // The edge g with its node's function replaced by h: g.c + g.b * (h.c + h.b f_h).
  static Edge compose(const Edge& g, const Edge& h) {
    return h.n ? Edge{g.c + g.b * h.c, g.b * h.b, h.n} : Edge{g.c + g.b * h.c, 0, 0};
  }

  std::vector<int> arity_;
  std::vector<Node> nodes_;
  std::vector<Edge> kids_;
  std::vector<NodeId> table_;  // open addressing, 0 = empty (the terminal is never in it)
  size_t table_used_ = 0;
  std::vector<CacheEntry> cache_;
  size_t lookups_ = 0, hits_ = 0, peak_nodes_ = 0, node_limit_ = 0;
  double tol_ = 0, inv_grid_ = 0, zero_range_ = 0;
  const std::vector<int>* rename_map_ = nullptr;
  uint32_t rename_serial_ = 0;
};

}  // namespace aadd
}  // namespace sigma
