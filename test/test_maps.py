#!/usr/bin/python3
"""The shipped sigma-SLAM maps (maps/<world>/, `make maps`, docs/navigation.md):
  - the directory reloads (slam_grid_check: landmarks.bin, grid.yaml/.pgm, octomap.bt) and its
    grid agrees with the world's obstacles;
  - its grid against the world's true grid (worlds/<world>_grid.yaml): the true obstacle cells
    that face free space have an occupied map cell within 0.3 m (recall), and the occupied map
    cells have a true obstacle within 0.3 m (precision); the same map shifted by 0.5 m fails both
    (so the measure can tell a misplaced map);
  - its frame is the world's (anchored at the tour's known start pose): the wall landmarks lie on
    the true obstacles, the floor landmarks on z = 0, and the trajectory that built the map ends
    at the tour's last waypoint; a 0.3 m / 3 deg offset of the landmarks fails the first check.
The files are small enough for git (< 4 MB each). Runtime: a few seconds."""
import json
import os
import subprocess
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
REPO = os.path.join(HERE, '..')
sys.path.insert(0, os.path.join(REPO, 'src'))
from sigma_robot.make_maps import read_landmarks, read_tum  # noqa: E402
from sigma_robot.nav_eval import read_grid  # noqa: E402

# Thresholds (measured values in docs/navigation.md, "Maps / localization used here").
# Measured on the shipped maps (seed 1): office share 0.987, recall 0.949, precision 0.985, wall
# landmarks on obstacles 0.976; reception 0.972, 0.962, 0.787 (its standing people are obstacles
# in the map, not in the true grid), 0.802. Shifted 0.5 m: recall 0.50 / 0.37, precision 0.29 /
# 0.07; landmarks moved 0.3 m / 3 deg: 0.30 / 0.44.
MIN = {'office': {'share': 0.97, 'recall': 0.90, 'precision': 0.92, 'wall_landmarks': 0.93},
       'reception': {'share': 0.95, 'recall': 0.90, 'precision': 0.72, 'wall_landmarks': 0.75}}
MAX_SHIFTED = {'recall': 0.6, 'precision': 0.6}
NEAR = 0.3  # m


def occupied_near(occ, res, origin, xy, radius=NEAR):
    """For points xy (N x 2, metres): is an occupied cell of `occ` within `radius`?"""
    from scipy import ndimage
    dist = ndimage.distance_transform_edt(~occ) * res
    c = np.floor((xy - np.asarray(origin)) / res).astype(int)
    inside = (c[:, 0] >= 0) & (c[:, 1] >= 0) & (c[:, 0] < occ.shape[1]) & (c[:, 1] < occ.shape[0])
    out = np.zeros(len(xy), bool)
    out[inside] = dist[c[inside, 1], c[inside, 0]] <= radius
    return out


def cells_xy(mask, res, origin):
    rc = np.argwhere(mask)
    return np.column_stack([origin[0] + (rc[:, 1] + 0.5) * res, origin[1] + (rc[:, 0] + 0.5) * res])


def grid_scores(world, shift=(0.0, 0.0)):
    from scipy import ndimage
    tocc, tunk, tres, torg = read_grid(os.path.join(REPO, 'worlds', world + '_grid.yaml'))
    mocc, munk, mres, morg = read_grid(os.path.join(REPO, 'maps', world, 'grid.yaml'))
    morg = (morg[0] + shift[0], morg[1] + shift[1])
    # true obstacle cells facing free space (the faces a camera can see), inside the mapped area
    faces = tocc & ndimage.binary_dilation(~tocc & ~tunk, np.ones((3, 3)))
    fxy = cells_xy(faces, tres, torg)
    known = occupied_near(~munk, mres, morg, fxy, 2 * mres)  # the map knows the place
    recall = occupied_near(mocc, mres, morg, fxy[known]).mean()
    precision = occupied_near(tocc, tres, torg, cells_xy(mocc, mres, morg)).mean()
    return {'recall': float(recall), 'precision': float(precision), 'faces': int(known.sum())}


def landmark_score(world, dxy=(0.0, 0.0), dyaw=0.0):
    lm = read_landmarks(os.path.join(REPO, 'maps', world, 'landmarks.bin'))
    p = lm['p']
    c, s = np.cos(dyaw), np.sin(dyaw)
    xy = np.column_stack([c * p[:, 0] - s * p[:, 1] + dxy[0], s * p[:, 0] + c * p[:, 1] + dxy[1]])
    tocc, _, tres, torg = read_grid(os.path.join(REPO, 'worlds', world + '_grid.yaml'))
    wall = (p[:, 2] > 0.15) & (p[:, 2] < 1.9)
    floor = np.abs(p[:, 2]) < 0.05
    return {'landmarks': len(p), 'wall': int(wall.sum()), 'floor': int(floor.sum()),
            'wall_on_obstacles': float(occupied_near(tocc, tres, torg, xy[wall], 0.2).mean()),
            'floor_z_median': float(np.median(np.abs(p[floor, 2]))) if floor.any() else float('nan')}


class TestShippedMaps(unittest.TestCase):
    def check_world(self, world, last_waypoint):
        d = os.path.join(REPO, 'maps', world)
        for f in ('landmarks.bin', 'grid.yaml', 'grid.pgm', 'octomap.bt', 'trajectory.tum', 'report.json'):
            self.assertTrue(os.path.isfile(os.path.join(d, f)), f)
            self.assertLess(os.path.getsize(os.path.join(d, f)), 4e6, f)
        chk = subprocess.run(['rosrun', 'sigma_robot', 'slam_grid_check', '--map', d, '--world', world],
                             stdout=subprocess.PIPE, universal_newlines=True, check=True)
        g = json.loads(chk.stdout.strip().splitlines()[-1])
        print(world, 'slam_grid_check', g)
        self.assertGreater(g['landmarks'], 1000)
        self.assertGreaterEqual(g['share'], MIN[world]['share'], g)

        s = grid_scores(world)
        print(world, 'grid vs truth', s)
        self.assertGreaterEqual(s['recall'], MIN[world]['recall'], s)
        self.assertGreaterEqual(s['precision'], MIN[world]['precision'], s)
        bad = grid_scores(world, shift=(0.5, 0.5))
        print(world, 'grid shifted 0.5 m', bad)
        self.assertLess(bad['recall'], MAX_SHIFTED['recall'], bad)
        self.assertLess(bad['precision'], MAX_SHIFTED['precision'], bad)

        lm = landmark_score(world)
        print(world, 'landmarks', lm)
        self.assertGreaterEqual(lm['wall_on_obstacles'], MIN[world]['wall_landmarks'], lm)
        off = landmark_score(world, dxy=(0.3, 0.3), dyaw=np.radians(3))
        print(world, 'landmarks moved 0.3 m / 3 deg', off)
        self.assertLess(off['wall_on_obstacles'], lm['wall_on_obstacles'] - 0.15, off)
        if lm['floor']:
            self.assertLess(lm['floor_z_median'], 0.03, lm)

        traj = read_tum(os.path.join(d, 'trajectory.tum'))  # left optical frame, 1 m above the floor
        end = np.hypot(traj[-1, 1] - last_waypoint[0], traj[-1, 2] - last_waypoint[1])
        print(world, 'trajectory end %.3f m from the last waypoint %s' % (end, last_waypoint))
        self.assertLess(end, 0.3)

    def test_office(self):
        self.check_world('office', (8.0, 5.0))

    def test_reception(self):
        self.check_world('reception', (1.5, 6.0))


if __name__ == '__main__':
    unittest.main()
