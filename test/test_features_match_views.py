#!/usr/bin/python3
"""`match_views IMAGE1 IMAGE2 [--homography] [--truth H.xml] [--json out.json]` on the OpenCV
graf1 -> graf3 pair (Debian's opencv-doc) scored against its homography H1to3p: the JSON line,
the per-match file, and errors that name the bad input."""
import json
import os
import shutil
import sys
import tempfile
import unittest

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', 'src'))
from sigma_robot.testing import exe, run  # noqa: E402

DATA = '/usr/share/doc/opencv-doc/examples/data'
G1, G3, H13 = (os.path.join(DATA, f) for f in ('graf1.png', 'graf3.png', 'H1to3p.xml'))


def match_views(*args, check=True):
    return run([exe('match_views')] + list(args), check=check)


class TestMatchViews(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='match_views_')

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_homography_check_on_graf(self):
        out = os.path.join(self.tmp, 'graf.json')
        r = match_views(G1, G3, '--homography', '--truth', H13, '--json', out)
        lines = [l for l in r.stdout.splitlines() if l.strip()]
        self.assertEqual(len(lines), 1, r.stdout)
        s = json.loads(lines[0])
        print('match_views --homography:', s)
        self.assertGreaterEqual(s['keypoints1'], 1500)
        self.assertGreaterEqual(s['matches'], 250)
        self.assertGreaterEqual(s['within_3px'], 0.90)
        self.assertLess(s['median_error_px'], 1.0)
        # The printed homography is close to H1to3p in the middle of the wall.
        H = np.array(s['homography']).reshape(3, 3)
        fs = cv2.FileStorage(H13, cv2.FILE_STORAGE_READ)
        T = fs.getFirstTopLevelNode().mat()
        fs.release()
        x = np.array([400.0, 300.0, 1.0])
        a, b = H @ x, T @ x
        self.assertLess(np.linalg.norm(a[:2] / a[2] - b[:2] / b[2]), 1.0)
        with open(out) as f:
            d = json.load(f)
        self.assertEqual(len(d['correspondences']), s['matches'])
        err = []
        for m in d['correspondences']:
            t = T @ np.array([m['x1'], m['y1'], 1.0])
            err.append(np.hypot(t[0] / t[2] - m['x2'], t[1] / t[2] - m['y2']))
            self.assertGreaterEqual(m['zncc'], 0.9)
        self.assertAlmostEqual(np.mean(np.array(err) <= 3.0), s['within_3px'], places=3)

    def test_without_the_check_the_off_plane_matches_stay(self):
        s = json.loads(match_views(G1, G3, '--truth', H13).stdout)
        print('match_views (no model):', s)
        self.assertNotIn('homography', s)
        self.assertGreater(s['matches'], 300)
        # Correct matches below the ledge are off H1to3p's plane (docs/features.md).
        self.assertLess(s['within_3px'], 0.85)
        self.assertGreater(s['within_3px'], 0.65)

    def test_bad_input_is_named(self):
        missing = os.path.join(self.tmp, 'missing.png')
        r = match_views(missing, G3, check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn(missing, r.stderr)
        bad = os.path.join(self.tmp, 'bad.xml')
        with open(bad, 'w') as f:
            f.write('<?xml version="1.0"?>\n<opencv_storage><a>1 2</a></opencv_storage>\n')
        r = match_views(G1, G3, '--truth', bad, check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn(bad + ': first node is not a 3x3 matrix', r.stderr)
        r = match_views(G1, check=False)
        self.assertEqual(r.returncode, 2)
        r = match_views(G1, G3, '--bogus', check=False)
        self.assertIn('unknown option --bogus', r.stderr)


if __name__ == '__main__':
    unittest.main()
