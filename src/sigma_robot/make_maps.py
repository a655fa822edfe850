"""`make maps`: the shipped sigma-SLAM maps of the simulator worlds (maps/<world>/, docs/navigation.md).

For each world, one seeded pipeline:
  1. sim_record drives the world's mapping tour (worlds/paths/<world>_map_tour.csv) with the
     camera at the navigator's head tilt (0.5 rad: the views sigma-MCL will see while the robot
     navigates) into a bag (out/maps/<world>.bag, not shipped);
  2. slam_offline builds the map from it, given the run's known start pose (`--start-pose`: the
     tour's first waypoint, facing the second, where sim_record starts the robot) as the base's
     pose in the map at the first frame: `map` is the world frame, so a goal (x, y) in map is
     (x, y) in the world file and in /ground_truth/odom (the bag's ground truth is used only to
     report the trajectory error);
  3. slam_grid_check reloads the saved directory and compares its grid with the world's
     obstacles; the numbers go to maps/<world>/report.json (with the trajectory error against the
     ground truth, in the map frame without any alignment: the anchoring check).
Landmarks: only those seen in >= `min_observations` frames are saved (maps/slam_params.yaml),
to keep landmarks.bin small enough for git.

  python3 -m sigma_robot.make_maps [--worlds office,reception] [--seed 1] [--work out/maps]
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

TILT_DEG = math.degrees(0.5)  # the navigator's ~head_tilt
RECORD = ['--max-time', '1200', '--rate', '5', '--speed', '0.5', '--turn-rate', '30', '--tilt', '%.4f' % TILT_DEG]
PARTICLES = 100

LANDMARK_DTYPE = np.dtype([('p', '<f8', 3), ('c', '<f8', 9), ('scale', '<f4'), ('orientation', '<f4'),
                           ('descriptor', 'u1', 128), ('observations', '<u4'), ('last_seen', '<f8')])


def share_dir():
    return subprocess.run(['rospack', 'find', 'sigma_robot'], stdout=subprocess.PIPE,
                          universal_newlines=True, check=True).stdout.strip()


def read_landmarks(path):
    """landmarks.bin (docs/map_format.md, version 1) -> numpy structured array."""
    with open(path, 'rb') as f:
        data = f.read()
    if data[:4] != b'SGLM':
        raise ValueError('%s: not a landmark file (bad magic)' % path)
    version = int.from_bytes(data[4:8], 'little')
    count = int.from_bytes(data[8:16], 'little')
    if version != 1 or len(data) != 16 + count * LANDMARK_DTYPE.itemsize:
        raise ValueError('%s: version %d, %d landmarks, %d bytes: not a version-1 file of that size'
                         % (path, version, count, len(data)))
    return np.frombuffer(data, LANDMARK_DTYPE, count, 16)


def read_tum(path):
    rows = [list(map(float, l.split())) for l in open(path) if l.strip() and not l.startswith('#')]
    return np.array(rows)


def trajectory_error(est, gt):
    """Position error of each estimated pose against the ground truth with the same stamp
    (nearest within 1 ms), both in the map = world frame: no alignment."""
    idx = np.searchsorted(gt[:, 0], est[:, 0]).clip(1, len(gt) - 1)
    idx -= (np.abs(gt[idx - 1, 0] - est[:, 0]) < np.abs(gt[idx, 0] - est[:, 0]))
    ok = np.abs(gt[idx, 0] - est[:, 0]) < 1e-3
    return np.linalg.norm(est[ok, 1:4] - gt[idx[ok], 1:4], axis=1)


def tour_start(path):
    """(x, y, yaw_deg) where sim_record starts the robot: the first waypoint facing the second."""
    pts = [tuple(map(float, l.split(','))) for l in open(path) if l.strip() and not l.startswith('#')]
    (x0, y0), (x1, y1) = pts[0], pts[1]
    return x0, y0, math.degrees(math.atan2(y1 - y0, x1 - x0))


def run(cmd, **kw):
    print('+ ' + ' '.join(cmd), flush=True)
    return subprocess.run(cmd, check=True, **kw)


def make_map(world, seed, work, share, out_root, particles=PARTICLES, reuse_bag=False):
    os.makedirs(work, exist_ok=True)
    bag = os.path.join(work, world + '.bag')
    tour = os.path.join(share, 'worlds', 'paths', world + '_map_tour.csv')
    out = os.path.join(out_root, world)
    if not (reuse_bag and os.path.isfile(bag)):
        run(['rosrun', 'sigma_robot', 'sim_record', '--world', world, '--path', tour, '--seed', str(seed),
             '--out', bag] + RECORD)
    traj, gt = os.path.join(work, world + '.slam.tum'), os.path.join(work, world + '.gt.tum')
    res = run(['rosrun', 'sigma_robot', 'slam_offline', '--bag', bag, '--particles', str(particles),
               '--seed', str(seed), '--start-pose', '%g,%g,%.6f' % tour_start(tour),
               '--params', os.path.join(out_root, 'slam_params.yaml'), '--out-traj', traj, '--gt-out', gt, '--out-map', out],
              stdout=subprocess.PIPE, universal_newlines=True)
    slam = json.loads([l for l in res.stdout.splitlines() if l.startswith('{')][-1])
    chk = run(['rosrun', 'sigma_robot', 'slam_grid_check', '--map', out, '--world', world],
              stdout=subprocess.PIPE, universal_newlines=True)
    grid = json.loads([l for l in chk.stdout.splitlines() if l.startswith('{')][-1])
    err = trajectory_error(read_tum(traj), read_tum(gt))
    sizes = {f: os.path.getsize(os.path.join(out, f)) for f in sorted(os.listdir(out))}
    report = {'world': world, 'tour': os.path.relpath(tour, share), 'start_pose': tour_start(tour), 'seed': seed, 'particles': particles,
              'record': RECORD, 'frames': slam['frames'], 'landmarks': slam['landmarks'],
              'distance_m': slam.get('distance_m'),
              'traj_error_m': {'median': round(float(np.median(err)), 3), 'max': round(float(err.max()), 3),
                               'end': round(float(err[-1]), 3)},
              'grid_check': grid, 'bytes': sizes}
    with open(os.path.join(out, 'report.json'), 'w') as f:
        json.dump(report, f, indent=1)
        f.write('\n')
    print(json.dumps(report), flush=True)
    return report


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--worlds', default='office,reception')
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--particles', type=int, default=PARTICLES)
    ap.add_argument('--work', default='out/maps', help='bags and trajectories (not shipped)')
    ap.add_argument('--reuse-bags', action='store_true', help='keep an existing WORK/<world>.bag (same seed and tour)')
    ap.add_argument('--out', default=None, help='maps root (default: the package\'s maps/)')
    a = ap.parse_args(argv)
    share = share_dir()
    for w in a.worlds.split(','):
        make_map(w, a.seed, a.work, share, a.out or os.path.join(share, 'maps'), a.particles, a.reuse_bags)
    return 0


if __name__ == '__main__':
    sys.exit(main())
