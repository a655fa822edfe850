#!/usr/bin/python3
"""The thesis' belief-selection experiment (chapter 4, Table 4.1) on Tag and Hallway2.

For each problem, heuristic (SU, HM, SM) and seed: Perseus runs until V(b0) reaches the
problem's target (or the time cap), then its policy is simulated. Prints one JSON object per
run and per (problem, heuristic) summary, and writes the Markdown table to --table
(default docs/pomdp_heuristics.md). Needs the built `pomdp` tool (source devel/setup.bash).

  bench/pomdp_heuristics.py [--seeds 10] [--runs 1000] [--table docs/pomdp_heuristics.md]
"""
import argparse
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from sigma_robot.pomdp_testutil import BENCH, REPO, run_json  # noqa: E402

PROBLEMS = [  # name, file, beliefs, target V(b0), time cap (s)
    ('Tag', os.path.join(REPO, 'models', 'tag.pomdp'), 20000, -6.6, 120),
    ('Hallway2', os.path.join(BENCH, 'hallway2.POMDP'), 1000, 0.33, 60),
]


def mean_sd(xs):
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, sd


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', type=int, default=10)
    ap.add_argument('--runs', type=int, default=1000, help='simulations per policy')
    ap.add_argument('--horizon', type=int, default=100)
    ap.add_argument('--improvement', default='perseus', choices=['perseus', 'strict'],
                    help="B~ rule (default: Spaan & Vlassis' original, as in the thesis)")
    ap.add_argument('--table', default=os.path.join(REPO, 'docs', 'pomdp_heuristics.md'))
    ap.add_argument('--from-jsonl', help='only rebuild the table from this run log '
                    '(the JSON lines an earlier, possibly interrupted, run printed)')
    args = ap.parse_args()
    rows = []
    tmp = tempfile.mkdtemp(prefix='pomdp_heur_')
    logged = {}
    if args.from_jsonl:
        with open(args.from_jsonl) as f:
            for line in f:
                r = json.loads(line)
                if 'seed' in r:
                    logged.setdefault((r['problem'], r['selection']), []).append(r)
    for name, model, beliefs, target, cap in PROBLEMS:
        for sel in ('su', 'hm', 'sm'):
            runs = logged.get((name, sel), [])
            if args.from_jsonl and not runs:
                continue
            for seed in ([] if args.from_jsonl else range(1, args.seeds + 1)):
                pol = os.path.join(tmp, '%s_%s_%d.alpha' % (name, sel, seed))
                r = run_json(['solve', model, '--collection', 'random', '--selection', sel,
                              '--beliefs', beliefs,
                              '--target', target, '--time-limit', cap, '--seed', seed,
                              '--improvement', args.improvement, '--out', pol],
                             timeout=cap + 600)
                ev = run_json(['evaluate', model, pol, '--runs', args.runs, '--horizon',
                               args.horizon, '--seed', seed], timeout=3600)
                r.update(problem=name, seed=seed, reached=r['value_b0'] >= target,
                         reward=ev['mean_discounted_reward'], reward_stderr=ev['stderr'])
                print(json.dumps(r), flush=True)
                runs.append(r)
            b, bsd = mean_sd([r['backups'] for r in runs])
            rw, rwsd = mean_sd([r['reward'] for r in runs])
            v, _ = mean_sd([r['value_b0'] for r in runs])
            s, _ = mean_sd([r['seconds'] for r in runs])
            args.seeds = max(args.seeds, len(runs)) if not args.from_jsonl else len(runs)
            summ = dict(problem=name, selection=sel, beliefs=beliefs, target=target,
                        seeds=len(runs), reached=sum(r['reached'] for r in runs),
                        backups_mean=b, backups_sd=bsd, value_b0_mean=v,
                        reward_mean=rw, reward_sd=rwsd, seconds_mean=s)
            print(json.dumps(summ), flush=True)
            rows.append(summ)
    with open(args.table + '.tmp', 'w') as f:
        f.write('# Perseus belief-selection heuristics (thesis Table 4.1 reproduced)\n\n'
                'Made by `bench/pomdp_heuristics.py --seeds %d --runs %d --horizon %d '
                '--improvement %s`. Each run:\n'
                'Perseus until V(b0) >= target (or the time cap), then %d simulations of the\n'
                'written policy. Mean (sd) over seeds 1..%d. Thesis: Tag SU 1198 / SM 1030 /\n'
                'HM 2487 backups, reward -6.9 / -6.4 / -8.5 (20,000 beliefs).\n\n'
                '| problem | beliefs | target V(b0) | heuristic | reached | backups | V(b0) |'
                ' simulated reward | seconds |\n|---|---|---|---|---|---|---|---|---|\n'
                % (args.seeds, args.runs, args.horizon, args.improvement, args.runs, args.seeds))
        for r in rows:
            f.write('| %s | %d | %g | %s | %d/%d | %.0f (%.0f) | %.3f | %.3f (%.3f) | %.1f |\n'
                    % (r['problem'], r['beliefs'], r['target'], r['selection'].upper(),
                       r['reached'], r['seeds'], r['backups_mean'], r['backups_sd'],
                       r['value_b0_mean'], r['reward_mean'], r['reward_sd'],
                       r['seconds_mean']))
    os.replace(args.table + '.tmp', args.table)


if __name__ == '__main__':
    main()
