"""Writes SPUDD / Symbolic Perseus files from CPTs given as Python functions.

A CPT is a function of a parent assignment ({name: value}; a primed name ``x'`` is a next-state
parent, a synchronic arc) returning a distribution {value: probability} over the child. The
writer enumerates the parents as a decision tree (in the order given) and collapses a node
whose branches are all identical, so the file stays small. Used by
sigma_robot.messenger_models (the messenger POMDP and MS-MDP files in models/messenger/).
"""


def fmt(p):
    """A probability / reward leaf: shortest exact-enough decimal."""
    s = ('%.6f' % p).rstrip('0').rstrip('.')
    return s if s not in ('', '-0') else '0'


def tree(parents, leaf, assign=None):
    """Decision tree text over `parents` [(name, [values])]; leaf(assign) -> text."""
    assign = dict(assign or {})
    if not parents:
        return leaf(assign)
    (name, values), rest = parents[0], parents[1:]
    kids = []
    for v in values:
        assign[name] = v
        kids.append(tree(rest, leaf, assign))
    if all(k == kids[0] for k in kids):
        return kids[0]
    return '(%s %s)' % (name, ' '.join('(%s %s)' % (v, k) for v, k in zip(values, kids)))


def distribution(child, values, dist, where):
    """(child' (v1 (p1)) ..) from {value: p}; checks the values and that they sum to 1."""
    unknown = set(dist) - set(values)
    if unknown:
        raise ValueError('%s: %s is not a value of %s' % (where, sorted(unknown), child))
    total = sum(dist.values())
    if abs(total - 1) > 1e-9:
        raise ValueError('%s: distribution of %s sums to %g, not 1' % (where, child, total))
    return "(%s' %s)" % (child, ' '.join('(%s (%s))' % (v, fmt(dist.get(v, 0.0)))
                                         for v in values))


def cpt_text(child, child_values, parents, fn, where):
    """The SPUDD tree of P(child' | parents)."""
    return tree(parents, lambda a: distribution(child, child_values, fn(a), where))


def value_text(parents, fn):
    """The SPUDD tree of a real-valued function (reward, cost)."""
    return tree(parents, lambda a: '(%s)' % fmt(fn(a)))


def same(value):
    """A deterministic distribution."""
    return {value: 1.0}


def bern(p, yes='true', no='false'):
    """{yes: p, no: 1 - p}."""
    return {yes: p, no: 1.0 - p} if yes != no else {yes: 1.0}
