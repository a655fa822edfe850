#!/usr/bin/python3
"""`stereo_match LEFT RIGHT [--calib stereo.yaml] [--json out.json]` (issue #3, item 3) on the
Middlebury "aloe" pair from Debian's opencv-doc, resized to 320x240 at test time:
the one-line JSON summary, the per-match JSON file without and with a calibration (rectified
fx/fy/cx/cy/baseline file and raw K/D/R/T file), and errors that name the bad input."""
import json
import os
import shutil
import subprocess
import tempfile
import sys
import unittest

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', 'src'))
from sigma_robot.testing import exe  # noqa: E402

DATA = '/usr/share/doc/opencv-doc/examples/data'




def run(args):
    return subprocess.run([exe('stereo_match')] + args, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True)


class TestStereoMatch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='stereo_match_')
        cls.left = os.path.join(cls.tmp, 'left.png')
        cls.right = os.path.join(cls.tmp, 'right.png')
        for src, dst in (('aloeL.jpg', cls.left), ('aloeR.jpg', cls.right)):
            img = cv2.imread(os.path.join(DATA, src), cv2.IMREAD_GRAYSCALE)
            assert img is not None, 'opencv-doc sample %s missing' % src
            cv2.imwrite(dst, cv2.resize(img, (320, 240), interpolation=cv2.INTER_AREA))
        cls.fx, cls.baseline = 300.0, 0.16
        cls.rect_calib = os.path.join(cls.tmp, 'rectified.yaml')
        fs = cv2.FileStorage(cls.rect_calib, cv2.FILE_STORAGE_WRITE)
        for k, v in (('image_width', 320), ('image_height', 240), ('fx', cls.fx), ('fy', cls.fx),
                     ('cx', 159.5), ('cy', 119.5), ('baseline', cls.baseline)):
            fs.write(k, v)
        fs.release()
        cls.raw_calib = os.path.join(cls.tmp, 'raw.yaml')
        K = np.array([[cls.fx, 0, 159.5], [0, cls.fx, 119.5], [0, 0, 1]])
        fs = cv2.FileStorage(cls.raw_calib, cv2.FILE_STORAGE_WRITE)
        fs.write('image_width', 320)
        fs.write('image_height', 240)
        for k, v in (('K1', K), ('D1', np.zeros((1, 5))), ('K2', K), ('D2', np.zeros((1, 5))),
                     ('R', np.eye(3)), ('T', np.array([[-cls.baseline], [0.0], [0.0]]))):
            fs.write(k, v)
        fs.release()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def match(self, *extra):
        out = os.path.join(self.tmp, 'out.json')
        r = run([self.left, self.right, '--json', out] + list(extra))
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [l for l in r.stdout.splitlines() if l.strip()]
        self.assertEqual(len(lines), 1, r.stdout)
        summary = json.loads(lines[0])
        with open(out) as f:
            detail = json.load(f)
        return summary, detail

    def test_uncalibrated_pixels_and_disparities(self):
        s, d = self.match()
        self.assertEqual(sorted(s), ['left_keypoints', 'matches', 'ms', 'right_keypoints'])
        self.assertGreater(s['left_keypoints'], 300)
        self.assertGreater(s['matches'], 80)
        self.assertEqual(len(d['features']), s['matches'])
        for f in d['features']:
            self.assertNotIn('z', f)
            self.assertAlmostEqual(f['disparity'], f['ul'] - f['ur'], places=2)
            self.assertLessEqual(abs(f['vl'] - f['vr']), 1.5)
            self.assertGreater(f['disparity'], 0)

    def test_rectified_calibration_triangulates(self):
        s, d = self.match('--calib', self.rect_calib)
        self.assertGreater(s['matches'], 80)
        for f in d['features']:
            self.assertAlmostEqual(f['z'], self.fx * self.baseline / f['disparity'], places=3)
            self.assertAlmostEqual(f['x'], (f['ul'] - 159.5) * f['z'] / self.fx, places=3)

    def test_raw_calibration_uses_epipolar_lines(self):
        s_raw, d_raw = self.match('--calib', self.raw_calib)
        s_rect, _ = self.match('--calib', self.rect_calib)
        # Identity rotation, no distortion: the same pairs up to the subpixel refinement.
        self.assertGreater(s_raw['matches'], 0.8 * s_rect['matches'])
        for f in d_raw['features']:
            self.assertLessEqual(abs(f['vl'] - f['vr']), 2.0)
            self.assertGreater(f['z'], 0)

    def test_bad_input_is_named(self):
        missing = os.path.join(self.tmp, 'missing.png')
        r = run([missing, self.right])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(missing, r.stderr)
        small = os.path.join(self.tmp, 'small.yaml')
        fs = cv2.FileStorage(small, cv2.FILE_STORAGE_WRITE)
        for k, v in (('image_width', 640), ('image_height', 480), ('fx', 300.0), ('fy', 300.0),
                     ('cx', 319.5), ('cy', 239.5), ('baseline', 0.1)):
            fs.write(k, v)
        fs.release()
        r = run([self.left, self.right, '--calib', small])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(small, r.stderr)
        r = run([self.left])
        self.assertEqual(r.returncode, 2)


if __name__ == '__main__':
    unittest.main()
