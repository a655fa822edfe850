#!/usr/bin/python3
"""The messenger's 20-delivery evaluation on the in-process mock (issue 15 acceptance, mock
only: the real-stack runs are bench/messenger_eval_real.py). For seeds 1..N runs
`run_task messenger` (in-process) under the POMDP and the MS-MDP with both arbiters; the seed
sets the scenario (receiver at location 1 + seed % 2; a missing answer when seed % 5 == 3;
the localization degraded when seed % 5 == 4). Prints one JSON line per run and a summary
per policy; --table writes the Markdown table of docs/messenger.md.

  bench/messenger_eval.py [--seeds 20] [--table FILE]
"""
import argparse
import contextlib
import io
import json
import os
import statistics
import sys
import tempfile

from sigma_robot.messenger_task import main as messenger_main

POLICIES = [('pomdp', ['--policy', 'pomdp']),
            ('msmdp priority', ['--policy', 'msmdp', '--arbiter', 'priority']),
            ('msmdp value', ['--policy', 'msmdp', '--arbiter', 'value'])]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--seeds', type=int, default=20)
    ap.add_argument('--table')
    a = ap.parse_args()
    out = tempfile.mkdtemp(prefix='messenger_eval_')
    rows = []
    for name, args in POLICIES:
        runs = []
        for seed in range(1, a.seeds + 1):
            buf = io.StringIO()
            with contextlib.redirect_stdout(buf):
                messenger_main(args + ['--mock', '--world', 'office', '--seed', str(seed), '--out',
                                       os.path.join(out, '%s_%d' % (name.replace(' ', '_'),
                                                                    seed))])
            r = json.loads(buf.getvalue().strip().splitlines()[-1])
            r.pop('actions', None)
            print(json.dumps(r))
            runs.append(r)
        s = {'policy': name, 'runs': len(runs),
             'right_person': sum(r['right_person'] for r in runs),
             'wrong_person': sum(r['delivered'] and not r['right_person'] for r in runs),
             'contacts': sum(r['contacts'] for r in runs),
             'sim_time_s_mean': round(statistics.mean(r['sim_time_s'] for r in runs), 1),
             'sim_time_s_max': max(r['sim_time_s'] for r in runs),
             'questions_mean': round(statistics.mean(r['questions'] for r in runs), 2),
             'locations_tried_mean': round(statistics.mean(r['locations_tried'] for r in runs),
                                           2)}
        print(json.dumps(s))
        sys.stdout.flush()
        rows.append(s)
    if a.table:
        with open(a.table, 'w') as f:
            f.write('| policy | right person | wrong person | contacts | time per delivery '
                    '[s] mean (max) | questions | locations tried |\n'
                    '|---|---|---|---|---|---|---|\n')
            for s in rows:
                f.write('| %s | %d/%d | %d | %d | %.1f (%d) | %.2f | %.2f |\n' % (
                    s['policy'], s['right_person'], s['runs'], s['wrong_person'], s['contacts'],
                    s['sim_time_s_mean'], s['sim_time_s_max'], s['questions_mean'],
                    s['locations_tried_mean']))


if __name__ == '__main__':
    main()
