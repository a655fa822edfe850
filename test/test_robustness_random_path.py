#!/usr/bin/python3
"""Robust where nobody tuned it (issue #10), the CI case of `make eval-robustness`: one short
seeded random path (random_path: A* between random goals with 0.6 m clearance, through doors,
turns in place near walls) in the sparse-texture world `office_sparse` (plain walls, few
posters, glass-like panels beside the doors, repetitive tiles), recorded with wheel odometry
that drifts (random walk + 1 % distance / 2 % rotation systematic errors), then vo_offline on
the same bag with and without the wheel-odometry bridge:
  - the path is long enough and crosses a door;
  - with the bridge every frame has a motion (no "none"), VO and the wheels are fused on the
    frames where both exist, VO failures are bridged by the wheels;
  - with the bridge the aligned ATE is <= 1 % of the distance and not worse than VO alone;
  - without the bridge every VO failure is a frame without motion (today's behaviour);
  - sigma-MCL (global start, 500 particles, bridge on) in a truth map of the same path driven
    once more (seed 100: other odometry noise; the map tour of `make eval-robustness` is a
    124 m coverage tour, too long for CI): within 0.2 m / 6 deg after <= 35 frames and never
    beyond that for more than 30 frames (the issue's target; the sparse world's look-alike
    floor tiles and unmapped views are where it used to get lost, docs/robustness.md).
Runtime: about 2.5 minutes on 2 idle cores."""
import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
from sigma_robot import robustness as rb  # noqa: E402

WORLD, SEED, LENGTH = 'office_sparse', 5, 12
MAP_SEED = 100


class TestRobustnessRandomPath(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='robustness_random_path_')
        path = os.path.join(cls.tmp, 'path.csv')
        cls.path = rb.make_path(WORLD, SEED, LENGTH, path)
        bag = os.path.join(cls.tmp, 'run.bag')
        rb.record(WORLD, path, bag, SEED)
        cls.bridge = rb.vo(bag, cls.tmp, 'wheel', wheel=True)
        cls.alone = rb.vo(bag, cls.tmp, 'alone', wheel=False)
        cls.slam = rb.slam(bag, cls.tmp, 'wheel', wheel=True)      # 100 particles, mixture
        print('path: %s\nVO + wheel bridge: %s\nVO alone: %s\nsigma-SLAM + bridge: %s' % (
            cls.path, cls.bridge, cls.alone, cls.slam))
        map_bag = os.path.join(cls.tmp, 'map.bag')
        rb.record(WORLD, path, map_bag, MAP_SEED)
        map_dir = rb.build_truth_map(map_bag, os.path.join(cls.tmp, 'map'))
        cls.mcl = rb.mcl(bag, map_dir, cls.tmp, 'mcl', wheel=True)
        print('sigma-MCL: %s' % cls.mcl)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_path_is_random_and_goes_through_a_door(self):
        self.assertGreaterEqual(self.path['length_m'], LENGTH)
        self.assertGreaterEqual(self.path['door_crossings'], 1)

    def test_bridge_never_loses_motion(self):
        src = self.bridge['sources']
        self.assertEqual(src.get('none', 0), 0, src)
        self.assertGreater(src.get('fused', 0), 0.5 * self.bridge['frames'], src)
        self.assertEqual(src.get('wheel', 0) >= self.bridge['vo_failed'], True, src)

    def test_bridge_drift_within_1_percent(self):
        self.assertLessEqual(self.bridge['drift_pct'], 1.0)
        self.assertLessEqual(self.bridge['ate'], self.alone['ate'] + 0.01)

    def test_slam_within_0_15_m(self):
        # the target; with amcl's odometry alphas instead of the platform file's the
        # proposal's random walk through the bridged frames gave 0.36-0.96 m on seed 1
        self.assertLessEqual(self.slam['ate'], 0.15, self.slam)

    def test_mcl_global_start_and_never_lost(self):
        self.assertIsNotNone(self.mcl['converged_frame'], self.mcl)
        self.assertLessEqual(self.mcl['converged_frame'], 35, self.mcl)
        self.assertLessEqual(self.mcl['lost_max'], 30, self.mcl)

    def test_without_wheels_failures_leave_gaps(self):
        src = self.alone['sources']
        self.assertEqual(src.get('wheel', 0) + src.get('fused', 0), 0, src)
        self.assertEqual(src.get('none', 0), self.alone['vo_failed'], src)


if __name__ == '__main__':
    unittest.main()
