#!/usr/bin/python3
"""Thesis Table 4.1 (message delivery) on models/messenger/messenger.pomdp.spudd.

For each belief-selection heuristic (SU, SM, HM) and seed: Perseus with 3,500 beliefs from
random trajectories, uniform b0, Spaan & Vlassis' B~ rule, until V(b0) reaches --target (or
the time cap); then --runs simulations of the policy (discounted reward). Prints one JSON line
per run and per heuristic, and writes the table beside the thesis' numbers to --table.
Needs the built `mdp` and `pomdp` tools (source devel/setup.bash).

  nice -n 10 bench/messenger_pomdp_bench.py [--seeds 10] [--runs 5000] [--target 4.5]
      [--first-seed 1] [--from-jsonl earlier_run.jsonl] [--table docs/x.md]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from sigma_robot.pomdp_testutil import REPO, find_executable, run_json  # noqa: E402
from sigma_robot.evaluation import emit_table  # noqa: E402

MODEL = os.path.join(REPO, 'models', 'messenger', 'messenger.pomdp.spudd')
THESIS = {'su': (1610, 1.8), 'sm': (1272, 1.8), 'hm': (1565, 1.7)}


def mean_sd(xs):
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, sd


def table(rows, args):
    out = ['| heuristic | seeds | reached target | backups | thesis backups | stages | V(b0) |'
           ' simulated discounted reward | thesis reward | seconds |',
           '|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        tb, tr = THESIS[r['selection']]
        out.append('| %s | %d | %d/%d | %.0f ± %.0f | %d | %.0f | %.3f | %.3f ± %.3f | %.1f | %.1f |'
                   % (r['selection'].upper(), r['seeds'], r['reached'], r['seeds'],
                      r['backups_mean'], r['backups_sd'], tb, r['stages_mean'],
                      r['value_b0_mean'], r['reward_mean'], r['reward_sd'], tr,
                      r['seconds_mean']))
    return '\n'.join(out) + '\n'


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', type=int, default=10)
    ap.add_argument('--first-seed', type=int, default=1)
    ap.add_argument('--from-jsonl', action='append', default=[],
                    help='also count the per-seed lines of an earlier run log (repeatable)')
    ap.add_argument('--beliefs', type=int, default=3500)
    ap.add_argument('--runs', type=int, default=5000, help='simulations per policy')
    ap.add_argument('--jsonl', help='append the per-seed lines here as they come')
    ap.add_argument('--horizon', type=int, default=100)
    ap.add_argument('--target', type=float, default=4.5, help='stop once V(b0) >= this')
    ap.add_argument('--time-limit', type=float, default=300, help='per solve (s)')
    ap.add_argument('--selections', default='su,sm,hm')
    ap.add_argument('--score', default='stage', choices=['stage', 'total'],
                    help="HM/SM score: the last stage's gain or the gain so far (pomdp --score)")
    ap.add_argument('--round-iterations', type=int, default=10,
                    help='Perseus stages per warm-started block (1000: one block, the score '
                         'is never reset)')
    ap.add_argument('--table', help='write the Markdown table here')
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='messenger_bench_')
    flat = os.path.join(tmp, 'messenger.pomdp')
    subprocess.check_call([find_executable('mdp'), 'flatten', MODEL, '--out', flat],
                          stdout=subprocess.DEVNULL)
    rows = []
    logged = {}
    for path in args.from_jsonl:
        with open(path) as f:
            for line in f:
                r = json.loads(line)
                if 'seed' in r:
                    logged.setdefault(r['selection'], []).append(r)
    for sel in args.selections.split(','):
        runs = list(logged.get(sel, []))
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            pol = os.path.join(tmp, '%s_%d.alpha' % (sel, seed))
            r = run_json(['solve', flat, '--collection', 'random', '--selection', sel,
                          '--beliefs', args.beliefs, '--improvement', 'perseus',
                          '--score', args.score, '--round-iterations', args.round_iterations,
                          '--target', args.target, '--time-limit', args.time_limit,
                          '--seed', seed, '--out', pol], timeout=args.time_limit + 600)
            ev = run_json(['evaluate', flat, pol, '--runs', args.runs, '--horizon',
                           args.horizon, '--seed', seed], timeout=3600)
            r.update(problem='messenger', seed=seed, reached=r['value_b0'] >= args.target,
                     score=args.score, runs=args.runs, target=args.target,
                     reward=ev['mean_discounted_reward'], reward_stderr=ev['stderr'])
            print(json.dumps(r), flush=True)
            if args.jsonl:
                with open(args.jsonl, 'a') as f:
                    f.write(json.dumps(r) + '\n')
            runs.append(r)
        summ = dict(problem='messenger', selection=sel, beliefs=args.beliefs,
                    target=args.target, seeds=len(runs), runs=args.runs,
                    reached=sum(r['reached'] for r in runs))
        for key in ('backups', 'reward', 'value_b0', 'seconds', 'iterations'):
            m, sd = mean_sd([r[key] for r in runs])
            summ[key + '_mean'], summ[key + '_sd'] = m, sd
        summ['stages_mean'] = summ['iterations_mean']
        summ['thesis_backups'], summ['thesis_reward'] = THESIS[sel]
        print(json.dumps(summ), flush=True)
        rows.append(summ)
    text = table(rows, args)
    emit_table(text, args.table)


if __name__ == '__main__':
    main()
