// Read-only queries on a decision diagram (add.h): evaluation at an assignment, the largest
// difference of two diagrams, the leaf range, the support, node counts.
#include <algorithm>
#include <climits>
#include <cmath>
#include <functional>
#include <vector>

#include "pomdp/add.h"

namespace sigma {
namespace dd {

double Manager::evaluate(NodeId f, const std::vector<int>& assignment) const {
  while (!isLeaf(f)) {
    const int v = var(f);
    if (v >= static_cast<int>(assignment.size()) || assignment[v] < 0 ||
        assignment[v] >= arity_[v])
      throw std::out_of_range("dd::Manager::evaluate: no valid value for " + var_names_[v]);
    f = child(f, assignment[v]);
  }
  return value(f);
}

namespace {
template <class Visit>
void forEachNode(const std::vector<NodeId>& roots, size_t n, Visit visit,
                 const std::function<void(NodeId, std::vector<NodeId>*)>& push_kids) {
  std::vector<char> seen(n, 0);
  std::vector<NodeId> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    NodeId x = stack.back();
    stack.pop_back();
    if (seen[x]) continue;
    seen[x] = 1;
    visit(x);
    push_kids(x, &stack);
  }
}
}  // namespace

#define SIGMA_DD_WALK(roots, body)                                                  \
  forEachNode(roots, nodes_.size(), [&](NodeId x) { (void)x; body; },                        \
              [&](NodeId x, std::vector<NodeId>* st) {                              \
                if (!isLeaf(x))                                                     \
                  for (int i = 0; i < arity_[var(x)]; ++i) st->push_back(child(x, i)); \
              })

double Manager::maxAbsDiff(NodeId f, NodeId g) const {
  std::unordered_map<uint64_t, double> memo;
  std::function<double(NodeId, NodeId)> rec = [&](NodeId a, NodeId b) -> double {
    if (a == b) return 0.0;
    const bool la = isLeaf(a), lb = isLeaf(b);
    if (la && lb) return std::fabs(value(a) - value(b));
    const uint64_t key = (static_cast<uint64_t>(a) << 32) | b;
    auto it = memo.find(key);
    if (it != memo.end()) return it->second;
    const int va = la ? INT_MAX : var(a), vb = lb ? INT_MAX : var(b);
    const int top = std::min(va, vb);
    double m = 0;
    for (int i = 0; i < arity_[top]; ++i)
      m = std::max(m, rec(va == top ? child(a, i) : a, vb == top ? child(b, i) : b));
    memo.emplace(key, m);
    return m;
  };
  return rec(f, g);
}

double Manager::maxLeaf(NodeId f) const {
  double m = -HUGE_VAL;
  SIGMA_DD_WALK(std::vector<NodeId>{f}, if (isLeaf(x)) m = std::max(m, value(x)));
  return m;
}

double Manager::minLeaf(NodeId f) const {
  double m = HUGE_VAL;
  SIGMA_DD_WALK(std::vector<NodeId>{f}, if (isLeaf(x)) m = std::min(m, value(x)));
  return m;
}

std::vector<int> Manager::support(NodeId f) const {
  std::vector<char> uses(arity_.size(), 0);
  SIGMA_DD_WALK(std::vector<NodeId>{f}, if (!isLeaf(x)) uses[var(x)] = 1);
  std::vector<int> out;
  for (size_t v = 0; v < uses.size(); ++v)
    if (uses[v]) out.push_back(static_cast<int>(v));
  return out;
}

bool Manager::dependsOn(NodeId f, int v) const {
  bool found = false;
  SIGMA_DD_WALK(std::vector<NodeId>{f}, if (!isLeaf(x) && var(x) == v) found = true);
  return found;
}

size_t Manager::size(const std::vector<NodeId>& roots) const {
  size_t count = 0;
  SIGMA_DD_WALK(roots, ++count);
  return count;
}

size_t Manager::size(NodeId f) const { return size(std::vector<NodeId>{f}); }

#undef SIGMA_DD_WALK

}  // namespace dd
}  // namespace sigma
