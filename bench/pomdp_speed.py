#!/usr/bin/python3
"""Perseus speed: seconds to reach given V(b0) values on Hallway2 and Tag, and backups per
second. One JSON object per (problem, target). Needs the built `pomdp` tool.

  bench/pomdp_speed.py [--selection sm] [--seed 1] [--time-limit 60]
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from sigma_robot.pomdp_testutil import BENCH, REPO, find_executable  # noqa: E402

PROBLEMS = [  # name, file, beliefs, V(b0) targets
    ('hallway2', os.path.join(BENCH, 'hallway2.POMDP'), 1000, [0.30, 0.338, 0.356, 0.40]),
    ('tag', os.path.join(REPO, 'models', 'tag.pomdp'), 10000, [-10.0, -6.5, -6.2, -6.1]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--selection', default='sm')
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--time-limit', type=float, default=60)
    args = ap.parse_args()
    for name, model, beliefs, targets in PROBLEMS:
        out = subprocess.run([find_executable('pomdp'), 'solve', model, '--collection', 'random',
                              '--selection',
                              args.selection, '--beliefs', str(beliefs), '--seed',
                              str(args.seed), '--time-limit', str(args.time_limit),
                              '--history'], stdout=subprocess.PIPE, universal_newlines=True,
                             check=True)
        lines = [json.loads(l) for l in out.stdout.splitlines() if l.strip()]
        stages, final = lines[:-1], lines[-1]
        for t in targets:
            hit = next((s for s in stages if s['value_b0'] >= t), None)
            print(json.dumps(dict(
                case='%s_reach_%g' % (name, t), problem=name, selection=args.selection,
                beliefs=beliefs, target_value_b0=t,
                seconds_to_target=hit['seconds'] if hit else None,
                backups_to_target=hit['backups'] if hit else None,
                final_value_b0=final['value_b0'], total_seconds=final['seconds'],
                backups_per_second=final['backups'] / final['seconds'])), flush=True)


if __name__ == '__main__':
    main()
