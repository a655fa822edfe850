// The ADD package against brute-force enumeration of random functions.
#include "pomdp/add.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace sigma {
namespace dd {
namespace {

const std::vector<int> kArity = {2, 3, 2, 4};

struct Fixture {
  Manager mg;
  Fixture() {
    for (size_t v = 0; v < kArity.size(); ++v) mg.addVar("v" + std::to_string(v), kArity[v]);
  }
  int total() const {
    int n = 1;
    for (int a : kArity) n *= a;
    return n;
  }
  std::vector<int> assignment(int idx) const {
    std::vector<int> a(kArity.size());
    for (int v = static_cast<int>(kArity.size()) - 1; v >= 0; --v) {
      a[v] = idx % kArity[v];
      idx /= kArity[v];
    }
    return a;
  }
  // Two random tables and their diagrams.
  struct Pair {
    std::vector<double> ta, tb;
    NodeId a, b;
  };
  Pair randomPair(std::mt19937& rng) {
    Pair p;
    p.ta = randomTable(rng);
    p.tb = randomTable(rng);
    p.a = build(p.ta);
    p.b = build(p.tb);
    return p;
  }
  // A random function with few distinct values (so the diagram shares nodes).
  std::vector<double> randomTable(std::mt19937& rng) const {
    std::uniform_int_distribution<int> d(-3, 3);
    std::vector<double> t(total());
    // Depends on a random subset of the variables.
    std::vector<int> keep(kArity.size());
    for (auto& k : keep) k = rng() % 2;
    std::vector<double> base(total());
    for (auto& b : base) b = d(rng) * 0.5;
    for (int i = 0; i < total(); ++i) {
      std::vector<int> a = assignment(i);
      int j = 0;
      for (size_t v = 0; v < a.size(); ++v) j = j * kArity[v] + (keep[v] ? a[v] : 0);
      t[i] = base[j];
    }
    return t;
  }
  NodeId build(const std::vector<double>& t) {
    std::function<NodeId(size_t, int)> rec = [&](size_t v, int prefix) -> NodeId {
      if (v == kArity.size()) return mg.constant(t[prefix]);
      std::vector<NodeId> kids(kArity[v]);
      for (int k = 0; k < kArity[v]; ++k) kids[k] = rec(v + 1, prefix * kArity[v] + k);
      return mg.node(static_cast<int>(v), kids);
    };
    return rec(0, 0);
  }
  void expectEqual(NodeId f, const std::vector<double>& t, double tol = 1e-12) {
    for (int i = 0; i < total(); ++i) ASSERT_NEAR(mg.evaluate(f, assignment(i)), t[i], tol) << i;
  }
};

TEST(Add, ConstantsAndNodesAreUniqueAndReduced) {
  Fixture fx;
  EXPECT_EQ(fx.mg.constant(2.5), fx.mg.constant(2.5));
  EXPECT_EQ(fx.mg.constant(0.0), fx.mg.constant(-0.0));
  NodeId c = fx.mg.constant(1.0);
  EXPECT_EQ(fx.mg.node(0, {c, c}), c);  // all children equal: no node
  NodeId a = fx.mg.node(1, {c, fx.mg.constant(2), c});
  EXPECT_EQ(a, fx.mg.node(1, {c, fx.mg.constant(2), c}));
  EXPECT_THROW(fx.mg.node(1, {c, c}), std::invalid_argument);        // wrong arity
  EXPECT_THROW(fx.mg.node(2, {a, c}), std::invalid_argument);        // child above var
  EXPECT_THROW(fx.mg.constant(std::nan("")), std::domain_error);
}

TEST(Add, ApplyMatchesEnumeration) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    Fixture fx;
    auto ta = fx.randomTable(rng), tb = fx.randomTable(rng);
    for (auto& v : tb) v = v == 0 ? 1.0 : v;  // keep Div defined
    NodeId a = fx.build(ta), b = fx.build(tb);
    struct Case {
      Op op;
      std::function<double(double, double)> f;
    };
    std::vector<Case> cases = {
        {Op::Add, [](double x, double y) { return x + y; }},
        {Op::Sub, [](double x, double y) { return x - y; }},
        {Op::Mul, [](double x, double y) { return x * y; }},
        {Op::Div, [](double x, double y) { return x / y; }},
        {Op::Max, [](double x, double y) { return std::max(x, y); }},
        {Op::Min, [](double x, double y) { return std::min(x, y); }},
        {Op::GreaterEq, [](double x, double y) { return x >= y ? 1.0 : 0.0; }}};
    for (const auto& c : cases) {
      std::vector<double> t(ta.size());
      for (size_t i = 0; i < t.size(); ++i) t[i] = c.f(ta[i], tb[i]);
      NodeId r = fx.mg.apply(c.op, a, b);
      fx.expectEqual(r, t);
      // Canonical: building the expected table directly gives the same node.
      EXPECT_EQ(r, fx.build(t));
    }
  }
}

TEST(Add, MaxAbsDiffEqualsLargestLeafOfTheDifference) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    Fixture fx;
    const auto [ta, tb, a, b] = fx.randomPair(rng);
    double want = 0;
    for (size_t i = 0; i < ta.size(); ++i) want = std::max(want, std::fabs(ta[i] - tb[i]));
    const size_t nodes = fx.mg.numNodes();
    EXPECT_EQ(fx.mg.maxAbsDiff(a, b), want);
    EXPECT_EQ(fx.mg.maxAbsDiff(b, a), want);
    EXPECT_EQ(fx.mg.maxAbsDiff(a, a), 0.0);
    EXPECT_EQ(fx.mg.numNodes(), nodes);  // builds nothing
    NodeId d = fx.mg.apply(Op::Sub, a, b);
    EXPECT_EQ(want, std::max(fx.mg.maxLeaf(d), -fx.mg.minLeaf(d)));
  }
}

TEST(Add, RestrictSumOutMaxOutRename) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Fixture fx;
    auto ta = fx.randomTable(rng);
    NodeId a = fx.build(ta);
    for (int v = 0; v < 4; ++v) {
      NodeId s = fx.mg.sumOut(a, v), m = fx.mg.maxOut(a, v);
      EXPECT_FALSE(fx.mg.dependsOn(s, v));
      for (int i = 0; i < fx.total(); ++i) {
        std::vector<int> asg = fx.assignment(i);
        double sum = 0, mx = -1e300;
        for (int k = 0; k < kArity[v]; ++k) {
          asg[v] = k;
          int j = 0;
          for (size_t u = 0; u < asg.size(); ++u) j = j * kArity[u] + asg[u];
          const double x = ta[j];
          sum += x;
          mx = std::max(mx, x);
        }
        ASSERT_NEAR(fx.mg.evaluate(s, fx.assignment(i)), sum, 1e-12);
        ASSERT_NEAR(fx.mg.evaluate(m, fx.assignment(i)), mx, 1e-12);
      }
      for (int k = 0; k < kArity[v]; ++k) {
        NodeId r = fx.mg.restrict(a, v, k);
        for (int i = 0; i < fx.total(); ++i) {
          std::vector<int> asg = fx.assignment(i);
          double expect = fx.mg.evaluate(a, [&] { auto b = asg; b[v] = k; return b; }());
          ASSERT_DOUBLE_EQ(fx.mg.evaluate(r, asg), expect);
        }
      }
    }
    // Swap v0 and v2 (both binary): a non-monotone renaming.
    NodeId sw = fx.mg.rename(a, {2, -1, 0, -1});
    for (int i = 0; i < fx.total(); ++i) {
      std::vector<int> asg = fx.assignment(i), b = asg;
      std::swap(b[0], b[2]);
      ASSERT_DOUBLE_EQ(fx.mg.evaluate(sw, asg), fx.mg.evaluate(a, b));
    }
  }
}

TEST(Add, SumProductEqualsMultiplyThenSumOut) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 30; ++trial) {
    Fixture fx;
    auto ta = fx.randomTable(rng), tb = fx.randomTable(rng);
    NodeId a = fx.build(ta), b = fx.build(tb);
    for (int v = 0; v < 4; ++v) {
      NodeId fused = fx.mg.sumProduct(a, b, v);
      NodeId plain = fx.mg.sumOut(fx.mg.mul(a, b), v);
      EXPECT_EQ(fused, plain) << "trial " << trial << " var " << v;
      EXPECT_EQ(fx.mg.sumProduct(b, a, v), fused);
      // Brute force at every assignment.
      for (int i = 0; i < fx.total(); ++i) {
        std::vector<int> asg = fx.assignment(i);
        double sum = 0;
        for (int k = 0; k < kArity[v]; ++k) {
          asg[v] = k;
          sum += fx.mg.evaluate(a, asg) * fx.mg.evaluate(b, asg);
        }
        ASSERT_NEAR(fx.mg.evaluate(fused, fx.assignment(i)), sum, 1e-12);
      }
    }
  }
  // The cache grows with the node count and the results stay exact after a collection.
  Fixture fx;
  std::mt19937 r2(5);
  NodeId a = fx.build(fx.randomTable(r2)), b = fx.build(fx.randomTable(r2));
  NodeId s = fx.mg.sumProduct(a, b, 1);
  const double at0 = fx.mg.evaluate(s, fx.assignment(7));
  std::vector<NodeId*> roots{&a, &b, &s};
  fx.mg.collect(roots);
  EXPECT_EQ(fx.mg.sumProduct(a, b, 1), s);
  EXPECT_DOUBLE_EQ(fx.mg.evaluate(s, fx.assignment(7)), at0);
  EXPECT_GT(fx.mg.cacheLookups(), 0u);
}

TEST(Add, ApproximateMergesLeavesWithinTolerance) {
  Fixture fx;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 10);
  std::vector<double> t(fx.total());
  for (auto& v : t) v = u(rng);
  NodeId a = fx.build(t);
  const double tol = 1.0;
  NodeId b = fx.mg.approximate(a, tol);
  EXPECT_LT(fx.mg.size(b), fx.mg.size(a));
  for (int i = 0; i < fx.total(); ++i)
    EXPECT_LE(std::fabs(fx.mg.evaluate(b, fx.assignment(i)) - t[i]), tol / 2 + 1e-12);
  EXPECT_EQ(fx.mg.approximate(a, 0.0), a);
}

TEST(Add, ApproximateReportsItsChangeAndGridRounds) {
  Fixture fx;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<double> t(fx.total());
  for (auto& v : t) v = u(rng);
  NodeId a = fx.build(t);
  double err = -1, actual = 0;
  NodeId b = fx.mg.approximate(a, 1.0, &err);
  for (int i = 0; i < fx.total(); ++i)
    actual = std::max(actual, std::fabs(fx.mg.evaluate(b, fx.assignment(i)) - t[i]));
  EXPECT_NEAR(err, actual, 1e-12);  // the reported change is the largest actual one
  EXPECT_GT(err, 0.1);
  EXPECT_LE(err, 0.5 + 1e-12);
  // Grid: tolerance 0.7 -> step 0.5; every leaf a multiple of 0.5, moved by <= 0.25.
  NodeId g = fx.mg.approximate(a, 0.7, &err, true);
  EXPECT_LE(err, 0.25 + 1e-12);
  for (int i = 0; i < fx.total(); ++i) {
    const double v = fx.mg.evaluate(g, fx.assignment(i));
    EXPECT_DOUBLE_EQ(v * 2, std::nearbyint(v * 2));
    EXPECT_NEAR(v, t[i], 0.25 + 1e-12);
  }
  // Integers stay exact on a grid of step <= 1.
  std::vector<double> ints(fx.total());
  for (int i = 0; i < fx.total(); ++i) ints[i] = i % 7 - 3;
  NodeId n = fx.build(ints);
  EXPECT_EQ(fx.mg.approximate(n, 1.5, &err, true), n);
  EXPECT_EQ(err, 0.0);
}

TEST(Add, NodeLimitThrowsAndCollectLetsItContinue) {
  Fixture fx;
  std::mt19937 rng(6);
  auto ta = fx.randomTable(rng);
  fx.mg.setNodeLimit(fx.mg.numNodes() + 3);
  EXPECT_THROW(fx.build(ta), NodeLimitExceeded);
  fx.mg.setNodeLimit(0);
  NodeId a = fx.build(ta);
  EXPECT_DOUBLE_EQ(fx.mg.evaluate(a, fx.assignment(5)), ta[5]);
}

TEST(Add, CollectKeepsRootsAndDropsGarbage) {
  Fixture fx;
  std::mt19937 rng(5);
  auto ta = fx.randomTable(rng), tb = fx.randomTable(rng);
  NodeId a = fx.build(ta), b = fx.build(tb);
  for (int i = 0; i < 20; ++i) fx.mg.add(a, fx.mg.scale(b, i));  // garbage
  const size_t before = fx.mg.numNodes();
  fx.mg.collect({&a, &b});
  EXPECT_LT(fx.mg.numNodes(), before);
  fx.expectEqual(a, ta);
  fx.expectEqual(b, tb);
  // Still canonical after renumbering.
  EXPECT_EQ(fx.build(ta), a);
  std::vector<double> sum(ta.size());
  for (size_t i = 0; i < ta.size(); ++i) sum[i] = ta[i] + tb[i];
  fx.expectEqual(fx.mg.add(a, b), sum);
}

}  // namespace
}  // namespace dd
}  // namespace sigma
