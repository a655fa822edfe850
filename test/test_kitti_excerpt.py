#!/usr/bin/python3
"""A real car camera at its own scale (issue 10 item 5): the KITTI odometry excerpt (51 grey
pairs, 1226 x 370, 10 Hz, 1.0-1.4 m between frames, baseline 0.537 m; SOURCES.md with the data)
read directly as a KITTI-layout folder (calib.txt, poses.txt) by vo_offline and slam_offline,
with the platform parameter file params/kitti.yaml (--params, as the launch files load it).

Asserts:
  - every frame tracked: vo_offline estimates all 50 motions (none 'diverged' by a fixed 1 m
    limit: the limits follow from max_speed / frame_rate);
  - the keypoint budget scales with the image area (600 at 320 x 240 -> 3,544 here);
  - VO end drift <= 1 % of the 59.9 m driven, and its unaligned per-frame position error small;
  - sigma-SLAM (50 particles) tracks every frame too and is no worse than VO: end drift and
    unaligned mean position error within VO's + 0.2 % of the distance / + 5 cm;
  - ms per frame reported (the bench: bench/kitti_bench.sh prints the same JSON).
Numbers: docs/robustness.md (KITTI). The data is not in the repository (CC BY-NC-SA): it is
taken from $SIGMA_KITTI_DATA or ../shared/data/kitti_excerpt_1 beside the checkout; without
it the test is skipped with that message. Runtime: about 60 s on 2 cores."""
import json
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.realpath(os.path.join(HERE, '..'))
sys.path.insert(0, os.path.join(ROOT, 'src'))
from sigma_robot import evaluation  # noqa: E402
from sigma_robot.testing import exe, last_json, run_parallel  # noqa: E402

PARAMS = os.path.join(ROOT, 'params', 'kitti.yaml')


def kitti_folder():
    cands = [os.environ.get('SIGMA_KITTI_DATA', '')] + [
        os.path.join(ROOT, *up, 'shared', 'data', 'kitti_excerpt_1') for up in (['..'], ['..', '..'])]
    for c in cands:
        if c and os.path.isfile(os.path.join(c, 'calib.txt')):
            return os.path.realpath(c)
    return None


def run_both(cmds):
    return [last_json(out) for out in run_parallel(cmds)]


class TestKittiExcerpt(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = kitti_folder()
        if cls.folder is None:
            raise unittest.SkipTest('KITTI excerpt not found: set SIGMA_KITTI_DATA to the '
                                    'kitti_excerpt_1 folder (calib.txt, image_0/, image_1/)')
        cls.tmp = t = tempfile.mkdtemp(prefix='kitti_excerpt_')
        cls.f = {k: os.path.join(t, k) for k in ('vo.tum', 'gt.tum', 'slam.tum', 'slam_gt.tum')}
        cls.vo, cls.slam = run_both([
            [exe('vo_offline'), '--folder', cls.folder, '--params', PARAMS,
             '--out', cls.f['vo.tum'], '--gt-out', cls.f['gt.tum']],
            [exe('slam_offline'), '--folder', cls.folder, '--params', PARAMS,
             '--particles', '50', '--seed', '1', '--out-traj', cls.f['slam.tum'],
             '--gt-out', cls.f['slam_gt.tum']]])
        cls.err_vo = evaluation.per_frame_errors(cls.f['gt.tum'], cls.f['vo.tum'])
        cls.err_slam = evaluation.per_frame_errors(cls.f['slam_gt.tum'], cls.f['slam.tum'])
        cls.distance = evaluation.path_length(cls.f['gt.tum'])
        print('\nKITTI excerpt: VO %s\nSLAM %s\nVO mean/max position error %.3f / %.3f m, '
              'SLAM %.3f / %.3f m, distance %.1f m' % (
                  json.dumps(cls.vo), json.dumps(cls.slam), cls.err_vo['position'].mean(),
                  cls.err_vo['position'].max(), cls.err_slam['position'].mean(),
                  cls.err_slam['position'].max(), cls.distance))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_every_frame_tracked_at_real_scale(self):
        self.assertEqual(self.vo['frames'], 51)
        self.assertEqual(self.vo['ok'], 50, self.vo['statuses'])
        self.assertEqual(self.vo['failed'], 0)
        self.assertEqual((self.vo['width'], self.vo['height']), (1226, 370))
        self.assertEqual(self.vo['keypoint_budget'], 3544)
        self.assertEqual(len(self.err_vo['position']), 51)

    def test_vo_end_drift_below_one_percent(self):
        self.assertGreater(self.distance, 59.0)
        self.assertAlmostEqual(self.vo['distance_m'], self.distance, delta=0.05)
        self.assertLessEqual(self.vo['end_drift_percent'], 1.0)
        self.assertLess(self.err_vo['position'].mean(), 0.01 * self.distance)

    def test_slam_no_worse_than_vo(self):
        self.assertEqual(self.slam['frames'], 51)
        self.assertEqual(self.slam['vo_failed'], 0)
        self.assertEqual(len(self.err_slam['position']), 51)
        self.assertLessEqual(self.slam['end_drift_percent'], self.vo['end_drift_percent'] + 0.2)
        self.assertLessEqual(self.err_slam['position'].mean(),
                             self.err_vo['position'].mean() + 0.05)

    def test_ms_per_frame_reported(self):
        self.assertGreater(self.vo['features_ms'], 0)
        self.assertGreater(self.slam['ms_per_frame_mean'], 0)


if __name__ == '__main__':
    unittest.main()
