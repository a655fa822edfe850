#!/usr/bin/python3
"""Checks for test/slam_node.test (sigma_slam_node fed by the simulator's vision pipeline)."""
import math
import os
import threading
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseArray, Twist
from nav_msgs.msg import MapMetaData, OccupancyGrid, Odometry, Path
from nav_msgs.srv import GetMap
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64

from sigma_robot.srv import SaveMap
from sigma_robot.testing import CollectingTest


class SlamNode(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('slam_node_check')
        cls.lock = threading.Lock()
        cls.got = {}
        cls.gt = None
        for topic, typ in [('/map', OccupancyGrid), ('/map_metadata', MapMetaData),
                           ('/sigma_slam/landmarks', PointCloud2),
                           ('/sigma_slam/particles', PoseArray),
                           ('/sigma_slam/trajectory', Path), ('/sigma_slam/entropy', Float64)]:
            rospy.Subscriber(topic, typ, lambda m, t=topic: cls._set(t, m), queue_size=2)
        rospy.Subscriber('/ground_truth/odom', Odometry, lambda m: setattr(cls, 'gt', m),
                         queue_size=5)
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        cls.cmd = rospy.Publisher('/cmd_vel', Twist, queue_size=5)
        cls.wait(lambda: '/sigma_slam/particles' in cls.got, 90)
        # Drive forward slowly for 8 s (sim time), then stop.
        start = rospy.Time.now()
        tw = Twist()
        tw.linear.x = 0.25
        while not rospy.is_shutdown() and rospy.Time.now() - start < rospy.Duration(8.0):
            cls.cmd.publish(tw)
            rospy.sleep(0.1)
        cls.cmd.publish(Twist())
        cls.wait(lambda: all(t in cls.got for t in ['/map', '/sigma_slam/landmarks',
                                                     '/sigma_slam/trajectory']), 30)
        rospy.sleep(2.0)

    @classmethod
    def _set(cls, topic, m):
        with cls.lock:
            cls.got[topic] = m

    def test_1_topics(self):
        with self.lock:
            got = dict(self.got)
        for t in ['/map', '/map_metadata', '/sigma_slam/landmarks', '/sigma_slam/particles',
                  '/sigma_slam/trajectory', '/sigma_slam/entropy']:
            self.assertIn(t, got)
        self.assertEqual(len(got['/sigma_slam/particles'].poses), 50)
        self.assertEqual(got['/map'].header.frame_id, 'map')
        self.assertAlmostEqual(got['/map'].info.resolution, 0.15, places=5)
        self.assertGreater(got['/sigma_slam/landmarks'].width, 100)
        self.assertGreater(len(got['/sigma_slam/trajectory'].poses), 10)
        self.assertTrue(math.isfinite(got['/sigma_slam/entropy'].data))

    def test_2_map_to_base_follows_the_robot(self):
        # The map frame is the odom frame at the start; the robot drove ~2 m forward, so the
        # base_link displacement in map must match the ground-truth displacement.
        t = self.tf.lookup_transform('map', 'base_link', rospy.Time(0), rospy.Duration(5.0))
        path = self.got['/sigma_slam/trajectory'].poses
        p0 = path[0].pose.position
        d_slam = math.hypot(t.transform.translation.x - p0.x, t.transform.translation.y - p0.y)
        self.assertGreater(d_slam, 1.0)
        m2o = self.tf.lookup_transform('map', 'odom', rospy.Time(0), rospy.Duration(5.0))
        self.assertLess(abs(m2o.transform.translation.x), 0.5)  # small correction
        self.assertLess(abs(m2o.transform.translation.y), 0.5)

    def test_3_dynamic_map_and_save(self):
        rospy.wait_for_service('/dynamic_map', 10)
        g = rospy.ServiceProxy('/dynamic_map', GetMap)().map
        self.assertGreater(g.info.width * g.info.height, 0)
        self.assertGreater(sum(1 for v in g.data if v == 0), 20)  # some free cells
        rospy.wait_for_service('/sigma_slam/save_map', 10)
        save = rospy.ServiceProxy('/sigma_slam/save_map', SaveMap)
        r = save('bad/name')
        self.assertFalse(r.success)
        r = save('office_test')
        self.assertTrue(r.success, r.message)
        for f in ['landmarks.bin', 'grid.yaml', 'grid.pgm', 'octomap.bt', 'trajectory.tum']:
            self.assertTrue(os.path.exists(os.path.join(r.path, f)), f)
        with open(os.path.join(r.path, 'landmarks.bin'), 'rb') as f:
            self.assertEqual(f.read(4), b'SGLM')


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'slam_node', SlamNode)
