#!/usr/bin/python3
"""SPUDD value iteration vs flat value iteration on every staged SPUDD file
(models/spudd/): one JSON line per (file, method) with the `mdp solve` numbers (value at the
file's init, iterations, wall and process CPU seconds, peak RSS, ADD node counts), plus one
line per file with the speed-up (flat CPU / SPUDD CPU) where both ran. Flat VI runs only when
the model has <= 2^16 states. --time-limit applies per solve (checked after each iteration;
0 = none). --checkpoint-dir DIR (long SPUDD runs): `mdp solve --progress 1 --checkpoint
DIR/<file>.ck` logs one JSON line per backup to DIR/<file>.progress.jsonl and checkpoints V_n
every 25 backups; a later call with the same DIR resumes from the checkpoint (same iterates).

    source .ws/devel/setup.bash
    nice -n 10 bench/factored_bench.py [--time-limit 600] [--approx T] [--spudd-args "..."] [FILE ...]
    nice -n 10 bench/factored_bench.py --time-limit 0 --checkpoint-dir out \
        models/spudd/traffic_dual3.spudd          # the 2^20-state file to convergence
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from sigma_robot.pomdp_testutil import REPO, find_executable  # noqa: E402

SPUDD = os.path.join(REPO, 'models', 'spudd')


def solve(path, method, args):
    cmd = [find_executable('mdp'), 'solve', path, '--method', method]
    if args.time_limit:
        cmd += ['--time-limit', str(args.time_limit)]
    if args.approx and method == 'spudd':
        cmd += ['--approx', str(args.approx)]
    if args.spudd_args and method == 'spudd':
        cmd += args.spudd_args.split()
    if args.checkpoint_dir and method == 'spudd':
        base = os.path.join(args.checkpoint_dir, os.path.basename(path))
        cmd += ['--checkpoint', base + '.ck', '--progress', '1']
        if os.path.exists(base + '.ck.json'):
            cmd += ['--resume', base + '.ck']
        with open(base + '.progress.jsonl', 'a') as log:
            out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=log,
                                 universal_newlines=True)
        if out.returncode != 0:
            return {'error': 'mdp solve failed, see ' + base + '.progress.jsonl'}
    else:
        out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             universal_newlines=True)
        if out.returncode != 0:
            return {'error': out.stderr.strip().splitlines()[-1:]}
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('files', nargs='*')
    ap.add_argument('--time-limit', type=float, default=600)
    ap.add_argument('--approx', type=float, default=0)
    ap.add_argument('--checkpoint-dir', default='')
    ap.add_argument('--spudd-args', default='',
                    help='more `mdp solve` options for the SPUDD runs, e.g. '
                         '"--var-order controlled-first --max-memory-mb 7000"')
    args = ap.parse_args()
    files = args.files or sorted(os.path.join(SPUDD, f) for f in os.listdir(SPUDD)
                                 if not f.endswith('.md'))
    for path in files:
        res = {}
        for method in ('spudd', 'flat'):
            info = json.loads(subprocess.run([find_executable('mdp'), 'info', path],
                                             stdout=subprocess.PIPE, universal_newlines=True,
                                             check=True).stdout)
            if method == 'flat' and info['states'] > 2 ** 16:
                continue
            r = solve(path, method, args)
            r.update({'file': os.path.basename(path), 'method': method,
                      'time_limit': args.time_limit, 'approx': args.approx})
            if args.spudd_args and method == 'spudd':
                r['spudd_args'] = args.spudd_args
            res[method] = r
            print(json.dumps(r, sort_keys=True))
            sys.stdout.flush()
        if 'cpu_seconds' in res.get('spudd', {}) and 'cpu_seconds' in res.get('flat', {}):
            print(json.dumps({'file': os.path.basename(path),
                              'speedup_flat_over_spudd':
                                  res['flat']['cpu_seconds'] / res['spudd']['cpu_seconds'],
                              'value_diff': abs(res['flat']['value_init'] -
                                                res['spudd']['value_init'])}))


if __name__ == '__main__':
    main()
