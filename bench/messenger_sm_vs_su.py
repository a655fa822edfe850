#!/usr/bin/python3
"""Does SM need fewer backups than SU at equal reward? (issue 13, thesis Table 4.1)

Paired by seed over the per-seed lines of bench/messenger_pomdp_bench.py (Perseus on the
messenger POMDP, 3,500 random beliefs, uniform b0, until V(b0) >= 4.5, then simulations of
the policy). Lines without a "score" key are the default score ("stage"; SU does not use one).
Missing (selection, score, seed) runs are solved first with messenger_pomdp_bench.py and
appended to --jsonl. Prints a Markdown table (mean +- sd over seeds of backups and simulated
discounted reward; per configuration against SU on the same seed: mean and sd of the backup
difference, how many seeds have fewer backups than SU, the paired t statistic, the mean reward
difference) and one JSON line per configuration.

  source .ws/devel/setup.bash
  nice -n 10 bench/messenger_sm_vs_su.py --seeds 10 --runs 2000 \\
      --from-jsonl bench/messenger_pomdp_bench_run.jsonl --jsonl bench/messenger_sm_vs_su_run.jsonl \\
      --configs su:stage,sm:stage,sm:total [--table docs/x.md]
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from sigma_robot.evaluation import emit_table  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def mean_sd(xs):
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, sd


def load(paths, runs, target):
    """(selection, score, seed) -> the latest matching per-seed line."""
    out = {}
    for path in paths:
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for line in f:
                r = json.loads(line)
                if 'seed' not in r or r.get('problem') != 'messenger':
                    continue
                if r.get('runs', runs) != runs or r.get('target', target) != target:
                    continue
                score = 'stage' if r['selection'] == 'su' else r.get('score', 'stage')
                out[(r['selection'], score, r['seed'])] = r
    return out


def summarise(lines, configs, seeds):
    su = {s: lines[('su', 'stage', s)] for s in seeds if ('su', 'stage', s) in lines}
    rows = []
    for sel, score in configs:
        rs = [lines[(sel, score, s)] for s in seeds if (sel, score, s) in lines]
        if not rs:
            continue
        row = dict(selection=sel, score=score, seeds=len(rs),
                   reached=sum(bool(r['reached']) for r in rs),
                   backups_per_seed=[r['backups'] for r in rs])
        row['backups_mean'], row['backups_sd'] = mean_sd([r['backups'] for r in rs])
        row['reward_mean'], row['reward_sd'] = mean_sd([r['reward'] for r in rs])
        paired = [r for r in rs if r['seed'] in su]
        if sel != 'su' and len(paired) > 1:
            d = [r['backups'] - su[r['seed']]['backups'] for r in paired]
            dr = [r['reward'] - su[r['seed']]['reward'] for r in paired]
            row['paired_seeds'] = len(d)
            row['diff_mean'], row['diff_sd'] = mean_sd(d)
            row['diff_percent'] = 100.0 * row['diff_mean'] / mean_sd(
                [su[r['seed']]['backups'] for r in paired])[0]
            row['fewer_than_su'] = sum(x < 0 for x in d)
            row['t_paired'] = (row['diff_mean'] / (row['diff_sd'] / math.sqrt(len(d)))
                               if row['diff_sd'] > 0 else 0.0)
            row['reward_diff_mean'], row['reward_diff_sd'] = mean_sd(dr)
        rows.append(row)
    return rows


def table(rows):
    out = ['| heuristic, score | seeds | reached V(b0) target | backups (mean ± sd) | backups − SU, paired (mean ± sd, %)'
           ' | seeds with fewer backups than SU | paired t | simulated reward (mean ± sd) |'
           ' reward − SU (mean ± sd) |',
           '|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        name = r['selection'].upper() + ('' if r['selection'] == 'su' else ', ' + r['score'])
        if 'diff_mean' in r:
            diff = '%+.0f ± %.0f (%+.1f %%)' % (r['diff_mean'], r['diff_sd'], r['diff_percent'])
            fewer = '%d / %d' % (r['fewer_than_su'], r['paired_seeds'])
            t = '%.2f' % r['t_paired']
            rd = '%+.3f ± %.3f' % (r['reward_diff_mean'], r['reward_diff_sd'])
        else:
            diff = fewer = t = rd = '—'
        out.append('| %s | %d | %d / %d | %.0f ± %.0f | %s | %s | %s | %.3f ± %.3f | %s |'
                   % (name, r['seeds'], r['reached'], r['seeds'], r['backups_mean'], r['backups_sd'], diff, fewer, t,
                      r['reward_mean'], r['reward_sd'], rd))
    return '\n'.join(out) + '\n'


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', type=int, default=10)
    ap.add_argument('--runs', type=int, default=2000, help='simulations per policy')
    ap.add_argument('--target', type=float, default=4.5)
    ap.add_argument('--configs', default='su:stage,sm:stage,sm:total',
                    help='selection:score pairs (score: stage | total)')
    ap.add_argument('--from-jsonl', action='append', default=[],
                    help='earlier per-seed logs to reuse (repeatable)')
    ap.add_argument('--jsonl', help='log of the runs this call makes (also read)')
    ap.add_argument('--no-solve', action='store_true', help='only summarise the logs')
    ap.add_argument('--table', help='write the Markdown table here')
    args = ap.parse_args()
    configs = [tuple(c.split(':')) for c in args.configs.split(',')]
    seeds = list(range(1, args.seeds + 1))
    logs = args.from_jsonl + ([args.jsonl] if args.jsonl else [])
    lines = load(logs, args.runs, args.target)
    if not args.no_solve:
        if not args.jsonl:
            ap.error('--jsonl is needed to solve missing runs')
        for sel, score in configs:
            for s in seeds:
                if (sel, score, s) in lines:
                    continue
                subprocess.check_call(
                    [sys.executable, os.path.join(HERE, 'messenger_pomdp_bench.py'),
                     '--selections', sel, '--score', score, '--round-iterations', '1000',
                     '--first-seed', str(s), '--seeds', '1', '--runs', str(args.runs),
                     '--target', str(args.target), '--jsonl', args.jsonl],
                    stdout=subprocess.DEVNULL)
        lines = load(logs, args.runs, args.target)
    rows = summarise(lines, configs, seeds)
    for r in rows:
        print(json.dumps(r, sort_keys=True))
    text = table(rows)
    emit_table(text, args.table)


if __name__ == '__main__':
    main()
