// The AADD package against the ADD package on random functions (every assignment), and the
// node counts that motivate it.
#include "pomdp/aadd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace sigma {
namespace aadd {
namespace {

struct Fixture {
  std::vector<int> arity;
  dd::Manager add;
  Manager aadd;
  explicit Fixture(std::vector<int> a) : arity(a), aadd(a) {
    for (size_t v = 0; v < a.size(); ++v) add.addVar("v" + std::to_string(v), a[v]);
  }
  int total() const {
    int n = 1;
    for (int a : arity) n *= a;
    return n;
  }
  std::vector<int> assignment(int idx) const {
    std::vector<int> a(arity.size());
    for (int v = int(arity.size()) - 1; v >= 0; --v) {
      a[v] = idx % arity[v];
      idx /= arity[v];
    }
    return a;
  }
  // A random ADD: a sum of a few random terms on 1-3 variables, times a random 0/1 mask on
  // some draws (so there are additive, multiplicative and irregular parts).
  dd::NodeId randomAdd(std::mt19937& rng) {
    std::uniform_real_distribution<double> w(-2, 2);
    dd::NodeId f = add.constant(w(rng));
    const int terms = 2 + int(rng() % 5);
    for (int t = 0; t < terms; ++t) {
      dd::NodeId term = add.constant(w(rng));
      const int nv = 1 + int(rng() % 3);
      for (int j = 0; j < nv; ++j) {
        const int v = int(rng() % arity.size());
        std::vector<dd::NodeId> kids;
        for (int i = 0; i < arity[v]; ++i) kids.push_back(add.constant(std::round(w(rng) * 4) / 4));
        term = add.mul(term, add.node(v, kids));
      }
      f = add.add(f, term);
    }
    if (rng() % 3 == 0) {
      const int v = int(rng() % arity.size());
      f = add.mul(f, add.indicator(v, int(rng() % arity[v])));
    }
    return f;
  }
  void expectSame(const Edge& e, dd::NodeId f, double tol = 1e-9) {
    for (int i = 0; i < total(); ++i) {
      const std::vector<int> a = assignment(i);
      ASSERT_NEAR(aadd.evaluate(e, a), add.evaluate(f, a), tol) << "assignment " << i;
    }
  }
};

TEST(Aadd, ConversionRoundTripsAndRangeIsExact) {
  Fixture fx({2, 2, 3, 2, 2, 2, 2, 2});
  std::mt19937 rng(1);
  for (int trial = 0; trial < 30; ++trial) {
    const dd::NodeId f = fx.randomAdd(rng);
    const Edge e = fx.aadd.fromAdd(fx.add, f);
    fx.expectSame(e, f);
    fx.expectSame(fx.aadd.fromAdd(fx.add, fx.aadd.toAdd(&fx.add, e)), f);
    EXPECT_NEAR(Manager::maxValue(e), fx.add.maxLeaf(f), 1e-9);
    EXPECT_NEAR(Manager::minValue(e), fx.add.minLeaf(f), 1e-9);
  }
}

TEST(Aadd, BinaryOperationsAgreeWithAdds) {
  for (const std::vector<int>& ar : {std::vector<int>(6, 2), std::vector<int>{2, 3, 2, 2, 4, 2, 2},
                                     std::vector<int>(10, 2)}) {
    Fixture fx(ar);
    std::mt19937 rng(7 + unsigned(ar.size()));
    for (int trial = 0; trial < 25; ++trial) {
      const dd::NodeId f = fx.randomAdd(rng), g = fx.randomAdd(rng);
      const Edge ef = fx.aadd.fromAdd(fx.add, f), eg = fx.aadd.fromAdd(fx.add, g);
      fx.expectSame(fx.aadd.add(ef, eg), fx.add.add(f, g));
      fx.expectSame(fx.aadd.sub(ef, eg), fx.add.apply(dd::Op::Sub, f, g));
      fx.expectSame(fx.aadd.mul(ef, eg), fx.add.mul(f, g));
      fx.expectSame(fx.aadd.max(ef, eg), fx.add.max(f, g));
      fx.expectSame(fx.aadd.min(ef, eg), fx.add.min(f, g));
      fx.expectSame(fx.aadd.greaterEq(ef, eg), fx.add.apply(dd::Op::GreaterEq, f, g));
      fx.expectSame(fx.aadd.max(ef, ef), f);
      EXPECT_NEAR(fx.aadd.maxAbsDiff(ef, eg), fx.add.maxAbsDiff(f, g), 1e-9);
      double mean = 0;
      for (int i = 0; i < fx.total(); ++i)
        mean += fx.add.evaluate(f, fx.assignment(i)) * fx.add.evaluate(g, fx.assignment(i));
      EXPECT_NEAR(fx.aadd.meanProduct(ef, eg), mean / fx.total(), 1e-9);
      const int v = int(rng() % ar.size()), val = int(rng() % ar[v]);
      fx.expectSame(fx.aadd.restrict(ef, v, val), fx.add.restrict(f, v, val));
      fx.expectSame(fx.aadd.sumOut(ef, v), fx.add.sumOut(f, v));
      fx.expectSame(fx.aadd.sumProduct(ef, eg, v), fx.add.sumProduct(f, g, v));
    }
  }
}

TEST(Aadd, EqualFunctionsShareOneNodeAndCollectKeepsRoots) {
  Fixture fx(std::vector<int>(8, 2));
  std::mt19937 rng(3);
  const dd::NodeId f = fx.randomAdd(rng), g = fx.randomAdd(rng);
  Edge ef = fx.aadd.fromAdd(fx.add, f), eg = fx.aadd.fromAdd(fx.add, g);
  // (f + g) - g is f again, with as many nodes (the same node up to the snapping: a
  // coefficient of f + g may round to the neighbouring grid point), and f + g = g + f.
  const Edge back = fx.aadd.positive(fx.aadd.sub(fx.aadd.add(ef, eg), eg));
  EXPECT_EQ(back.n, ef.n);
  EXPECT_NEAR(back.c, ef.c, 1e-9);
  EXPECT_NEAR(back.b, ef.b, 1e-9);
  fx.expectSame(back, f);
  EXPECT_EQ(fx.aadd.add(ef, eg).n, fx.aadd.add(eg, ef).n);
  // 3 f + 1 shares f's node.
  EXPECT_EQ(fx.aadd.fromAdd(fx.add, fx.add.add(fx.add.scale(f, 3), fx.add.constant(1))).n, ef.n);
  // A garbage collection keeps (and renumbers) the roots.
  for (int i = 0; i < 20; ++i) fx.aadd.mul(fx.aadd.fromAdd(fx.add, fx.randomAdd(rng)), ef);
  Edge prod = fx.aadd.mul(ef, eg);
  const size_t before = fx.aadd.numNodes();
  fx.aadd.collect({&ef, &eg, &prod});
  EXPECT_LT(fx.aadd.numNodes(), before);
  EXPECT_EQ(fx.aadd.numNodes(), fx.aadd.size(std::vector<Edge>{ef, eg, prod}));
  fx.expectSame(ef, f);
  fx.expectSame(eg, g);
  fx.expectSame(prod, fx.add.mul(f, g));
  fx.expectSame(fx.aadd.add(ef, eg), fx.add.add(f, g));
}

// sum_i w_i x_i: one AADD node per variable (plus the terminal); the ADD has one leaf per
// distinct sum, 2^n with w_i = 2^i, and 2^n - 1 internal nodes.
TEST(Aadd, AdditiveFunctionIsLinearInSizeAsAnAadd) {
  const int n = 12;
  Fixture fx(std::vector<int>(n, 2));
  dd::NodeId f = fx.add.constant(0);
  Edge e = Manager::constant(0);
  for (int i = 0; i < n; ++i) {
    const double w = std::ldexp(1.0, i) * 0.75;
    f = fx.add.add(f, fx.add.scale(fx.add.indicator(i, 1), w));
    e = fx.aadd.add(e, Manager::scale(fx.aadd.indicator(i, 1), w));
  }
  EXPECT_EQ(fx.add.size(f), size_t(2 * (1 << n) - 1));
  EXPECT_EQ(fx.aadd.size(e), size_t(n + 1));
  EXPECT_EQ(fx.aadd.size(fx.aadd.fromAdd(fx.add, f)), size_t(n + 1));
  // The tolerance of the unique table (2^-36) errs by <= depth x range x 2^-35.
  const double tol = n * 3072 * std::ldexp(1.0, -35);
  fx.expectSame(e, f, tol);
  fx.expectSame(fx.aadd.fromAdd(fx.add, fx.aadd.toAdd(&fx.add, e)), f, 2 * tol);
}

TEST(Aadd, RenameKeepsOrderAndRejectsAReorder) {
  Fixture fx({2, 2, 2, 2});
  const Edge e = fx.aadd.add(fx.aadd.indicator(0, 1), Manager::scale(fx.aadd.indicator(2, 1), 3));
  const Edge r = fx.aadd.rename(e, {1, -1, 3, -1});  // 0 -> 1, 2 -> 3
  EXPECT_EQ(fx.aadd.evaluate(r, {0, 1, 0, 1}), 4);
  EXPECT_EQ(fx.aadd.evaluate(r, {1, 0, 1, 0}), 0);
  EXPECT_THROW(fx.aadd.rename(e, {2, -1, 0, -1}), std::invalid_argument);
}

}  // namespace
}  // namespace aadd
}  // namespace sigma
