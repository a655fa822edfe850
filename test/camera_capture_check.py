#!/usr/bin/python3
"""Test node of camera_capture.test.

1. The capture nodelet in /cam publishes test/data/camera/seq exactly once: 5 pairs, stamps
   equal to times.txt, identical on left/right image and camera_info, pixels equal to the
   files, camera_info equal to the calibration YAMLs.
2. Broken inputs (count mismatch, mismatched calibration, missing calibration file, missing
   folder) make stereo_capture_node log a FATAL naming the file and exit, publishing nothing.
"""
import os
import subprocess
import sys
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from cv_bridge import CvBridge
from sensor_msgs.msg import CameraInfo, Image

PKG = 'sigma_robot'
TOPICS = ['stereo/left/image_raw', 'stereo/right/image_raw',
          'stereo/left/camera_info', 'stereo/right/camera_info']


def _read_calibration(path):
    import yaml
    y = yaml.safe_load(open(path))
    return {'K': np.array(y['camera_matrix']['data'], float).reshape(3, 3),
            'D': np.array(y['distortion_coefficients']['data'], float),
            'R': np.array(y['rectification_matrix']['data'], float).reshape(3, 3),
            'P': np.array(y['projection_matrix']['data'], float).reshape(3, 4)}


class Recorder:
    def __init__(self, ns):
        self.lock = threading.Lock()
        self.msgs = {t: [] for t in TOPICS}
        self.subs = []
        for t in TOPICS:
            cls = Image if t.endswith('image_raw') else CameraInfo
            self.subs.append(rospy.Subscriber(ns + '/' + t, cls, self.cb, t, queue_size=100))

    def cb(self, msg, topic):
        with self.lock:
            self.msgs[topic].append(msg)

    def count(self):
        with self.lock:
            return min(len(v) for v in self.msgs.values())

    def close(self):
        for s in self.subs:
            s.unregister()


class TestCameraCapture(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('camera_capture_check')
        cls.data = rospy.get_param('~data')
        cls.ns = rospy.get_param('~ns')

    def test_folder_sequence(self):
        self.check_sequence(self.ns)

    def test_folder_sequence_as_fast_as_possible(self):
        self.check_sequence('/cam_fast')

    def check_sequence(self, ns):
        rec = Recorder(ns)
        deadline = time.time() + 30
        while rec.count() < 5 and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.05)
        time.sleep(1.0)  # nothing more may come: loop is false
        rec.close()
        seq = os.path.join(self.data, 'seq')
        times = [float(l) for l in open(os.path.join(seq, 'times.txt')) if l.strip()]
        bridge = CvBridge()
        counts = {t: len(v) for t, v in rec.msgs.items()}
        print(ns, 'counts per topic:', counts)
        for t in TOPICS:
            self.assertEqual(len(rec.msgs[t]), 5, '%s: %d messages' % (t, len(rec.msgs[t])))
        for k in range(5):
            stamps = [rec.msgs[t][k].header.stamp for t in TOPICS]
            self.assertTrue(all(s == stamps[0] for s in stamps), 'pair %d stamps %s' % (k, stamps))
            self.assertAlmostEqual(stamps[0].to_sec(), times[k], places=6)
            for side, topic in (('left', TOPICS[0]), ('right', TOPICS[1])):
                msg = rec.msgs[topic][k]
                self.assertEqual(msg.encoding, 'mono8')
                self.assertEqual(msg.header.frame_id, 'camera_%s_optical_frame' % side)
                got = bridge.imgmsg_to_cv2(msg, 'mono8')
                want = cv2.imread(os.path.join(seq, side, '%06d.png' % k), cv2.IMREAD_GRAYSCALE)
                self.assertEqual(got.shape, (48, 64))
                self.assertTrue(np.array_equal(got, want), '%s image %d differs' % (side, k))
        li, ri = rec.msgs[TOPICS[2]][0], rec.msgs[TOPICS[3]][0]
        self.assertEqual((li.width, li.height), (64, 48))
        self.assertEqual(li.P[0], 40.0)
        self.assertEqual(li.P[2], 31.5)
        self.assertEqual(ri.P[3], -4.8)  # -fx * 0.12 m baseline
        print('stamps:', [m.header.stamp.to_sec() for m in rec.msgs[TOPICS[0]]])

    def test_distorted_calibration_is_rectified(self):
        rec = Recorder('/cam_rect')
        deadline = time.time() + 30
        while rec.count() < 5 and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.05)
        rec.close()
        for t in TOPICS:
            self.assertGreaterEqual(len(rec.msgs[t]), 5, t)
        li, ri = rec.msgs[TOPICS[2]][0], rec.msgs[TOPICS[3]][0]
        for info in (li, ri):  # the rectified calibration: D = 0, R = I, K = P[:, :3]
            self.assertEqual(list(info.D), [0.0] * 5)
            self.assertEqual(list(info.R), [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0])
            self.assertEqual([info.K[0], info.K[2], info.K[4], info.K[5]], [40.0, 31.5, 40.0, 23.5])
        self.assertEqual(ri.P[3], -4.8)
        bridge = CvBridge()
        seq = os.path.join(self.data, 'seq')
        worst = 0.0
        for side, topic in (('left', TOPICS[0]), ('right', TOPICS[1])):
            calib = _read_calibration(os.path.join(self.data, '%s_distorted.yaml' % side))
            m1, m2 = cv2.initUndistortRectifyMap(calib['K'], calib['D'], calib['R'],
                                                 calib['P'][:, :3], (64, 48), cv2.CV_32FC1)
            for k in range(5):
                raw = cv2.imread(os.path.join(seq, side, '%06d.png' % k), cv2.IMREAD_GRAYSCALE)
                want = cv2.remap(raw, m1, m2, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
                got = bridge.imgmsg_to_cv2(rec.msgs[topic][k], 'mono8')
                diff = np.abs(got.astype(int) - want.astype(int))
                self.assertLessEqual(np.percentile(diff, 99), 1, '%s %d' % (side, k))
                self.assertGreater(np.mean(got != raw), 0.3)  # really remapped
                worst = max(worst, float(np.mean(diff)))
        print('rectified vs OpenCV python remap: worst mean abs diff %.3f grey levels' % worst)

    def run_broken(self, name, params, expect):
        """Starts stereo_capture_node with params; returns after asserting it exits with a
        FATAL containing `expect` and published nothing."""
        ns = '/broken_' + name
        rec = Recorder(ns)
        args = ['rosrun', PKG, 'stereo_capture_node', '__name:=capture', '__ns:=' + ns,
                '_exit_on_error:=true'] + ['_%s:=%s' % kv for kv in params.items()]
        try:
            p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               timeout=30, universal_newlines=True)
        except subprocess.TimeoutExpired as e:
            rec.close()
            self.fail('%s: node did not exit after the error; output:\n%s' % (name, e.output))
        time.sleep(0.3)
        rec.close()
        print('%s: %s' % (name, [l for l in p.stdout.splitlines() if 'FATAL' in l]))
        fatal = [l for l in p.stdout.splitlines() if 'FATAL' in l and expect in l]
        self.assertTrue(fatal, '%s: no FATAL containing %r in:\n%s' % (name, expect, p.stdout))
        for t in TOPICS:
            self.assertEqual(len(rec.msgs[t]), 0, '%s published on %s' % (name, t))

    def test_broken_inputs_are_rejected(self):
        d = self.data
        calib = {'left_camera_info_url': 'file://%s/left.yaml' % d,
                 'right_camera_info_url': 'file://%s/right.yaml' % d}
        self.run_broken('count', dict(calib, folder=d + '/broken'),
                        'left/right image counts differ: %s/broken/left has 3, '
                        '%s/broken/right has 2' % (d, d))
        self.run_broken('folder', dict(calib, folder=d + '/no_such_folder'),
                        'image folder %s/no_such_folder does not exist' % d)
        self.run_broken('calib', dict(calib, folder=d + '/seq',
                                      right_camera_info_url='file://%s/right_mismatch.yaml' % d),
                        'right_mismatch.yaml: left and right rectified intrinsics differ: '
                        'fx = 40 vs 42')
        self.run_broken('nocalib', dict(calib, folder=d + '/seq',
                                        left_camera_info_url='file://%s/nope.yaml' % d),
                        'calibration file %s/nope.yaml (~left_camera_info_url) does not exist' % d)
        self.run_broken('device', dict(calib, device_left='/dev/video63',
                                       device_right='/dev/video64'),
                        'cannot open stereo device /dev/video63')


if __name__ == '__main__':
    rostest.rosrun(PKG, 'camera_capture', TestCameraCapture, sys.argv)
