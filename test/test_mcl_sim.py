#!/usr/bin/python3
"""sigma-MCL acceptance on simulator runs in the `office` world (issue #5).

Builds a truth landmark map of office room A from a sim_record mapping bag
(mcl_build_truth_map: SIFT stereo features placed with the true camera poses, repeated
observations fused), then runs mcl_offline on separate runs and computes the errors of the
mean-pose TUM trajectory against the simulator's ground truth (per frame, no alignment):
  - global (uninformed) start: < 0.20 m and < 6 deg heading within 35 frames and staying there
    (also the aim: 0.10 m / 2 deg within 15 frames);
  - --kidnap-at: re-localized (< 0.20 m / 6 deg and staying) within 30 frames;
  - hand-held 3-D run (mcl_render_3d: height 0.65-1.35 m, pitch +-15 deg, roll +-8 deg):
    tracked in 3-D (full rotation angle, 3-D position);
  - bad input: missing / corrupt map directory, map without descriptors -> clear errors.
Runtime: about 2 minutes on 2 cores (SIFT on ~500 frames)."""
import os
import shutil
import struct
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


class TestMclSim(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='mcl_sim_')
        t = cls.tmp
        for name, path, seed in (('map', 'office_a_map.csv', 1), ('loc', 'office_a_loc.csv', 2)):
            sim_record(os.path.join(t, name + '.bag'), os.path.join(DATA, path), seed, rate=5)
        cls.map_dir = os.path.join(t, 'office_a')
        r = run([exe('mcl_build_truth_map'), '--bag', os.path.join(t, 'map.bag'),
                 '--out', cls.map_dir, '--every', '2'])
        cls.map_info = last_json(r.stdout)
        print('truth map:', cls.map_info)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def mcl(self, bag, tag, extra):
        out, gt = (os.path.join(self.tmp, tag + s) for s in ('.tum', '.gt.tum'))
        r = run([exe('mcl_offline'), '--bag', bag, '--map', self.map_dir, '--out-traj', out,
                 '--gt-out', gt, '--seed', '1'] + extra)
        summary = last_json(r.stdout)
        err = evaluation.per_frame_errors(gt, out)
        print(tag, summary)
        print(tag, 'position error [m] per 5 frames:', np.round(err['position'][::5], 3).tolist())
        print(tag, 'heading error [deg] per 5 frames:', np.round(err['heading_deg'][::5], 2).tolist())
        print(tag, 'rotation error [deg] per 5 frames:', np.round(err['rotation_deg'][::5], 2).tolist())
        return summary, err

    def test_global_localization(self):
        self.assertGreater(self.map_info['landmarks'], 5000)
        s, err = self.mcl(os.path.join(self.tmp, 'loc.bag'), 'global', ['--max-frames', '60'])
        self.assertEqual(s['frames'], 60)
        self.assertEqual(len(err['position']), 60)  # one line per frame, all initialized
        k = settled_at(err, 0.20, 6.0)
        print('global: < 0.20 m / 6 deg from frame', k, '; < 0.10 m / 2 deg from frame',
              settled_at(err, 0.10, 2.0))
        self.assertIsNotNone(k)
        self.assertLessEqual(k, 35)
        k_aim = settled_at(err, 0.10, 2.0)
        self.assertIsNotNone(k_aim)
        self.assertLessEqual(k_aim, 15)
        self.assertIn('ms_per_update_p95', s)

    def test_kidnapped_robot(self):
        s, err = self.mcl(os.path.join(self.tmp, 'loc.bag'), 'kidnap',
                          ['--max-frames', '180', '--kidnap-at', '30', '--kidnap-skip', '100'])
        self.assertEqual(s['kidnap_frame'], 30)
        self.assertGreaterEqual(s['frames'], 75)
        before = {k: v[:30] for k, v in err.items()}
        self.assertLessEqual(settled_at(before, 0.20, 6.0), 15)
        # The kidnap is real: the estimate right after it is far off ...
        self.assertGreater(err['position'][30], 0.5)
        # ... and it re-localizes within 30 frames and stays localized.
        k = settled_at(err, 0.20, 6.0, start=30)
        print('kidnap at frame 30: re-localized (< 0.20 m / 6 deg) at frame', k)
        self.assertIsNotNone(k)
        self.assertLessEqual(k - 30, 30)

    def test_hand_held_3d(self):
        bag = os.path.join(self.tmp, 'run3d.bag')
        r = run([exe('mcl_render_3d'), '--world', 'office', '--out', bag, '--frames', '90',
                 '--seed', '3'])
        info = last_json(r.stdout)
        self.assertGreater(info['camera_z_max'] - info['camera_z_min'], 0.4)
        self.assertGreaterEqual(info['max_pitch_deg'], 10)
        s, err = self.mcl(bag, '3d', [])
        self.assertEqual(len(err['position']), 90)
        k = settled_at(err, 0.20, 6.0, angle='rotation_deg')
        print('3-D: < 0.20 m / 6 deg (full rotation) from frame', k,
              '; < 0.10 m / 2 deg from', settled_at(err, 0.10, 2.0, angle='rotation_deg'))
        self.assertIsNotNone(k)
        self.assertLessEqual(k, 35)
        # The estimate follows the height: its z range matches the truth's.
        _, p_est, _ = evaluation.read_tum(os.path.join(self.tmp, '3d.tum'))
        _, p_gt, _ = evaluation.read_tum(os.path.join(self.tmp, '3d.gt.tum'))
        self.assertAlmostEqual(np.ptp(p_est[:, 2]), np.ptp(p_gt[:, 2]), delta=0.1)

    def test_bad_map_input(self):
        loc = os.path.join(self.tmp, 'loc.bag')
        out = os.path.join(self.tmp, 'bad.tum')
        missing = os.path.join(self.tmp, 'no_such_map')
        r = run([exe('mcl_offline'), '--bag', loc, '--map', missing, '--out-traj', out], False)
        self.assertEqual(r.returncode, 1)
        self.assertIn("'%s' does not exist" % missing, r.stderr)
        corrupt = os.path.join(self.tmp, 'corrupt_map')
        os.makedirs(corrupt)
        with open(os.path.join(corrupt, 'landmarks.bin'), 'wb') as f:
            f.write(b'garbage, not a landmark map')
        r = run([exe('mcl_offline'), '--bag', loc, '--map', corrupt, '--out-traj', out], False)
        self.assertEqual(r.returncode, 1)
        self.assertIn('bad magic', r.stderr)
        self.assertIn(os.path.join(corrupt, 'landmarks.bin'), r.stderr)
        # A map whose landmarks have no descriptors (all-zero keys).
        nodesc = os.path.join(self.tmp, 'nodesc_map')
        os.makedirs(nodesc)
        rec = struct.pack('<3d9d2f128sId', 1, 2, 1, 0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01,
                          2.0, 0.0, bytes(128), 1, 0.0)
        with open(os.path.join(nodesc, 'landmarks.bin'), 'wb') as f:
            f.write(b'SGLM' + struct.pack('<IQ', 1, 3) + rec * 3)
        r = run([exe('mcl_offline'), '--bag', loc, '--map', nodesc, '--out-traj', out], False)
        self.assertEqual(r.returncode, 1)
        self.assertIn('no SIFT descriptors', r.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == '__main__':
    unittest.main()
