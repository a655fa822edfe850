#!/usr/bin/python3
"""rostest node for test/sim_bringup.test (see there)."""
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class SimBringup(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_bringup_test")
        cls.lock = threading.Lock()
        cls.left, cls.right, cls.gt, cls.odom, cls.info = [], [], [], [], {}
        rospy.Subscriber("/stereo/left/image_raw", Image, lambda m: cls._add(cls.left, m), queue_size=50)
        rospy.Subscriber("/stereo/right/image_raw", Image, lambda m: cls._add(cls.right, m), queue_size=50)
        rospy.Subscriber("/ground_truth/odom", Odometry, lambda m: cls._add(cls.gt, m), queue_size=200)
        rospy.Subscriber("/odom", Odometry, lambda m: cls._add(cls.odom, m), queue_size=200)
        for side in ("left", "right"):
            rospy.Subscriber("/stereo/%s/camera_info" % side, CameraInfo,
                             lambda m, s=side: cls.info.__setitem__(s, m), queue_size=5)
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=5)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        deadline = rospy.Time.now() + rospy.Duration(30)
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            with cls.lock:
                if cls.left and cls.right and cls.gt:
                    break
            rospy.sleep(0.1)

    @classmethod
    def _add(cls, lst, m):
        with cls.lock:
            lst.append((rospy.get_time(), m))

    def latest_gt(self):
        with self.lock:
            return self.gt[-1][1]

    def test_1_stereo_pairs_rate_and_stamps(self):
        with self.lock:
            n0 = len(self.left)
        w0 = rospy.get_time()
        rospy.sleep(4.0)
        w1 = rospy.get_time()
        with self.lock:
            left = [m for _, m in self.left[n0:]]
            right_stamps = set(m.header.stamp for _, m in self.right)
        self.assertGreater(len(left), 0, "no left images")
        pairs = sum(1 for m in left if m.header.stamp in right_stamps)
        # every left image but possibly the newest has a right image with the same stamp
        self.assertGreaterEqual(pairs, len(left) - 1)
        self.assertGreaterEqual(pairs / (w1 - w0), 10.0,
                                "%d pairs in %.1f s" % (pairs, w1 - w0))
        stamps = [m.header.stamp.to_sec() for m in left]
        print("sim_bringup: %d stereo pairs in %.2f s wall = %.1f pairs/s; stamp rate %.2f Hz"
              % (pairs, w1 - w0, pairs / (w1 - w0), (len(stamps) - 1) / (stamps[-1] - stamps[0])))
        self.assertGreaterEqual((len(stamps) - 1) / (stamps[-1] - stamps[0]), 10.0)
        m = left[-1]
        self.assertEqual((m.width, m.height, m.encoding), (320, 240, "mono8"))
        self.assertEqual(m.header.frame_id, "camera_left_optical_frame")
        li, ri = self.info["left"], self.info["right"]
        self.assertAlmostEqual(ri.P[3], -li.P[0] * 0.12, places=6)
        self.assertEqual(ri.header.frame_id, "camera_right_optical_frame")

    def test_2_tf_tree_complete(self):
        t = self.tf_buffer.lookup_transform("odom", "camera_left_optical_frame", rospy.Time(0),
                                            rospy.Duration(5.0))
        self.assertIsNotNone(t)
        b = self.tf_buffer.lookup_transform("base_link", "camera_left_optical_frame",
                                            rospy.Time(0), rospy.Duration(5.0))
        tr = b.transform.translation
        self.assertAlmostEqual(tr.x, 0.1, places=6)
        self.assertAlmostEqual(tr.y, 0.06, places=6)
        self.assertAlmostEqual(tr.z, 1.0, places=6)
        r = self.tf_buffer.lookup_transform("camera_left_optical_frame",
                                            "camera_right_optical_frame", rospy.Time(0),
                                            rospy.Duration(5.0))
        self.assertAlmostEqual(r.transform.translation.x, 0.12, places=6)
        self.assertAlmostEqual(r.transform.translation.y, 0.0, places=6)

    def drive(self, v, w, seconds):
        rate = rospy.Rate(20)
        end = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            t = Twist()
            t.linear.x, t.angular.z = v, w
            self.cmd.publish(t)
            rate.sleep()
        self.cmd.publish(Twist())
        rospy.sleep(1.0)  # stop (decelerate) and let the last messages arrive

    def test_3_cmd_vel_moves_robot(self):
        p0 = self.latest_gt().pose.pose
        with self.lock:
            o0 = self.odom[-1][1].pose.pose
        yaw0 = yaw_of(p0.orientation)
        self.drive(0.3, 0.0, 2.0)
        p1 = self.latest_gt().pose.pose
        dx, dy = p1.position.x - p0.position.x, p1.position.y - p0.position.y
        along = dx * math.cos(yaw0) + dy * math.sin(yaw0)
        side = -dx * math.sin(yaw0) + dy * math.cos(yaw0)
        # 2 s at 0.3 m/s (minus the acceleration ramp, plus publishing jitter)
        self.assertGreater(along, 0.35)
        self.assertLess(along, 0.8)
        self.assertLess(abs(side), 0.02)
        with self.lock:
            o1 = self.odom[-1][1].pose.pose
        odom_d = math.hypot(o1.position.x - o0.position.x, o1.position.y - o0.position.y)
        print("sim_bringup: cmd_vel 0.3 m/s for 2 s: ground truth %.3f m forward, %.3f m "
              "sideways; odom %.3f m" % (along, side, odom_d))
        self.assertAlmostEqual(odom_d, math.hypot(dx, dy), delta=0.05)
        self.drive(0.0, 0.5, 2.0)
        p2 = self.latest_gt().pose.pose
        dyaw = math.atan2(math.sin(yaw_of(p2.orientation) - yaw_of(p1.orientation)),
                          math.cos(yaw_of(p2.orientation) - yaw_of(p1.orientation)))
        print("sim_bringup: cmd_vel 0.5 rad/s for 2 s: yaw %.3f rad" % dyaw)
        self.assertGreater(dyaw, 0.6)
        self.assertLess(dyaw, 1.3)
        self.assertLess(math.hypot(p2.position.x - p1.position.x, p2.position.y - p1.position.y), 0.02)


if __name__ == "__main__":
    rostest.rosrun("sigma_robot", "sim_bringup", SimBringup)
