#!/usr/bin/python3
"""Solvers side by side (issue 17): Perseus on the random-walk set, Perseus with the expanding
collection, and HSVI, at the given time limits, on every model of a data directory, Tag and the
generated sparse-reward models (a 40-cell corridor, a seeded 14x14 maze).

For each (model, solver, time limit): V(b0) lower bound, upper bound, gap, the stall flag, and
the written policy's simulated discounted reward +- 95 % CI and the share of runs that ever got
a positive reward. One JSON object per case on stdout; --table writes the Markdown table.

  bench/pomdp_vs_peers.py [--data ../shared/data/pomdp] [--limits 10 60] [--runs 1000]
      [--only maze,tag] [--table docs/pomdp_vs_peers.md] [--pomdp PATH]
  bench/pomdp_vs_peers.py --from-jsonl bench/pomdp_vs_peers_run.jsonl --table ...
"""
import argparse
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from sigma_robot.pomdp_testutil import REPO, find_executable  # noqa: E402

SOLVERS = [  # name, solve flags
    ('perseus-random', ['--algorithm', 'perseus', '--collection', 'random', '--selection', 'sm',
                        '--beliefs', '1000']),
    ('perseus-expand', ['--algorithm', 'perseus', '--collection', 'expand', '--selection', 'sm',
                        '--beliefs', '1000']),
    ('hsvi', ['--algorithm', 'hsvi']),
]


def run(exe, args, timeout):
    out = subprocess.run([exe] + [str(a) for a in args], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, universal_newlines=True, timeout=timeout)
    if out.returncode != 0:
        raise RuntimeError('pomdp %s: %s' % (' '.join(map(str, args)), out.stderr.strip()))
    return json.loads(out.stdout.strip().splitlines()[-1])


def models(data, tmp, exe):
    out = [(os.path.basename(p), p) for p in sorted(glob.glob(os.path.join(data, '*')))
           if p.lower().endswith('.pomdp')]
    out.append(('tag.pomdp', os.path.join(REPO, 'models', 'tag.pomdp')))
    corridor, maze = os.path.join(tmp, 'corridor40.pomdp'), os.path.join(tmp, 'maze14-s3.pomdp')
    run(exe, ['generate', 'corridor', '--cells', 40, '--out', corridor], 60)
    run(exe, ['generate', 'maze', '--seed', 3, '--out', maze], 60)
    out += [('corridor40 (generated)', corridor), ('maze14-s3 (generated)', maze)]
    return out


def table(rows):
    lines = ['| model | s | solver | V(b0) lower | upper | gap | simulated ± 95 % CI | '
             'runs with reward | stalled |', '|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        lines.append('| %s | %g | %s | %.4f | %.4f | %.4f | %.4f ± %.4f | %.1f %% | %s |' % (
            r['model'], r['time_limit'], r['solver'], r['value_b0'], r['upper_b0'], r['gap'],
            r['simulated'], r['ci95'], 100 * r['positive_reward_share'],
            'yes' if r['stalled'] else ''))
    return '\n'.join(lines) + '\n'


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--data', default=os.path.join(REPO, '..', 'shared', 'data', 'pomdp'))
    ap.add_argument('--limits', type=float, nargs='+', default=[10, 60])
    ap.add_argument('--runs', type=int, default=1000)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--only', help='comma-separated substrings of model names')
    ap.add_argument('--table', help='write the Markdown table here')
    ap.add_argument('--pomdp', help='the pomdp executable (default: devel/lib/sigma_robot)')
    ap.add_argument('--from-jsonl', help='only rebuild the table from earlier JSON lines')
    args = ap.parse_args()
    rows = []
    if args.from_jsonl:
        with open(args.from_jsonl) as f:
            rows = [json.loads(l) for l in f if l.strip()]
    else:
        exe = args.pomdp or find_executable('pomdp')
        tmp = tempfile.mkdtemp(prefix='pomdp_peers_')
        for name, path in models(args.data, tmp, exe):
            if args.only and not any(k in name for k in args.only.split(',')):
                continue
            extra = ['--absorb-unspecified']
            info = run(exe, ['info', path] + extra, 60)
            horizon = min(500, int(math.ceil(math.log(1e-3) / math.log(info['discount']))))
            for limit in args.limits:
                for solver, flags in SOLVERS:
                    policy = os.path.join(tmp, 'p.alpha')
                    s = run(exe, ['solve', path, '--time-limit', limit, '--seed', args.seed,
                                  '--out', policy] + flags + extra, 10 * limit + 120)
                    e = run(exe, ['evaluate', path, policy, '--runs', args.runs, '--horizon',
                                  horizon, '--seed', args.seed] + extra, 3600)
                    row = dict(model=name, solver=solver, time_limit=limit,
                               value_b0=s['value_b0'], upper_b0=s['upper_b0'], gap=s['gap'],
                               stalled=s['stalled'], seconds=s['seconds'],
                               alpha_vectors=s['alpha_vectors'],
                               simulated=e['mean_discounted_reward'], ci95=e['ci95'],
                               positive_reward_share=e['positive_reward_share'],
                               horizon=horizon, runs=args.runs)
                    print(json.dumps(row), flush=True)
                    rows.append(row)
    if args.table:
        with open(args.table, 'w') as f:
            f.write(table(rows))


if __name__ == '__main__':
    main()
