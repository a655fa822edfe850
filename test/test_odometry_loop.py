#!/usr/bin/python3
"""Visual odometry acceptance on a simulator loop (issue #3).

Records the 57 m office loop (worlds/paths/office_loop50.csv) with sim_record at 320x240,
3 Hz, 0.5 m/s, 30 deg/s turns (570 stereo frames), runs vo_offline over the bag and
measures the trajectory with evo (`evo_ape tum gt.tum vo.tum -a`, translation and rotation):
  - translation drift: aligned ATE rmse <= 2 % of the distance travelled;
  - rotation drift: aligned rotation-error rmse <= 0.05 deg per metre travelled;
  - unaligned end-point position error (trajectory anchored at the first ground-truth pose)
    <= 2 % of the distance;
  - at most 1 % of the frames without a motion estimate (failure statuses).
Also: vo_offline names the bag when it cannot be read.
Runtime: about 1 minute on 2 idle cores (2-3 minutes when the machine is busy)."""
import json
import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
from sigma_robot import evaluation  # noqa: E402
from sigma_robot.testing import exe, last_json, run, sim_record  # noqa: E402

ROOT = os.path.join(HERE, '..')


class TestOdometryLoop(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='odometry_loop_')
        t = cls.tmp
        cls.bag = os.path.join(t, 'loop.bag')
        sim_record(cls.bag, os.path.join(ROOT, 'worlds', 'paths', 'office_loop50.csv'), seed=4,
                   rate=3, speed=0.5, turn_rate=30)
        cls.vo = os.path.join(t, 'vo.tum')
        cls.gt = os.path.join(t, 'gt.tum')
        r = run([exe('vo_offline'), '--bag', cls.bag, '--out', cls.vo, '--gt-out', cls.gt])
        cls.summary = last_json(r.stdout)
        cls.distance = evaluation.path_length(cls.gt)
        cls.ape_t = evaluation.evo_ape(cls.gt, cls.vo, align=True)
        cls.ape_r = evaluation.evo_ape(cls.gt, cls.vo, align=True, extra=['-r', 'angle_deg'])
        cls.err = evaluation.per_frame_errors(cls.gt, cls.vo)
        print('vo_offline: %s' % json.dumps(cls.summary))
        print('distance %.2f m; evo_ape -a: translation rmse %.3f m (%.2f %%), rotation rmse '
              '%.3f deg (%.4f deg/m); unaligned end point %.3f m (%.2f %%), %.2f deg (%.4f deg/m)'
              % (cls.distance, cls.ape_t['rmse'], 100 * cls.ape_t['rmse'] / cls.distance,
                 cls.ape_r['rmse'], cls.ape_r['rmse'] / cls.distance, cls.err['position'][-1],
                 100 * cls.err['position'][-1] / cls.distance, cls.err['rotation_deg'][-1],
                 cls.err['rotation_deg'][-1] / cls.distance))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_loop_is_long_enough(self):
        self.assertGreaterEqual(self.distance, 50.0)

    def test_translation_drift_within_2_percent(self):
        self.assertLessEqual(self.ape_t['rmse'], 0.02 * self.distance)

    def test_rotation_drift_within_005_deg_per_m(self):
        self.assertLessEqual(self.ape_r['rmse'], 0.05 * self.distance)

    def test_unaligned_end_point_within_2_percent(self):
        self.assertEqual(len(self.err['position']), self.summary['ok'] + 1)
        self.assertLessEqual(self.err['position'][-1], 0.02 * self.distance)

    def test_few_failures(self):
        frames = self.summary['frames']
        self.assertGreater(frames, 500)
        self.assertLessEqual(self.summary['failed'], 0.01 * frames)

    def test_unreadable_bag_is_named(self):
        bad = os.path.join(self.tmp, 'not_a_bag.bag')
        with open(bad, 'w') as f:
            f.write('garbage')
        r = run([exe('vo_offline'), '--bag', bad, '--out', os.path.join(self.tmp, 'x.tum')],
                check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(bad, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, 'x.tum')))


if __name__ == '__main__':
    unittest.main()
