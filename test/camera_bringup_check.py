#!/usr/bin/python3
"""Test node of camera_bringup.test: bringup.launch (capture in the pipeline's manager, camera
mount on tf) publishes identical-stamp stereo pairs, and tf's left -> right optical offset is
the calibration's baseline -P_right[3] / fx."""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from sensor_msgs.msg import CameraInfo, Image


class TestCameraBringup(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('camera_bringup_check')

    def test_pairs_and_tf(self):
        lock = threading.Lock()
        stamps = {'l': [], 'r': [], 'li': [], 'ri': []}
        infos = []

        def cb(msg, key):
            with lock:
                stamps[key].append(msg.header.stamp)
                if key == 'ri':
                    infos.append(msg)
        subs = [rospy.Subscriber('/stereo/left/image_raw', Image, cb, 'l', queue_size=50),
                rospy.Subscriber('/stereo/right/image_raw', Image, cb, 'r', queue_size=50),
                rospy.Subscriber('/stereo/left/camera_info', CameraInfo, cb, 'li', queue_size=50),
                rospy.Subscriber('/stereo/right/camera_info', CameraInfo, cb, 'ri', queue_size=50)]
        deadline = time.time() + 30
        while time.time() < deadline and min(len(v) for v in stamps.values()) < 20:
            time.sleep(0.05)
        for s in subs:
            s.unregister()
        with lock:
            common = set(stamps['l']) & set(stamps['r']) & set(stamps['li']) & set(stamps['ri'])
            print('messages:', {k: len(v) for k, v in stamps.items()}, 'common stamps:', len(common))
            self.assertGreaterEqual(len(common), 15)
            # every left image has its right image with the same stamp (up to the ends)
            self.assertGreaterEqual(len(common), len(stamps['l']) - 2)
            ri = infos[0]

        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        t_lr = buf.lookup_transform('camera_left_optical_frame', 'camera_right_optical_frame',
                                    rospy.Time(0), rospy.Duration(10)).transform
        baseline = -ri.P[3] / ri.P[0]
        print('tf left->right optical: %.4f %.4f %.4f, calibration baseline %.4f' %
              (t_lr.translation.x, t_lr.translation.y, t_lr.translation.z, baseline))
        self.assertAlmostEqual(t_lr.translation.x, baseline, places=6)
        self.assertAlmostEqual(t_lr.translation.y, 0.0, places=6)
        self.assertAlmostEqual(t_lr.translation.z, 0.0, places=6)
        # optical z axis of the left camera in base_link: forward, tilted down by 0.2 rad
        t_bl = buf.lookup_transform('base_link', 'camera_left_optical_frame', rospy.Time(0),
                                    rospy.Duration(10)).transform
        q = t_bl.rotation
        # third column of the rotation matrix = optical z in base_link
        zx = 2 * (q.x * q.z + q.w * q.y)
        zy = 2 * (q.y * q.z - q.w * q.x)
        zz = 1 - 2 * (q.x * q.x + q.y * q.y)
        print('left optical z in base_link: %.4f %.4f %.4f; origin %.3f %.3f %.3f' %
              (zx, zy, zz, t_bl.translation.x, t_bl.translation.y, t_bl.translation.z))
        self.assertAlmostEqual(zx, math.cos(0.2), places=5)
        self.assertAlmostEqual(zy, 0.0, places=5)
        self.assertAlmostEqual(zz, -math.sin(0.2), places=5)
        # camera_link 0.1 m ahead, 1.0 m up; left optical frame 6 cm to the left
        self.assertAlmostEqual(t_bl.translation.y, 0.06, places=6)
        self.assertAlmostEqual(t_bl.translation.z, 1.0, places=6)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'camera_bringup', TestCameraBringup, sys.argv)
