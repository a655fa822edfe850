#!/usr/bin/python3
"""Checks for test/features_pipeline.test (sift_stereo + visual_odometry on the simulator)."""
import math
import threading
import unittest

import rospy
import rostest
from dynamic_reconfigure.client import Client
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image

from sigma_robot.msg import StereoFeatures
from sigma_robot.testing import CollectingTest


class FeaturesPipeline(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('features_pipeline_check')
        cls.lock = threading.Lock()
        cls.features, cls.debug, cls.vo, cls.gt, cls.left_stamps = [], [], [], [], set()
        cls.info = None
        rospy.Subscriber('/stereo/features', StereoFeatures, lambda m: cls._add(cls.features, m),
                         queue_size=50)
        rospy.Subscriber('/stereo/features_image', Image, lambda m: cls._add(cls.debug, m),
                         queue_size=5)
        rospy.Subscriber('/vo/odom', Odometry, lambda m: cls._add(cls.vo, m), queue_size=200)
        rospy.Subscriber('/ground_truth/odom', Odometry, lambda m: cls._add(cls.gt, m),
                         queue_size=500)
        rospy.Subscriber('/stereo/left/image_raw', Image,
                         lambda m: cls.left_stamps.add(m.header.stamp.to_nsec()), queue_size=50)
        rospy.Subscriber('/stereo/left/camera_info', CameraInfo,
                         lambda m: setattr(cls, 'info', m), queue_size=5)
        cls.cmd = rospy.Publisher('/cmd_vel', Twist, queue_size=5)
        cls.wait(lambda: len(cls.features) >= 3 and cls.info is not None, 60)

    def test_1_features_content(self):
        with self.lock:
            msgs = list(self.features)
        self.assertGreaterEqual(len(msgs), 3)
        # Features of frames the image subscriber connected too late to see are not checked
        # against the image stamps (subscriptions connect one by one: a race, not an error).
        first_image = min(self.left_stamps) if self.left_stamps else None
        self.assertIsNotNone(first_image, 'no /stereo/left/image_raw received')
        seen = [m for m in msgs if m.header.stamp.to_nsec() >= first_image]
        self.assertGreaterEqual(len(seen), 2)
        for m in msgs:
            self.assertEqual(m.header.frame_id, self.info.header.frame_id)
            if m in seen:
                self.assertIn(m.header.stamp.to_nsec(), self.left_stamps)
            self.assertGreater(len(m.features), 50)
            self.assertGreaterEqual(m.left_keypoints, len(m.features))
            for f in m.features[:50]:
                self.assertGreater(f.point.z, 0.1)
                self.assertLessEqual(abs(f.v_left - f.v_right), 1.5)
                c = f.covariance
                self.assertAlmostEqual(c[1], c[3], places=9)
                self.assertGreater(c[8], 0)
                self.assertGreater(c[8], c[0])  # depth is the least certain direction
                self.assertEqual(len(f.descriptor), 128)

    def test_2_debug_image(self):
        self.assertTrue(self.wait(lambda: len(self.debug) > 0, 20), 'no stereo/features_image')
        img = self.debug[-1]
        self.assertEqual(img.encoding, 'bgr8')
        self.assertEqual(img.width, 2 * self.info.width)

    def test_3_dynamic_reconfigure(self):
        client = Client('/sift_stereo', timeout=20)
        client.update_configuration({'max_keypoints': 80})
        rospy.sleep(0.5)
        with self.lock:
            start = len(self.features)
        self.assertTrue(self.wait(lambda: len(self.features) >= start + 3, 30))
        with self.lock:
            last = self.features[-1]
        self.assertLessEqual(last.left_keypoints, 81)
        client.update_configuration({'max_keypoints': 600})

    def test_4_vo_follows_ground_truth(self):
        self.assertTrue(self.wait(lambda: len(self.vo) > 0, 30), 'no vo/odom')
        with self.lock:
            first = self.vo[-1]
        self.assertEqual(first.header.frame_id, 'vo_odom')
        self.assertEqual(first.child_frame_id, self.info.header.frame_id)
        t0 = first.header.stamp
        twist = Twist()
        twist.linear.x = 0.25
        end = rospy.Time.now() + rospy.Duration(6.0)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            self.cmd.publish(twist)
            rospy.sleep(0.1)
        self.cmd.publish(Twist())
        rospy.sleep(2.0)
        with self.lock:
            vo = [m for m in self.vo if m.header.stamp >= t0]
            gt = list(self.gt)

        def gt_at(stamp):
            return min(gt, key=lambda m: abs((m.header.stamp - stamp).to_sec()))

        a, b = vo[0], vo[-1]
        ga, gb = gt_at(a.header.stamp), gt_at(b.header.stamp)
        d_vo = math.dist([a.pose.pose.position.x, a.pose.pose.position.y, a.pose.pose.position.z],
                         [b.pose.pose.position.x, b.pose.pose.position.y, b.pose.pose.position.z])
        d_gt = math.hypot(gb.pose.pose.position.x - ga.pose.pose.position.x,
                          gb.pose.pose.position.y - ga.pose.pose.position.y)
        rospy.loginfo('vo/odom travelled %.3f m, ground truth %.3f m, %d vo messages',
                      d_vo, d_gt, len(vo))
        self.assertGreater(d_gt, 0.5)
        self.assertLess(abs(d_vo - d_gt), 0.05 + 0.1 * d_gt)
        # Forward driving is +z in the optical frame.
        self.assertGreater(b.pose.pose.position.z - a.pose.pose.position.z, 0.8 * d_gt)
        cov = b.pose.covariance
        self.assertGreater(cov[14], 0)  # z variance grows with the travelled path


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'features_pipeline', FeaturesPipeline)
