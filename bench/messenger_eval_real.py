#!/usr/bin/python3
"""HOMER's seeded deliveries on the real simulator stack (issue 15; docs/messenger.md), one
simulation at a time: for each seed and policy `run_task messenger --seed N --out DIR/...`
(realtime factor 2), one JSON line per run appended to --jsonl (resumable: runs already there
are skipped), then the Markdown table (--table) of every run in the file and a summary per
policy. The seed sets the scenario as on the mock (receiver at location 1 + seed % 2, the
receiver's name left empty at the first ask when seed % 5 == 3; when seed % 5 == 4 the run is
localized by sigma-MCL in the shipped map and nodes/localization_degrader gives sigma-MCL a
wrong, uncertain pose 10 s into the route to the receiver; the other runs use ground-truth
localization).

  nice -n 10 bench/messenger_eval_real.py --seeds 1-8 --policies pomdp,msmdp \
      --jsonl bench/messenger_eval_real.jsonl --table out/messenger_eval_real.md
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

from sigma_robot.testing import exe

POLICY_ARGS = {'pomdp': ['--policy', 'pomdp'],
               'msmdp': ['--policy', 'msmdp', '--arbiter', 'priority'],
               'msmdp_value': ['--policy', 'msmdp', '--arbiter', 'value']}


def seeds_of(text):
    out = []
    for part in text.split(','):
        a, _, b = part.partition('-')
        out += list(range(int(a), int(b or a) + 1))
    return out


def name_of(r):
    return r['policy'] if r['policy'] == 'pomdp' else 'msmdp %s' % r['arbiter']


def table(runs):
    lines = ['| seed | policy | sender -> receiver (location) | missing answer | degraded | '
             'delivered | right person | contacts | sim time [s] | questions | '
             'locations tried | actions / note |', '|' + '---|' * 12]
    for r in runs:
        note = r.get('error') or ' '.join(r.get('actions', []))
        d = r.get('degraded')
        lines.append('| %d | %s | %s -> %s (%s) | %s | %s | %s | %s | %s | %s | %s | %s | %s |' % (
            r['seed'], name_of(r), r.get('sender'), r.get('receiver'), r.get('receiver_at'),
            r.get('missing_answer'), 'route %d, t %s' % (d['route'], d['t']) if d else '-',
            r.get('delivered'), r.get('right_person'),
            r.get('contacts'), r.get('sim_time_s'), r.get('questions'),
            r.get('locations_tried'), note))
    lines += ['', '| policy | runs | right person | wrong / none | contacts (runs with any) | '
              'time per right delivery [s] mean (max) | questions (mean) |', '|' + '---|' * 7]
    for name in sorted(set(name_of(r) for r in runs)):
        rs = [r for r in runs if name_of(r) == name]
        ok = [r for r in rs if r.get('right_person')]
        lines.append('| %s | %d | %d | %d | %d (%d) | %s | %s |' % (
            name, len(rs), len(ok), sum(1 for r in rs if r.get('delivered') and
                                        not r.get('right_person')),
            sum(r.get('contacts') or 0 for r in rs), sum(1 for r in rs if r.get('contacts')),
            '%.1f (%.1f)' % (statistics.mean(r['sim_time_s'] for r in ok),
                             max(r['sim_time_s'] for r in ok)) if ok else '-',
            '%.2f' % statistics.mean(r.get('questions') or 0 for r in rs)))
    return '\n'.join(lines) + '\n'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--seeds', default='1-8')
    ap.add_argument('--policies', default='pomdp,msmdp')
    ap.add_argument('--jsonl', default='bench/messenger_eval_real.jsonl')
    ap.add_argument('--table')
    ap.add_argument('--out', default='out/messenger_eval_real')
    ap.add_argument('--time-limit', type=float, default=480)
    ap.add_argument('--realtime-factor', type=float, default=2.0)
    a = ap.parse_args()
    done = []
    if os.path.exists(a.jsonl):
        with open(a.jsonl) as f:
            done = [json.loads(l) for l in f if l.strip()]
    have = set((r['seed'], r['policy'] if r['policy'] == 'pomdp' else
                'msmdp' if r['arbiter'] == 'priority' else 'msmdp_value') for r in done)
    for seed in seeds_of(a.seeds):
        for pol in a.policies.split(','):
            if (seed, pol) in have:
                continue
            out = os.path.join(a.out, '%s_%d' % (pol, seed))
            r = subprocess.run([exe('run_task'), 'messenger', '--world', 'office', '--seed',
                                str(seed), '--out', out, '--time-limit', str(a.time_limit),
                                '--realtime-factor', str(a.realtime_factor),
                                '--wall-limit', str(3 * a.time_limit)] + POLICY_ARGS[pol] +
                               (['--localization', 'mcl'] if seed % 5 == 4 else []),
                               stdout=subprocess.PIPE, universal_newlines=True)
            lines = r.stdout.strip().splitlines()
            res = json.loads(lines[-1]) if lines else {'error': 'no output (%d)' % r.returncode}
            res.setdefault('seed', seed)
            res.setdefault('policy', pol.split('_')[0])
            res.setdefault('arbiter', None if pol == 'pomdp' else
                           ('value' if pol.endswith('value') else 'priority'))
            print(json.dumps(res))
            sys.stdout.flush()
            with open(a.jsonl, 'a') as f:
                f.write(json.dumps(res) + '\n')
            done.append(res)
    done.sort(key=lambda r: (r['seed'], name_of(r)))
    text = table(done)
    if a.table:
        os.makedirs(os.path.dirname(os.path.abspath(a.table)), exist_ok=True)
        with open(a.table, 'w') as f:
            f.write(text)
    print(text)


if __name__ == '__main__':
    main()
