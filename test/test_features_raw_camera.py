#!/usr/bin/python3
"""A raw (distorted, unrectified) stereo camera through features -> VO -> sigma-SLAM (trajectory
and dense grid) -> sigma-MCL, offline.

Records 24 m of the office loop's first legs with sim_record (320x240, 3 Hz, 211 frames),
re-writes the bag as a raw camera with stereo_raw_bag (plumb_bob k1 = -0.2, k2 = 0.05, raw
focal lengths 1.05 x P's (a narrower raw view loses features: 1.15 x gives ~1.6x the ATE), rectification rotations R1 = (1.0, 1.5, 0) deg and R2 = (1.0, 0.8,
0.3) deg as rotation vectors; camera_info K, D, R, P and the tf optical frames describing
exactly that) and runs vo_offline, slam_offline (--out-map) and mcl_offline on both bags
(in parallel):
  - the raw bag's ground-truth camera frame is the rectified one turned by R1 (the raw left
    optical frame of tf);
  - VO on the raw bag: aligned ATE (evo_ape -a) <= 1.5x the rectified run's and <= 2 % of the
    distance, rotation error within 0.5 * |R1| of the rectified run's;
  - the trajectory is the raw left optical frame: the same VO without the conjugation
    T_raw = R1^T T_rect R1 (computed from the output) has a rotation error larger by about |R1|
    and a clearly larger unaligned end-point error;
  - sigma-SLAM (50 particles) on the raw bag: ATE <= 2x the rectified run's and <= 2 %;
  - its dense grid (--out-map: raw images rectified, points rotated back by R1^T) against the
    world's true grid (slam_grid_check): agreement within 2 points of the rectified bag's grid
    and >= 0.97 (an all-free grid scores ~0.94), walls (occupied cells) within 5 points and
    >= 0.85; against the rectified bag's grid: >= 0.99 of the cells and >= 0.88 of its walls
    (without the R1 rotation of the dense points: 0.988 and 0.81);
  - sigma-MCL (mcl_offline, --init global, 500 particles) with each bag in each map (the
    rectified and the raw bag's): < 0.20 m / 6 deg within 35 frames and staying; the raw bag's
    median / max position error within 3 / 5 cm of the rectified bag's in the same map; its
    heading / rotation errors those of the raw left optical frame (within 0.5 / 0.25 |R1|).
Single short runs are noisy (other sim seeds: raw/rectified VO ATE 0.4x .. 1.3x).
Measured: VO ATE 0.0236 m rectified / 0.0300 m raw (1.27x; without the conjugation: rotation
error 1.73 deg instead of 0.63 deg, unaligned end point 0.44 m instead of 0.13 m); SLAM ATE
0.0321 / 0.0355 m (1.11x). Grid vs the truth: share 0.9921 / 0.9918, walls 0.946 / 0.965;
raw vs rectified grid 0.9952, walls 0.939. MCL: settled from frame 0 in all four runs; median /
max error 0.089 / 0.134 m (rectified bag) and 0.090 / 0.134 m (raw bag) in the rectified map,
0.097 / 0.126 and 0.096 / 0.126 m in the raw map; heading max 0.39 / 0.37 and 0.54 / 0.63 deg.
Runtime: about 65 s on 2 cores (32 s of it before the grid and MCL checks)."""
import json
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
from sigma_robot import evaluation  # noqa: E402
from sigma_robot.evaluation import settled_at  # noqa: E402
from sigma_robot.testing import exe, last_json, run, run_parallel, sim_record  # noqa: E402

LEFT_ROT = (1.0, 1.5, 0.0)   # degrees, rotation vector of R1 (x_rect = R1 x_raw)
RIGHT_ROT = (1.0, 0.8, 0.3)
FOCAL_SCALE = 1.05  # raw K = 1.05 x P's focal lengths (barrel corners: ~8 % black pixels)
TRUE_GRID = os.path.join(HERE, '..', 'worlds', 'office_grid.yaml')
PATH = [(4, 3), (12, 3), (14.5, 5), (17.2, 5), (17.2, 15)]  # office_loop50's first legs


def rodrigues(deg):
    v = np.radians(np.asarray(deg, dtype=float))
    a = np.linalg.norm(v)
    if a == 0:
        return np.eye(3)
    k = v / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def matrix_to_quat(R):
    w = math.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    return np.array([x, y, z, w])


def poses(tum):
    t, p, q = evaluation.read_tum(tum)
    out = []
    for i in range(len(t)):
        T = np.eye(4)
        T[:3, :3] = evaluation.quat_to_matrix(q[i])
        T[:3, 3] = p[i]
        out.append(T)
    return t, out


def write_tum(path, stamps, Ts):
    with open(path, 'w') as f:
        for t, T in zip(stamps, Ts):
            q = matrix_to_quat(T[:3, :3])
            f.write('%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n' % ((t,) + tuple(T[:3, 3]) + tuple(q)))


class TestFeaturesRawCamera(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = t = tempfile.mkdtemp(prefix='features_raw_camera_')
        cls.rect_bag = os.path.join(t, 'rect.bag')
        cls.raw_bag = os.path.join(t, 'raw.bag')
        # The frame count follows from the driven path and its pacing: every tool must use
        # every recorded frame (sim_record's own count), whatever that count is.
        cls.recorded = last_json(sim_record(cls.rect_bag, PATH, seed=4, rate=3, speed=0.5,
                                            turn_rate=30).stdout)['frames']
        r = run([exe('stereo_raw_bag'), '--in', cls.rect_bag, '--out', cls.raw_bag,
                 '--k1', '-0.2', '--k2', '0.05', '--focal-scale', str(FOCAL_SCALE), '--left-rot', '%g,%g,%g' % LEFT_ROT,
                 '--right-rot', '%g,%g,%g' % RIGHT_ROT])
        cls.rawbag_summary = last_json(r.stdout)
        f = {k: os.path.join(t, k) for k in ('vo_rect.tum', 'gt_rect.tum', 'vo_raw.tum',
                                              'gt_raw.tum', 'sl_rect.tum', 'slg_rect.tum',
                                              'sl_raw.tum', 'slg_raw.tum', 'vo_noconj.tum')}
        cls.f = f
        outs = run_parallel([
            [exe('vo_offline'), '--bag', cls.rect_bag, '--out', f['vo_rect.tum'], '--gt-out',
             f['gt_rect.tum']],
            [exe('vo_offline'), '--bag', cls.raw_bag, '--out', f['vo_raw.tum'], '--gt-out',
             f['gt_raw.tum']]])
        cls.vo_summary = [last_json(o) for o in outs]
        cls.maps = {k: os.path.join(t, 'maps', k) for k in ('rect', 'raw')}
        outs = run_parallel([
            [exe('slam_offline'), '--bag', b, '--particles', '50', '--seed', '1', '--out-traj',
             f[tr], '--gt-out', f[g], '--out-map', cls.maps[m]]
            for b, tr, g, m in ((cls.rect_bag, 'sl_rect.tum', 'slg_rect.tum', 'rect'),
                                (cls.raw_bag, 'sl_raw.tum', 'slg_raw.tum', 'raw'))])
        cls.slam_summary = [last_json(o) for o in outs]
        # The dense grids against the world's true grid, and the raw one against the rectified.
        def grid_check(m, truth):
            return last_json(run([exe('slam_grid_check'), '--map', m, '--truth', truth]).stdout)

        cls.grid = {k: grid_check(cls.maps[k], TRUE_GRID) for k in ('rect', 'raw')}
        cls.grid['raw_vs_rect'] = grid_check(cls.maps['raw'],
                                             os.path.join(cls.maps['rect'], 'grid.yaml'))
        # sigma-MCL, global start, each bag in each map (the four in parallel).
        cls.mcl_runs = [(m, b) for m in ('rect', 'raw') for b in ('rect', 'raw')]

        def mcl_out(m, b):
            return [os.path.join(t, 'mcl_%s_in_%s%s' % (b, m, e)) for e in ('.tum', '.gt.tum')]

        outs = run_parallel([
            [exe('mcl_offline'), '--bag', cls.rect_bag if b == 'rect' else cls.raw_bag,
             '--map', cls.maps[m], '--out-traj', mcl_out(m, b)[0], '--gt-out', mcl_out(m, b)[1],
             '--init', 'global', '--seed', '1'] for m, b in cls.mcl_runs])
        cls.mcl_summary = {r: last_json(o) for r, o in zip(cls.mcl_runs, outs)}
        cls.mcl_err = {r: evaluation.per_frame_errors(mcl_out(*r)[1], mcl_out(*r)[0])
                       for r in cls.mcl_runs}
        cls.R1 = rodrigues(LEFT_ROT)
        # What VO would give without the conjugation: N = g0 X g0^-1 E X^-1, X = [R1 | 0].
        stamps, E = poses(f['vo_raw.tum'])
        X = np.eye(4)
        X[:3, :3] = cls.R1
        g0 = E[0]
        N = [g0 @ X @ np.linalg.inv(g0) @ e @ np.linalg.inv(X) for e in E]
        write_tum(f['vo_noconj.tum'], stamps, N)
        cls.distance = evaluation.path_length(f['gt_rect.tum'])
        ape = evaluation.evo_ape
        cls.ate = {k: ape(f[g], f[e], align=True)['rmse'] for k, g, e in (
            ('rect', 'gt_rect.tum', 'vo_rect.tum'), ('raw', 'gt_raw.tum', 'vo_raw.tum'),
            ('noconj', 'gt_raw.tum', 'vo_noconj.tum'),
            ('slam_rect', 'slg_rect.tum', 'sl_rect.tum'), ('slam_raw', 'slg_raw.tum', 'sl_raw.tum'))}
        cls.rot = {k: ape(f[g], f[e], align=True, extra=['-r', 'angle_deg'])['rmse']
                   for k, g, e in (('rect', 'gt_rect.tum', 'vo_rect.tum'),
                                   ('raw', 'gt_raw.tum', 'vo_raw.tum'),
                                   ('noconj', 'gt_raw.tum', 'vo_noconj.tum'))}
        cls.end = {k: evaluation.per_frame_errors(f[g], f[e])['position'][-1] for k, g, e in (
            ('rect', 'gt_rect.tum', 'vo_rect.tum'), ('raw', 'gt_raw.tum', 'vo_raw.tum'),
            ('noconj', 'gt_raw.tum', 'vo_noconj.tum'))}
        cls.r1_deg = math.degrees(np.linalg.norm(np.radians(LEFT_ROT)))
        print('stereo_raw_bag: %s' % json.dumps(cls.rawbag_summary))
        print('vo_offline rectified: %s\nvo_offline raw: %s' % tuple(
            json.dumps(s) for s in cls.vo_summary))
        print('distance %.2f m; VO ATE (evo_ape -a) rectified %.4f m, raw %.4f m (%.2fx, %.2f %%), '
              'raw without the conjugation %.4f m' % (
                  cls.distance, cls.ate['rect'], cls.ate['raw'], cls.ate['raw'] / cls.ate['rect'],
                  100 * cls.ate['raw'] / cls.distance, cls.ate['noconj']))
        print('VO rotation rmse (aligned) rectified %.3f deg, raw %.3f deg, without the '
              'conjugation %.3f deg (|R1| = %.2f deg)' % (cls.rot['rect'], cls.rot['raw'],
                                                          cls.rot['noconj'], cls.r1_deg))
        print('VO unaligned end point error rectified %.3f m, raw %.3f m, without the '
              'conjugation %.3f m' % (cls.end['rect'], cls.end['raw'], cls.end['noconj']))
        print('slam_offline ATE rectified %.4f m, raw %.4f m (%.2fx)' % (
            cls.ate['slam_rect'], cls.ate['slam_raw'], cls.ate['slam_raw'] / cls.ate['slam_rect']))
        for k in ('rect', 'raw', 'raw_vs_rect'):
            g = cls.grid[k]
            print('slam_grid_check %s: %s (an all-free grid: share %.4f)' % (
                k, json.dumps(g), g['ref_free'] / g['compared']))
        for r in cls.mcl_runs:
            e = cls.mcl_err[r]
            print('mcl_offline %s bag in the %s map: %s; settled (< 0.20 m / 6 deg) from frame %s; '
                  'position error median %.3f m, max %.3f m; heading max %.2f deg; rotation '
                  'median %.2f deg' % (r[1], r[0], json.dumps(cls.mcl_summary[r]),
                                       settled_at(e, 0.20, 6.0), np.median(e['position']),
                                       np.max(e['position']), np.max(e['heading_deg']),
                                       np.median(e['rotation_deg'])))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_raw_bag_is_a_raw_camera(self):
        s = self.rawbag_summary
        # ~24 m at 0.5 m/s and 3 Hz plus the turns: about 211 frames (sanity, not pacing).
        self.assertGreater(self.recorded, 140)
        self.assertLess(self.recorded, 300)
        self.assertEqual(s['pairs'], self.recorded)
        self.assertEqual(s['tf_changed'], 2)
        self.assertLess(s['max_model_error_px'], 1e-3)
        # The raw bag's camera frame (tf) is the rectified one turned by R1: T_rect^-1 T_raw = X.
        _, g_rect = poses(self.f['gt_rect.tum'])
        _, g_raw = poses(self.f['gt_raw.tum'])
        self.assertEqual(len(g_rect), len(g_raw))
        for a, b in zip(g_rect[::20], g_raw[::20]):
            rel = np.linalg.inv(a) @ b
            self.assertLess(np.abs(rel[:3, :3] - self.R1).max(), 1e-6)
            self.assertLess(np.abs(rel[:3, 3]).max(), 1e-6)

    def test_vo_runs_on_every_frame(self):
        for s in self.vo_summary:
            self.assertEqual(s['frames'], self.recorded)
            self.assertLessEqual(s['failed'], 2)

    def test_vo_raw_ate_close_to_rectified_and_below_2_percent(self):
        self.assertGreater(self.distance, 20.0)
        self.assertLessEqual(self.ate['raw'], 1.5 * self.ate['rect'])
        self.assertLessEqual(self.ate['raw'], 0.02 * self.distance)

    def test_vo_trajectory_is_the_raw_left_optical_frame(self):
        self.assertLess(self.rot['raw'], self.rot['rect'] + 0.5 * self.r1_deg)
        self.assertGreater(self.rot['noconj'], self.rot['raw'] + 0.5 * self.r1_deg)
        self.assertGreater(self.end['noconj'], 2 * self.end['raw'])

    def test_slam_raw_ate_close_to_rectified(self):
        for s in self.slam_summary:
            self.assertEqual(s['frames'], self.recorded)
        self.assertLessEqual(self.ate['slam_raw'], 2.0 * self.ate['slam_rect'])
        self.assertLessEqual(self.ate['slam_raw'], 0.02 * self.distance)


    def test_slam_raw_grid_matches_the_world_like_the_rectified(self):
        rect, raw = self.grid['rect'], self.grid['raw']
        for g in (rect, raw):
            self.assertTrue(g['octomap'])
            self.assertGreater(g['compared'], 3000)
        # Measured: share 0.9921 rectified / 0.9918 raw; an all-free grid scores ~0.94 here
        # (ref_free / compared), so 0.97 is well above what a grid without walls gets.
        self.assertGreaterEqual(raw['share'], rect['share'] - 0.02)
        self.assertGreaterEqual(raw['share'], 0.97)
        # The walls (occupied cells, 6 % of the compared ones): 0.946 rectified / 0.965 raw.
        self.assertGreaterEqual(raw['occupied_share'], rect['occupied_share'] - 0.05)
        self.assertGreaterEqual(raw['occupied_share'], 0.85)

    def test_slam_raw_grid_is_not_turned_by_r1(self):
        # The raw grid against the rectified one: 0.9952 of the cells, 0.939 of its walls.
        # With the dense points left in the rectified frame (DenseMapper::setRectification
        # not called; measured once with a patched slam_offline): 0.9882 and 0.8125.
        g = self.grid['raw_vs_rect']
        self.assertGreater(g['compared'], 3000)
        self.assertGreaterEqual(g['share'], 0.99)
        self.assertGreaterEqual(g['occupied_share'], 0.88)

    def test_mcl_global_start_on_the_raw_camera(self):
        for m in ('rect', 'raw'):
            ref = self.mcl_err[(m, 'rect')]
            for b in ('rect', 'raw'):
                e = self.mcl_err[(m, b)]
                self.assertGreaterEqual(len(e['position']), 200, (m, b))
                k = settled_at(e, 0.20, 6.0)
                self.assertIsNotNone(k, (m, b))
                self.assertLessEqual(k, 35, (m, b))
            # The raw bag localizes as well as the rectified one in the same map (measured:
            # median 0.089 / 0.090 m in the rectified map, 0.097 / 0.096 m in the raw one).
            e = self.mcl_err[(m, 'raw')]
            self.assertLessEqual(np.median(e['position']), np.median(ref['position']) + 0.03, m)
            self.assertLessEqual(np.max(e['position']), np.max(ref['position']) + 0.05, m)
            # ... and its pose is the raw left optical frame. Measured: heading max 0.37 / 0.63
            # deg, rotation median 0.78 / 0.62 deg (rectified / raw map); the same output turned
            # by R1 (T R1^T, the rectified frame) gives 1.85 / 2.13 deg and 1.72 / 1.74 deg.
            self.assertLess(np.max(e['heading_deg']),
                            np.max(ref['heading_deg']) + 0.5 * self.r1_deg, m)
            self.assertLess(np.median(e['rotation_deg']),
                            np.median(ref['rotation_deg']) + 0.25 * self.r1_deg, m)


if __name__ == '__main__':
    unittest.main()
