#!/usr/bin/python3
"""MS-MDP arbitration vs the joint optimum on the reduced messenger domain (thesis Ch. 3).

Writes the reduced Navigator / Dialogue / Gesture sub-MDPs and the joint MDP (4,608 states,
48 non-conflicting joint actions) with sigma_robot.messenger_msmdp, solves all four with
`mdp solve`, and simulates in the joint world from the idle state: the joint optimal policy,
the MS-MDP with the thesis' navigator-priority arbiter and with the value-based arbiter.
Prints one JSON line per policy and seed and a summary per policy; --table writes Markdown.

  nice -n 10 bench/messenger_msmdp_bench.py [--seeds 5] [--runs 200] [--horizon 100]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from sigma_robot.factored import FactoredPolicy  # noqa: E402
from sigma_robot.messenger_msmdp import Domain, write_all  # noqa: E402
from sigma_robot.msmdp import MessengerMsmdp, simulate  # noqa: E402
from sigma_robot.pomdp_testutil import find_executable  # noqa: E402
from sigma_robot.evaluation import emit_table  # noqa: E402


def solve(spudd, method='spudd'):
    out = spudd.replace('.spudd', '.policy')
    r = subprocess.run([find_executable('mdp'), 'solve', spudd, '--method', method, '--out',
                        out], stdout=subprocess.PIPE, universal_newlines=True, check=True)
    return out, json.loads(r.stdout.strip().splitlines()[-1])


def solved(directory, joint_method='spudd'):
    """Writes and solves the reduced models in `directory`; returns (domain, policies, stats)."""
    write_all(directory, reduced=True)
    stats = {}
    for m in ('navigator', 'dialogue', 'gesture', 'joint'):
        _, stats[m] = solve(os.path.join(directory, '%s_reduced.spudd' % m),
                            joint_method if m == 'joint' else 'spudd')
    joint = FactoredPolicy.load(os.path.join(directory, 'joint_reduced.policy'))
    return Domain(reduced=True), joint, stats


def policies(directory, joint):
    cache = {}

    def joint_fn(s):
        key = tuple(sorted(s.items()))
        if key not in cache:
            cache[key] = tuple(joint.action(s).split('__'))
        return cache[key]
    out = [('joint optimum', joint_fn, None)]
    for arb in ('priority', 'value'):
        agent = MessengerMsmdp.load(directory, arbiter=arb, reduced=True, suffix='_reduced')
        memo = {}

        def fn(s, agent=agent, memo=memo):
            key = tuple(sorted(s.items()))
            if key not in memo:
                memo[key] = agent.act(s)
            return memo[key]
        out.append(('MS-MDP, %s arbiter' % arb, fn, agent))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', type=int, default=5)
    ap.add_argument('--runs', type=int, default=200)
    ap.add_argument('--horizon', type=int, default=100)
    ap.add_argument('--table', help='write the Markdown table here')
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='msmdp_bench_')
    dom, joint, stats = solved(tmp)
    for m, s in sorted(stats.items()):
        print(json.dumps(dict(model=m, states=s['states'], value_init=s['value_init'],
                              iterations=s['iterations'], seconds=s['seconds'])), flush=True)
    idle = dom.idle_state()
    v_joint = joint.value(idle)
    rows = []
    for name, fn, agent in policies(tmp, joint):
        vals = []
        decisions = args.seeds * args.runs * args.horizon
        counted = {'conflicts': 0, 'overrides': 0}
        for seed in range(1, args.seeds + 1):
            m, se = simulate(dom, fn, args.runs, args.horizon, seed)
            vals.append(m)
            print(json.dumps(dict(policy=name, seed=seed, mean_discounted_reward=m, stderr=se,
                                  runs=args.runs, horizon=args.horizon)), flush=True)
        mean = sum(vals) / len(vals)
        sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / max(1, len(vals) - 1))
        if agent is not None:   # memoised: counts distinct (state) decisions, not steps
            counted = {'conflicts': agent.conflicts, 'overrides': agent.overrides}
        row = dict(policy=name, seeds=len(vals), runs=args.runs, horizon=args.horizon,
                   reward_mean=mean, reward_sd=sd, joint_value_idle=v_joint,
                   distinct_conflict_states=counted['conflicts'],
                   distinct_override_states=counted['overrides'], decisions=decisions)
        print(json.dumps(row), flush=True)
        rows.append(row)
    lines = ['| policy | simulated discounted reward from idle (mean ± sd over %d seeds × %d '
             'runs, %d steps) | share of the joint optimum | distinct states with a conflict '
             '/ overridden |' % (args.seeds, args.runs, args.horizon),
             '|---|---|---|---|']
    for r in rows:
        lines.append('| %s | %.3f ± %.3f | %.0f %% | %s |' % (
            r['policy'], r['reward_mean'], r['reward_sd'],
            100 * r['reward_mean'] / rows[0]['reward_mean'],
            '—' if r['policy'].startswith('joint') else '%d / %d' % (
                r['distinct_conflict_states'], r['distinct_override_states'])))
    lines.append('')
    lines.append('Joint MDP value at idle (SPUDD VI): %.3f.' % v_joint)
    text = '\n'.join(lines) + '\n'
    emit_table(text, args.table)


if __name__ == '__main__':
    main()
