#!/usr/bin/python3
"""Test node of camera_pipeline.test: drives the simulated robot straight for a few seconds and
checks the wiring of pipeline.launch: every stereo/features message has the stamp of a stereo
pair and the left optical frame, frames have matched features, and the distance vo/odom
travelled over the drive (camera pose in its first optical frame) agrees with the ground
truth's."""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from sigma_robot.msg import StereoFeatures

DRIVE_S = 6.0
SPEED = 0.3


class TestCameraPipeline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('camera_pipeline_check')

    def test_features_and_vo(self):
        lock = threading.Lock()
        images, features, vo, gt = [], [], [], []

        def keep(lst, f):
            def cb(msg):
                with lock:
                    lst.append(f(msg))
            return cb
        pos = lambda m: (m.header.stamp, m.pose.pose.position.x, m.pose.pose.position.y,
                         m.pose.pose.position.z)
        subs = [
            rospy.Subscriber('/stereo/left/image_raw', Image, keep(images, lambda m: m.header.stamp),
                             queue_size=50),
            rospy.Subscriber('/stereo/features', StereoFeatures,
                             keep(features, lambda m: (m.header.stamp, m.header.frame_id,
                                                       len(m.features))), queue_size=50),
            rospy.Subscriber('/vo/odom', Odometry, keep(vo, pos), queue_size=100),
            rospy.Subscriber('/ground_truth/odom', Odometry, keep(gt, pos), queue_size=500)]
        # wait until the pipeline produces odometry while standing still
        deadline = time.time() + 60
        while time.time() < deadline and len(vo) < 5:
            time.sleep(0.1)
        self.assertGreaterEqual(len(vo), 5, 'no vo/odom within 60 s (%d feature messages)' %
                                len(features))
        pub = rospy.Publisher('/cmd_vel', Twist, queue_size=1)
        with lock:
            n_vo0 = len(vo)
        t_end = time.time() + DRIVE_S
        cmd = Twist()
        cmd.linear.x = SPEED
        while time.time() < t_end:
            pub.publish(cmd)
            time.sleep(0.1)
        pub.publish(Twist())
        time.sleep(2.0)
        for s in subs:
            s.unregister()

        with lock:
            image_stamps = set(images)
            print('images %d, features %d, vo %d, gt %d' % (len(images), len(features), len(vo),
                                                           len(gt)))
            self.assertGreaterEqual(len(features), 20)
            for stamp, frame, n in features:
                self.assertIn(stamp, image_stamps, 'features stamp %s is no image stamp' % stamp)
                self.assertEqual(frame, 'camera_left_optical_frame')
            counts = sorted(n for _, _, n in features)
            print('matched features per frame: median %d, min %d' % (counts[len(counts) // 2],
                                                                     counts[0]))
            self.assertGreater(counts[len(counts) // 2], 20)

            # displacement from the last vo/odom before driving to the last one after
            v0, v1 = vo[n_vo0 - 1], vo[-1]
            gts = sorted(gt)

            def gt_at(stamp):
                return min(gts, key=lambda g: abs((g[0] - stamp).to_sec()))
            g0, g1 = gt_at(v0[0]), gt_at(v1[0])
            # vo/odom is the camera pose in its first optical frame: 3D distance
            d_vo = math.sqrt(sum((a - b) ** 2 for a, b in zip(v1[1:], v0[1:])))
            d_gt = math.hypot(g1[1] - g0[1], g1[2] - g0[2])
            print('displacement over the drive: vo %.3f m, ground truth %.3f m' % (d_vo, d_gt))
            self.assertGreater(d_gt, 0.8 * SPEED * DRIVE_S * 0.5)  # the robot did move
            self.assertLess(abs(d_vo - d_gt), 0.15 * d_gt + 0.05)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'camera_pipeline', TestCameraPipeline, sys.argv)
