#!/usr/bin/python3
"""Solvers side by side (issue 17): Perseus on the random-walk set, Perseus with the expanding
collection, and HSVI, at the given time limits, on every model of a data directory, Tag and the
generated sparse-reward models (a 40-cell corridor, a seeded 14x14 maze).

For each (model, solver, time limit): V(b0) lower bound, upper bound, gap, the stall flag, and
the written policy's simulated discounted reward +- 95 % CI and the share of runs that ever got
a positive reward, with the greedy rule (the best vector's action) and with the one-step
lookahead (`pomdp evaluate --action lookahead`). One JSON object per case on stdout; --table writes the Markdown table.

  bench/pomdp_vs_peers.py [--data ../shared/data/pomdp] [--limits 10 60] [--runs 1000]
      [--only maze,tag] [--table docs/pomdp_vs_peers.md] [--pomdp PATH]
  bench/pomdp_vs_peers.py --from-jsonl bench/pomdp_vs_peers_run.jsonl --table ... --check

--check (issue 17's goal): for every model, the best lower bound known here (the largest
V(b0) over every row read or run, and the longer runs of docs/pomdp.md in KNOWN_LOWER), and
for each solver at --check-limit seconds whether its V(b0) is within 5 % of it, whether the
gap to the tightest upper bound is within 5 % (proven near-optimal), and whether its policy
ever reached a reward. One JSON line per model (prefixed "check") and a Markdown table.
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
    # The messenger POMDP (models/messenger, issue 13): the factored file flattened by `mdp`.
    messenger = os.path.join(tmp, 'messenger.pomdp')
    mdp = os.path.join(os.path.dirname(exe), 'mdp')
    subprocess.run([mdp, 'flatten', os.path.join(REPO, 'models', 'messenger',
                                                 'messenger.pomdp.spudd'), '--out', messenger],
                   check=True, stdout=subprocess.DEVNULL, timeout=300)
    out.append(('messenger (flattened)', messenger))
    return out


# Lower bounds measured here by longer runs (docs/pomdp.md section 5: SM, seed 1, 30 s with
# 1000 beliefs; Tag 60 s with 10,000 beliefs).
KNOWN_LOWER = {'hallway.POMDP': 0.980, 'hallway2.POMDP': 0.403, 'tiger-grid.POMDP': 2.237,
               'tag.pomdp': -6.013}
WITHIN = 0.05


def check(rows, limit):
    """Per model: best bounds known and which solvers at `limit` s are within 5 %."""
    out = []
    for model in dict.fromkeys(r['model'] for r in rows):
        mine = [r for r in rows if r['model'] == model]
        best = max(r['value_b0'] for r in mine)
        source = 'table'
        if model in KNOWN_LOWER and KNOWN_LOWER[model] > best:
            best, source = KNOWN_LOWER[model], 'docs/pomdp.md longer run'
        upper = min(r['upper_b0'] for r in mine)
        tol = WITHIN * max(abs(best), 1e-9)
        at = [r for r in mine if r['time_limit'] == limit]
        solvers = {}
        for r in at:
            solvers[r['solver']] = dict(
                value_b0=r['value_b0'], shortfall=best - r['value_b0'],
                within_5pct_of_best=best - r['value_b0'] <= tol + 1e-12,
                proven_within_5pct=upper - r['value_b0'] <= WITHIN * max(abs(upper), 1e-9),
                reaches_reward=r['positive_reward_share'] > 0)
        out.append(dict(model=model, limit=limit, best_lower=best, best_source=source,
                        best_upper=upper, solvers=solvers,
                        any_within_5pct=any(v['within_5pct_of_best'] for v in solvers.values()),
                        default_within_5pct=solvers.get('perseus-expand', {}).get(
                            'within_5pct_of_best'),
                        never_rewarded=[k for k, v in solvers.items() if not v['reaches_reward']]))
    return out


def check_table(checks):
    names = [n for n, _ in SOLVERS]
    lines = ['| model | s | best lower known (source) | tightest upper | ' +
             ' | '.join('%s V(b0), within 5 %%' % n for n in names) + ' | policy never rewarded |',
             '|---|---|---|---|' + '---|' * len(names) + '---|']
    for c in checks:
        cells = []
        for n in names:
            v = c['solvers'].get(n)
            cells.append('—' if v is None else '%.4f %s%s' % (
                v['value_b0'], 'yes' if v['within_5pct_of_best'] else '**no**',
                ' (proven)' if v['proven_within_5pct'] else ''))
        lines.append('| %s | %g | %.4f (%s) | %.4f | %s | %s |' % (
            c['model'], c['limit'], c['best_lower'], c['best_source'], c['best_upper'],
            ' | '.join(cells), ', '.join(c['never_rewarded']) or '—'))
    return '\n'.join(lines) + '\n'


def table(rows):
    lines = ['| model | s | solver | V(b0) lower | upper | gap | simulated ± 95 % CI | '
             'runs with reward | lookahead ± 95 % CI (rewarded) | stalled |',
             '|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        look = '—'
        if 'simulated_lookahead' in r:
            look = '%.4f ± %.4f (%.1f %%)' % (r['simulated_lookahead'], r['ci95_lookahead'],
                                              100 * r['positive_reward_share_lookahead'])
        lines.append('| %s | %g | %s | %.4f | %.4f | %.4f | %.4f ± %.4f | %.1f %% | %s | %s |' % (
            r['model'], r['time_limit'], r['solver'], r['value_b0'], r['upper_b0'], r['gap'],
            r['simulated'], r['ci95'], 100 * r['positive_reward_share'], look,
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
    ap.add_argument('--from-jsonl', nargs='+',
                    help='only rebuild the table (and --check) from earlier JSON lines')
    ap.add_argument('--check', action='store_true',
                    help='print which models are within 5 %% of the best bound known here')
    ap.add_argument('--check-limit', type=float, default=60)
    ap.add_argument('--check-table', help='write the --check Markdown table here')
    args = ap.parse_args()
    rows = []
    if args.from_jsonl:
        for path in args.from_jsonl:
            with open(path) as f:
                rows += [json.loads(l) for l in f if l.strip()]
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
                    ev = ['evaluate', path, policy, '--runs', args.runs, '--horizon', horizon,
                          '--seed', args.seed] + extra
                    e = run(exe, ev, 3600)
                    la = run(exe, ev + ['--action', 'lookahead'], 3600)
                    row = dict(model=name, solver=solver, time_limit=limit,
                               value_b0=s['value_b0'], upper_b0=s['upper_b0'], gap=s['gap'],
                               stalled=s['stalled'], seconds=s['seconds'],
                               alpha_vectors=s['alpha_vectors'],
                               simulated=e['mean_discounted_reward'], ci95=e['ci95'],
                               positive_reward_share=e['positive_reward_share'],
                               simulated_lookahead=la['mean_discounted_reward'],
                               ci95_lookahead=la['ci95'],
                               positive_reward_share_lookahead=la['positive_reward_share'],
                               horizon=horizon, runs=args.runs)
                    print(json.dumps(row), flush=True)
                    rows.append(row)
    if args.table:
        with open(args.table, 'w') as f:
            f.write(table(rows))
    if args.check or args.check_table:
        checks = check(rows, args.check_limit)
        for c in checks:
            print('check ' + json.dumps(c, sort_keys=True))
        n_any = sum(1 for c in checks if c['any_within_5pct'])
        n_def = sum(1 for c in checks if c['default_within_5pct'])
        print('check summary: %d of %d models have a solver within 5 %% of the best bound at '
              '%g s; perseus-expand (the default): %d; not met: %s; never rewarded: %s' % (
                  n_any, len(checks), args.check_limit, n_def,
                  ', '.join(c['model'] for c in checks if not c['any_within_5pct']) or 'none',
                  ', '.join('%s (%s)' % (c['model'], '/'.join(c['never_rewarded']))
                            for c in checks if c['never_rewarded']) or 'none'))
        if args.check_table:
            with open(args.check_table, 'w') as f:
                f.write(check_table(checks))


if __name__ == '__main__':
    main()
