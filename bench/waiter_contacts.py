#!/usr/bin/python3
"""Attributes a run_task waiter run's contacts (docs/supervisor.md): replays the ground-truth
path of DIR/timeline.json against the world's people (standing and scripted walkers, as the
simulator moves them: ping-pong along their path from start_time) and its outer walls, and prints
each new touch (robot disc 0.25 m + body 0.25 m) with whom it was.

    bench/waiter_contacts.py DIR [--world worlds/reception.yaml]"""
import argparse
import json
import math
import os

import yaml


def person_at(p, t):
    if 'path' not in p:
        return p['at']
    path, speed, start = p['path'], p['speed'], p.get('start_time', 0.0)
    length = sum(math.dist(a, b) for a, b in zip(path, path[1:]))
    s = max(0.0, t - start) * speed
    s = min(s, length) if p.get('once') else s % (2 * length)
    if s > length:
        s = 2 * length - s
    for a, b in zip(path, path[1:]):
        seg = math.dist(a, b)
        if s <= seg:
            f = s / seg if seg > 0 else 0.0
            return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
        s -= seg
    return path[-1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('dir')
    ap.add_argument('--world', default=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..',
                                                    'worlds', 'reception.yaml'))
    a = ap.parse_args()
    with open(os.path.join(a.dir, 'timeline.json')) as f:
        tl = json.load(f)
    with open(a.world) as f:
        w = yaml.safe_load(f)
    (x0, y0), (x1, y1) = w['floor']['min'], w['floor']['max']
    touching, n = False, 0
    for t, x, y, _ in tl['path']:
        who = None
        for i, p in enumerate(w.get('people', [])):
            q = person_at(p, t)
            if math.dist(q, (x, y)) < 0.5:
                who = 'person %d (%s) at (%.2f, %.2f)' % (i, 'walker' if 'path' in p else 'standing', q[0], q[1])
        if who is None and (x - 0.25 < x0 + 0.1 or y - 0.25 < y0 + 0.1 or x + 0.25 > x1 - 0.1 or y + 0.25 > y1 - 0.1):
            who = 'an outer wall'
        if who and not touching:
            n += 1
            print(json.dumps({'contact': n, 't': t, 'robot': [x, y], 'with': who}))
        touching = who is not None
    print(json.dumps({'attributed': n, 'counted': tl['result'].get('contacts')}))


if __name__ == '__main__':
    main()
