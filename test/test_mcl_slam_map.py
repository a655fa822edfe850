#!/usr/bin/python3
"""sigma-MCL in a map made by sigma-SLAM (issue #5: "the robot uses it on missions in a map made
earlier by sigma-SLAM").

Records the office room A mapping loop (test/data/mcl/office_a_map.csv, seed 1) with
sim_record, builds a map with slam_offline (SIFT front end + VO + sigma-SLAM, few particles for
speed, --out-map), then runs mcl_offline with a global (uninformed) start over that map on a
different run (office_a_loc.csv, seed 2), and computes the per-frame errors of the mean-pose TUM
trajectory against the simulator's ground truth, without any alignment: slam_offline anchors
its map frame at the first ground-truth camera pose of a simulator bag (docs/map_format.md), so
a consistent SLAM map is in the world frame, the frame of mcl_offline's --gt-out.
Asserts the issue's acceptance for a global start (< 0.20 m / 6 deg heading within 35 frames
and staying there) on the SLAM map, and that after that the error stays within the map's own
error (the SLAM trajectory's max error + 5 cm) and the heading within 2 deg.
slam_offline runs planar (its default, as the nodelet's): without it the map drifted 0.12 m in
z over the loop and the start in it failed on small scene changes (issue #10).
Measured (seed 1, 20 SLAM particles, wheel odometry fused): SLAM median / max error 0.098 /
0.131 m; MCL settled from frame 0, median 0.093 m, max 0.132 m, heading < 1.4 deg, 512 frames.
Runtime: about 1.5 minutes on 2 cores."""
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
from sigma_robot.testing import exe, last_json, run, sim_record  # noqa: E402

DATA = os.path.join(HERE, 'data', 'mcl')


class TestMclSlamMap(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='mcl_slam_map_')
        t = cls.tmp
        for name, path, seed in (('map', 'office_a_map.csv', 1), ('loc', 'office_a_loc.csv', 2)):
            sim_record(os.path.join(t, name + '.bag'), os.path.join(DATA, path), seed, rate=5)
        cls.map_dir = os.path.join(t, 'maps', 'office_a')
        cls.slam_tum = os.path.join(t, 'slam.tum')
        cls.slam_gt = os.path.join(t, 'slam.gt.tum')
        r = run([exe('slam_offline'), '--bag', os.path.join(t, 'map.bag'), '--particles', '20',
                 '--seed', '1', '--out-traj', cls.slam_tum, '--gt-out', cls.slam_gt,
                 '--out-map', cls.map_dir])
        cls.slam = last_json(r.stdout)
        print('slam_offline:', cls.slam)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_global_localization_in_the_slam_map(self):
        # The map is sigma-SLAM's: its trajectory is close to the truth in the world frame
        # (per frame, no alignment: the map frame is anchored at the first true pose).
        self.assertTrue(os.path.exists(os.path.join(self.map_dir, 'landmarks.bin')))
        self.assertGreater(self.slam['landmarks'], 1000)
        slam_err = evaluation.per_frame_errors(self.slam_gt, self.slam_tum)
        slam_max = float(np.max(slam_err['position']))
        print('slam trajectory: position error median %.3f m, max %.3f m; max heading error '
              '%.2f deg' % (np.median(slam_err['position']), slam_max,
                            np.max(slam_err['heading_deg'])))
        self.assertLess(slam_max, 0.30)
        out, gt = (os.path.join(self.tmp, 'mcl' + s) for s in ('.tum', '.gt.tum'))
        r = run([exe('mcl_offline'), '--bag', os.path.join(self.tmp, 'loc.bag'), '--map',
                 self.map_dir, '--out-traj', out, '--gt-out', gt, '--init', 'global',
                 '--seed', '1'])
        s = last_json(r.stdout)
        err = evaluation.per_frame_errors(gt, out)
        print('mcl_offline:', s)
        print('position error [m] per 5 frames:', np.round(err['position'][::5], 3).tolist())
        print('heading error [deg] per 5 frames:', np.round(err['heading_deg'][::5], 2).tolist())
        self.assertGreaterEqual(len(err['position']), 60)
        k = settled_at(err, 0.20, 6.0)
        print('global start in the SLAM map: < 0.20 m / 6 deg from frame', k,
              '; < 0.10 m / 2 deg from', settled_at(err, 0.10, 2.0))
        self.assertIsNotNone(k)
        self.assertLessEqual(k, 35)
        # Localized as well as the map allows: the map's landmarks carry the SLAM trajectory's
        # error (measured: SLAM max 0.19 m; MCL median 0.10 m, max 0.16 m, heading < 0.5 deg).
        print('mcl: position error median %.3f m, max %.3f m; heading max %.2f deg'
              % (np.median(err['position']), np.max(err['position']), np.max(err['heading_deg'])))
        self.assertLess(float(np.median(err['position'])), 0.15)
        self.assertLess(float(np.max(err['position'][k:])), slam_max + 0.05)
        self.assertLess(float(np.max(err['heading_deg'][k:])), 2.0)


if __name__ == '__main__':
    unittest.main()
