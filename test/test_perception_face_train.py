#!/usr/bin/python3
"""`face_train` fits the skin model from a mask image or clicked points (YAML) and writes the
face detector's ~skin_model file; bad input names the file (and line)."""
import json
import os
import shutil
import sys
import tempfile
import unittest

import cv2
import numpy as np
import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', 'src'))
from sigma_robot.testing import exe, run  # noqa: E402


def face_train(*args, check=True):
    return run([exe('face_train')] + list(args), check=check)


class TestFaceTrain(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='face_train_')
        # 40 x 40 grey image, a 10 x 10 patch of two skin colours: (R, G, B) = (128, 76, 64)
        # (H 11.25 deg, S 0.5, V 0.502) and (160, 100, 80) (H 15 deg, S 0.5, V 0.627), half each.
        img = np.full((40, 40, 3), 90, np.uint8)
        img[10:20, 10:15] = (64, 76, 128)
        img[10:20, 15:20] = (80, 100, 160)
        mask = np.zeros((40, 40), np.uint8)
        mask[10:20, 10:20] = 255
        cls.img = os.path.join(cls.tmp, 'img.png')
        cls.mask = os.path.join(cls.tmp, 'mask.png')
        cv2.imwrite(cls.img, img)
        cv2.imwrite(cls.mask, mask)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_mask(self):
        out = os.path.join(self.tmp, 'skin.yaml')
        r = face_train('--image', self.img, '--mask', self.mask, '--out', out)
        j = json.loads(r.stdout)
        self.assertEqual(j['pixels'], 100)
        m = yaml.safe_load(open(out))
        self.assertAlmostEqual(m['h_mean'], 13.125, delta=0.01)  # circular mean of 11.25 / 15
        self.assertAlmostEqual(m['h_sigma'], 1.884, delta=0.01)  # sqrt(100 / 99) * 1.875
        self.assertAlmostEqual(m['s_mean'], 0.5, delta=1e-4)
        self.assertAlmostEqual(m['v_mean'], (128 + 160) / 2 / 255, delta=1e-4)

    def test_points_yaml(self):
        pts = os.path.join(self.tmp, 'points.yaml')
        with open(pts, 'w') as f:
            f.write('image: img.png\npoints:\n  - [11, 11]\n  - [12, 15]\n  - [16, 11]\n')
        out = os.path.join(self.tmp, 'skin_points.yaml')
        j = json.loads(face_train('--points', pts, '--out', out).stdout)
        self.assertEqual(j['pixels'], 3)
        self.assertAlmostEqual(j['h_mean'], (2 * 11.25 + 15) / 3, delta=0.01)

    def test_bad_input_names_the_file(self):
        pts = os.path.join(self.tmp, 'bad_points.yaml')
        with open(pts, 'w') as f:
            f.write('image: img.png\npoints:\n  - [11, 11]\n  - [99, 5]\n')
        r = face_train('--points', pts, check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn(pts + ':4: point outside the image', r.stderr)
        r = face_train('--image', self.img, '--mask', '/nonexistent/mask.png', check=False)
        self.assertIn('/nonexistent/mask.png: cannot read the mask image', r.stderr)
        small = os.path.join(self.tmp, 'small_mask.png')
        cv2.imwrite(small, np.zeros((5, 5), np.uint8))
        r = face_train('--image', self.img, '--mask', small, check=False)
        self.assertIn("size differs", r.stderr)


if __name__ == '__main__':
    unittest.main()
