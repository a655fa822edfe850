#!/usr/bin/python3
"""Checks for test/odometry_reconfigure.test: live parameters of the visual_odometry node
(cfg/VisualOdometry.cfg) through dynamic_reconfigure's Python client."""
import threading
import unittest

import rospy
import rostest
from dynamic_reconfigure.client import Client
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log

from sigma_robot.msg import StereoFeatures
from sigma_robot.testing import CollectingTest


class OdometryReconfigure(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('odometry_reconfigure_check')
        cls.lock = threading.Lock()
        cls.features, cls.odom, cls.logs = [], [], []
        rospy.Subscriber('/stereo/features', StereoFeatures,
                         lambda m: cls._add(cls.features, len(m.features)), queue_size=50)
        rospy.Subscriber('/vo/odom', Odometry, lambda m: cls._add(cls.odom, m), queue_size=100)
        rospy.Subscriber('/rosout', Log, lambda m: cls._add(cls.logs, m), queue_size=100)
        cls.client = Client('/visual_odometry', timeout=30)

    def count(self):
        with self.lock:
            return len(self.features), len(self.odom)

    def test_1_params_are_initial_values(self):
        c = self.client.get_configuration(timeout=10)
        self.assertEqual(c['ransac_iterations'], 250)  # ~ransac_iterations of the launch file
        self.assertEqual(c['min_inliers'], 10)          # defaults of VisualOdometryParams
        self.assertEqual(c['min_matches'], 12)
        self.assertAlmostEqual(c['match_ratio'], 0.8)

    def test_2_min_inliers_stops_and_restores_odom(self):
        self.assertTrue(self.wait(lambda: len(self.odom) >= 3, 60), 'no vo/odom')
        with self.lock:
            matched = max(self.features[-3:])
        c = self.client.update_configuration({'min_inliers': 100000})
        self.assertEqual(c['min_inliers'], 100000)
        rospy.sleep(1.0)  # frames already being processed
        f0, o0 = self.count()
        self.assertTrue(self.wait(lambda: len(self.features) >= f0 + 5, 30))
        f1, o1 = self.count()
        warned = [l.msg for l in self.logs if l.name == '/visual_odometry' and
                  l.level == Log.WARN and 'too_few_inliers' in l.msg]
        rospy.loginfo('min_inliers 100000: %d feature frames (~%d features), %d new vo/odom; %s',
                      f1 - f0, matched, o1 - o0, warned[-1] if warned else 'no warning')
        self.assertEqual(o1, o0, 'vo/odom still published with min_inliers above the features')
        self.assertTrue(warned, 'no too_few_inliers warning')

        c = self.client.update_configuration({'min_inliers': 10})
        self.assertEqual(c['min_inliers'], 10)
        self.assertTrue(self.wait(lambda: len(self.odom) >= o1 + 3, 30), 'vo/odom not restored')
        f2, o2 = self.count()
        rospy.loginfo('min_inliers 10 again: %d new vo/odom over %d feature frames', o2 - o1,
                      f2 - f1)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'odometry_reconfigure', OdometryReconfigure)
