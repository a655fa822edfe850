"""Random-path robustness runs (issue #10), shared by bench/eval_robustness.py (`make
eval-robustness`) and test/test_robustness_random_path.py (CI: one short seeded path).

A run: `random_path` (seeded A* goals, worlds/paths format) -> `sim_record` (seeded, with
systematic wheel-odometry errors on top of the random walk) -> the offline tools, which drive
the nodelets' own front-end classes, with and without the wheel-odometry bridge, same bag.
"""
import json
import os

import numpy as np

from sigma_robot import evaluation
from sigma_robot.testing import exe, last_json, run, sim_record

REPO = evaluation.REPO
# The robot's platform file (what launch/pipeline.launch loads): its wheel-odometry model
PLATFORM = ['--params', os.path.join(REPO, 'params', 'wheel_odometry.yaml')]

# Recording settings of the evaluation (5 Hz keeps a 50 m path near 900 frames).
RECORD = {'rate': 5, 'speed': 0.4, 'turn_rate': 30}
ODOM_BIAS = '0.01,0.02'  # odometry reads 1 % long, turns 2 % large (plus the random walk)


def make_path(world, seed, length, out):
    """Writes a random path CSV; returns random_path's JSON summary."""
    return last_json(run([exe('random_path'), '--world', world, '--seed', str(seed),
                          '--length', str(length), '--out', out]).stdout)


def record(world, path_csv, bag, seed, odom_bias=ODOM_BIAS, **kw):
    opts = dict(RECORD)
    opts.update(kw)
    sim_record(bag, path_csv, seed=seed, world=world, rate=opts['rate'], speed=opts['speed'],
               turn_rate=opts['turn_rate'], extra=['--odom-bias', odom_bias])


def _ate(gt, est):
    return evaluation.evo_ape(gt, est, align=True)['rmse']


def vo(bag, tmp, tag, wheel=True):
    """vo_offline: dict(ate, distance, drift_pct, end_m, summary)."""
    out, gt = os.path.join(tmp, 'vo_%s.tum' % tag), os.path.join(tmp, 'vo_%s.gt.tum' % tag)
    r = run([exe('vo_offline'), '--bag', bag, '--out', out, '--gt-out', gt] + PLATFORM +
            ([] if wheel else ['--no-wheel']))
    s = last_json(r.stdout)
    dist = evaluation.path_length(gt)
    ate = _ate(gt, out)
    err = evaluation.per_frame_errors(gt, out)
    return {'ate': ate, 'distance': dist, 'drift_pct': 100 * ate / dist,
            'end_m': float(err['position'][-1]), 'frames': s['frames'], 'vo_failed': s['failed'],
            'sources': s.get('sources', {})}


def slam(bag, tmp, tag, wheel=True, particles=100, proposal='mixture', seed=1, extra=()):
    """slam_offline: dict(ate, summary...)."""
    out, gt = os.path.join(tmp, 'slam_%s.tum' % tag), os.path.join(tmp, 'slam_%s.gt.tum' % tag)
    log = os.path.join(tmp, 'slam_%s.csv' % tag)
    r = run([exe('slam_offline'), '--bag', bag, '--out-traj', out, '--gt-out', gt,
             '--particles', str(particles), '--proposal', proposal, '--seed', str(seed),
             '--log', log] + PLATFORM + ([] if wheel else ['--no-wheel']) + list(extra))
    s = last_json(r.stdout)
    return {'ate': _ate(gt, out), 'mixture_frames': s['mixture_frames'],
            'vo_failed': s['vo_failed'], 'sources': s.get('sources', {}), 'frames': s['frames'],
            'ms_per_frame': s['ms_per_frame_mean'], 'log': log}


# The mapping tour of sigma-MCL's maps: a panorama in each room and the curated loop driven
# both ways (worlds/paths/office_coverage.csv). The curated loop alone (office_loop50.csv,
# one direction) never looks north from the world's start at (8, 5), where every random path
# begins: there the view had 0-2 map correspondences the true pose explains, and the global
# start could only converge ~260 frames later, once the path reached walls the loop had seen.
MAP_TOUR = 'office_coverage.csv'


def build_map(world, tmp, seed=100, tour=MAP_TOUR):
    """A truth landmark map of `world` from a mapping tour (mcl_build_truth_map); reused when
    `tmp`/map_<world>_<tour>/landmarks.bin exists (the tour and its seed are fixed)."""
    name = 'map_%s_%s' % (world, os.path.splitext(tour)[0])
    out = os.path.join(tmp, name)
    if os.path.exists(os.path.join(out, 'landmarks.bin')):
        return out
    bag = os.path.join(tmp, name + '.bag')
    sim_record(bag, os.path.join(REPO, 'worlds', 'paths', tour), seed=seed, world=world, rate=5,
               speed=0.4, turn_rate=30)
    build_truth_map(bag, out)
    os.remove(bag)
    return out


def build_truth_map(bag, out):
    """mcl_build_truth_map on a recorded bag (every 2nd frame), as build_map does; returns out."""
    run([exe('mcl_build_truth_map'), '--bag', bag, '--out', out, '--every', '2'])
    return out


def lost_runs(err, pos=0.2, deg=6.0, start=0):
    """Longest run of consecutive frames from `start` with error >= pos m or >= deg heading."""
    bad = (np.asarray(err['position'][start:]) >= pos) | (np.asarray(err['heading_deg'][start:]) >= deg)
    longest = cur = 0
    for b in bad:
        cur = cur + 1 if b else 0
        longest = max(longest, cur)
    return longest


def mcl(bag, map_dir, tmp, tag, wheel=True, seed=1, particles=500):
    """mcl_offline from a global start: frames until within 0.2 m / 6 deg (first frame from
    which the error stays below for 10 frames), longest lost run after that."""
    out, gt = os.path.join(tmp, 'mcl_%s.tum' % tag), os.path.join(tmp, 'mcl_%s.gt.tum' % tag)
    r = run([exe('mcl_offline'), '--bag', bag, '--map', map_dir, '--out-traj', out,
             '--gt-out', gt, '--seed', str(seed), '--particles', str(particles)] + PLATFORM +
            ([] if wheel else ['--no-wheel']))
    s = last_json(r.stdout)
    err = evaluation.per_frame_errors(gt, out)
    ok = (err['position'] < 0.2) & (err['heading_deg'] < 6.0)
    conv = None
    for k in range(len(ok)):
        if ok[k:k + 10].all() and len(ok[k:k + 10]) == 10:
            conv = k
            break
    init = s['initialized_frame']
    return {'initialized_frame': init,
            'converged_frame': None if conv is None else init + conv,
            'lost_max': None if conv is None else lost_runs(err, start=conv),
            'median_err_m': float(np.median(err['position'])) if len(err['position']) else None,
            'reseeds': s['reseeds'], 'sources': s.get('sources', {}), 'map_tour': MAP_TOUR}


def dump(obj, path):
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        json.dump(obj, f, indent=1, sort_keys=True)
    os.replace(tmp, path)
