#!/usr/bin/python3
"""The waiter evaluation (make eval-waiter): run_task waiter over seeds 1..N in the reception,
one JSON line per run (out/eval_waiter/runs.jsonl) and a summary table
(out/eval_waiter/summary.md): success, time, food served, docking error.

    bench/eval_waiter.py [--runs 20] [--first 1] [--jobs 1] [--out out/eval_waiter] [--mock]
        [run_task args...]"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

from sigma_robot.testing import exe, last_json


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--runs', type=int, default=20)
    ap.add_argument('--out', default='out/eval_waiter')
    ap.add_argument('--world', default='reception')
    ap.add_argument('--first', type=int, default=1, help='first seed (seeds first..first+runs-1)')
    ap.add_argument('--jobs', type=int, default=1,
                    help='runs at once (each its own ROS master; only where the cores allow: '
                         'a starved navigator is judged too)')
    args, extra = ap.parse_known_args()
    os.makedirs(args.out, exist_ok=True)

    def run(seed):
        d = os.path.join(args.out, 'seed%02d' % seed)
        r = subprocess.run([exe('run_task'), 'waiter', '--world', args.world, '--seed',
                            str(seed), '--out', d] + extra, stdout=subprocess.PIPE,
                           universal_newlines=True)
        try:
            res = last_json(r.stdout)
        except (IndexError, ValueError):
            res = {'success': False, 'error': 'run_task printed no JSON (exit %d)' % r.returncode}
        res['seed'] = seed
        return res

    rows = []
    seeds = list(range(args.first, args.first + args.runs))
    with open(os.path.join(args.out, 'runs.jsonl'), 'w') as f, \
            concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
        for res in pool.map(run, seeds):
            print(json.dumps(res))
            sys.stdout.flush()
            f.write(json.dumps(res) + '\n')
            f.flush()
            rows.append(res)
            err = res.get('error', '')
            if 'missing' in err or 'does not exist' in err:
                pool.shutdown(wait=False, cancel_futures=True)
                break                            # the stack is not there: no point going on
    ok = sum(1 for r in rows if r.get('success'))
    lines = ['| seed | success | groups served | offers | docking error [m] | [deg] | contacts | sim time [s] |',
             '|---|---|---|---|---|---|---|---|']
    for r in rows:
        lines.append('| %d | %s | %s/%s | %s | %s | %s | %s | %s |' % (
            r['seed'], r.get('success'), r.get('groups_served', '-'), r.get('groups_total', '-'),
            r.get('offers', '-'), r.get('docking_error_m', '-'), r.get('docking_error_deg', '-'),
            r.get('contacts', '-'), r.get('sim_time_s', '-')))
    lines.append('\n%d of %d runs succeeded.' % (ok, len(rows)))
    with open(os.path.join(args.out, 'summary.md'), 'w') as f:
        f.write('\n'.join(lines) + '\n')
    print(json.dumps({'runs': len(rows), 'successes': ok}))


if __name__ == '__main__':
    main()
