#!/usr/bin/python3
"""Test node of mcl_node.test: sigma_mcl_node with amcl's interface on a synthetic room map.

Asserts (numbers against the synthetic ground truth): global localization from stereo/features
(~pose within 5 cm of the true base pose, particlecloud with ~particles poses), tf map -> odom
post-dated by ~transform_tolerance, ~localize_once (RANSAC pose and support), initialpose in
an unknown frame rejected naming the frames, one in another tf frame transformed and logged, a
wrong one honoured for ~initial_pose_grace updates and then corrected by the lost-track re-seed,
global_localization, features in a frame without tf
reported, and a missing map directory making the node exit with a message naming it."""
import math
import os
import shutil
import struct
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sigma_robot.msg import StereoFeature, StereoFeatures
from sigma_robot.srv import LocalizeOnce
from std_srvs.srv import Empty
from tf2_msgs.msg import TFMessage

from sigma_robot.testing import CollectingTest, exe

FX, CX, CY, W, H, B = 300.0, 160.0, 120.0, 320, 240, 0.12
CAM_Z = 1.0
# base_link -> left optical: optical axes (x right, y down, z forward) in base_link.
R_BC = np.array([[0, 0, 1], [-1, 0, 0], [0, -1, 0]], float)




def make_map(path, rng, n=1500):
    pts = []
    per = 2 * (10 + 8)
    for _ in range(n):
        s, z = rng.uniform(0, per), rng.uniform(0, 2.6)
        if s < 10:
            p = (s, 0, z)
        elif s < 18:
            p = (10, s - 10, z)
        elif s < 28:
            p = (28 - s, 8, z)
        else:
            p = (0, 36 - s, z)
        pts.append(p)
    desc = rng.integers(0, 256, size=(n, 128), dtype=np.uint8)
    with open(path, 'wb') as f:
        f.write(b'SGLM' + struct.pack('<IQ', 1, n))
        for p, d in zip(pts, desc):
            f.write(struct.pack('<3d9d2f', *p, 1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4, 3.0, 0.0))
            f.write(d.tobytes() + struct.pack('<Id', 3, 0.0))
    return np.array(pts), desc


def rot_z(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def quat_of(R):
    w = math.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    return x, y, z, w


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def camera_transform():
    """The static base_link -> camera_left_optical_frame transform of the synthetic rig."""
    st = TransformStamped()
    st.header.stamp = rospy.Time.now()
    st.header.frame_id, st.child_frame_id = 'base_link', 'camera_left_optical_frame'
    st.transform.translation.z = CAM_Z
    (st.transform.rotation.x, st.transform.rotation.y, st.transform.rotation.z,
     st.transform.rotation.w) = quat_of(R_BC)
    return st


class MclNodeFixture(object):
    """What both sigma_mcl_node checks share: stop the node and remove the map directory at
    the end; collect map -> odom from /tf."""

    @classmethod
    def tearDownClass(cls):
        cls.node.terminate()
        cls.node.wait(10)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def _on_tf(cls, msg):
        for t in msg.transforms:
            if t.header.frame_id == 'map' and t.child_frame_id == 'odom':
                cls._add(cls.map_odom, t)


class TestMclNode(MclNodeFixture, CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('mcl_node_check')
        cls.rng = np.random.default_rng(5)
        cls.tmp = tempfile.mkdtemp(prefix='mcl_node_')
        cls.map_dir = os.path.join(cls.tmp, 'room')
        os.makedirs(cls.map_dir)
        cls.pts, cls.desc = make_map(os.path.join(cls.map_dir, 'landmarks.bin'), cls.rng)
        cls.lock = threading.Lock()
        cls.poses, cls.clouds, cls.logs, cls.map_odom = [], [], [], []
        rospy.Subscriber('/sigma_mcl/pose', PoseWithCovarianceStamped,
                         lambda m: cls._add(cls.poses, m))
        rospy.Subscriber('/particlecloud', PoseArray, lambda m: cls._add(cls.clouds, m))
        rospy.Subscriber('/rosout', Log, lambda m: cls._add(cls.logs, m))
        rospy.Subscriber('/tf', TFMessage, cls._on_tf)
        cls.feat_pub = rospy.Publisher('/stereo/features', StereoFeatures, queue_size=10)
        cls.vo_pub = rospy.Publisher('/vo/odom', Odometry, queue_size=10)
        cls.init_pub = rospy.Publisher('/initialpose', PoseWithCovarianceStamped, queue_size=2,
                                       latch=True)
        cls.tfb = tf2_ros.TransformBroadcaster()
        cls.static = tf2_ros.StaticTransformBroadcaster()
        st = camera_transform()
        fl = TransformStamped()  # a second fixed frame for initialpose: floor = map + 1 m in x
        fl.header.stamp = st.header.stamp
        fl.header.frame_id, fl.child_frame_id = 'map', 'floor'
        fl.transform.translation.x = 1.0
        fl.transform.rotation.w = 1.0
        cls.static.sendTransform([st, fl])
        cls.node = subprocess.Popen([exe('sigma_mcl_node'), '_map_dir:=' + cls.map_dir,
                                     '_particles:=200', '_seed:=1', '_transform_tolerance:=0.1'])
        cls.k = 0

    def truth(self, k):
        """Base pose (x, y, yaw) of frame k: a slow arc in the room looking at the walls."""
        return 5.0 + 0.04 * k, 4.0 + 0.01 * k, 0.3 + 0.01 * k

    def publish_frame(self, k, frame_id='camera_left_optical_frame', vo=True):
        x, y, yaw = self.truth(k)
        stamp = rospy.Time.now()
        # tf odom -> base_link (perfect wheel odometry; odom = map here).
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id, t.child_frame_id = 'odom', 'base_link'
        t.transform.translation.x, t.transform.translation.y = x, y
        (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
         t.transform.rotation.w) = quat_of(rot_z(yaw))
        self.tfb.sendTransform(t)
        R_wc = rot_z(yaw) @ R_BC
        t_wc = np.array([x, y, CAM_Z])
        pc = (self.pts - t_wc) @ R_wc  # landmarks in the camera frame
        msg = StereoFeatures()
        msg.header.stamp, msg.header.frame_id = stamp, frame_id
        for i in np.flatnonzero((pc[:, 2] > 0.5) & (pc[:, 2] < 8)):
            u = FX * pc[i, 0] / pc[i, 2] + CX
            v = FX * pc[i, 1] / pc[i, 2] + CY
            if not (0 <= u < W and 0 <= v < H):
                continue
            z = pc[i, 2]
            sz = z * z * 0.3 / (FX * B)
            f = StereoFeature()
            p = pc[i] + self.rng.normal(0, 1, 3) * np.array([0.003 * z, 0.003 * z, sz])
            f.point.x, f.point.y, f.point.z = p
            f.covariance = [(0.003 * z) ** 2, 0, 0, 0, (0.003 * z) ** 2, 0, 0, 0, sz * sz]
            f.u_left, f.v_left, f.u_right, f.v_right = u, v, u - FX * B / z, v
            f.scale, f.descriptor = 3.0, self.desc[i].tobytes()
            msg.features.append(f)
        msg.left_keypoints = msg.right_keypoints = len(msg.features)
        if vo:
            o = Odometry()
            o.header.stamp, o.header.frame_id = stamp, 'vo_odom'
            o.child_frame_id = frame_id
            o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z = t_wc
            (o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z,
             o.pose.pose.orientation.w) = quat_of(R_wc)
            o.twist.covariance = list((np.eye(6) * 1e-2).flatten())  # 1e-2 * dt^2 per frame
        self.feat_pub.publish(msg)
        if vo:
            self.vo_pub.publish(o)
        return stamp

    def run_frames(self, n, wait=True, **kw):
        """Publishes n frames; with `wait`, returns once ~pose for the last frame's stamp came
        (frames without vo/odom are processed only after ~vo_timeout: no fixed sleep races
        that), failing after 20 s."""
        stamps = []
        for _ in range(n):
            stamps.append(self.publish_frame(TestMclNode.k, **kw))
            TestMclNode.k += 1
            time.sleep(0.15)
        if wait:
            deadline = time.time() + 20
            while time.time() < deadline:
                with self.lock:
                    if any(p.header.stamp == stamps[-1] for p in self.poses[-5:]):
                        break
                time.sleep(0.05)
            else:
                self.fail('no ~pose for the frame stamped %.3f within 20 s' % stamps[-1].to_sec())
        return stamps

    def last_pose_error(self):
        with self.lock:
            p = self.poses[-1]
        x, y, yaw = self.truth(TestMclNode.k - 1)
        pp = p.pose.pose
        return (math.hypot(pp.position.x - x, pp.position.y - y),
                abs(math.degrees(math.atan2(math.sin(yaw_of(pp.orientation) - yaw),
                                            math.cos(yaw_of(pp.orientation) - yaw)))), p)

    def wait_log(self, text, timeout=5.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                if any(text in l.msg for l in self.logs):
                    return True
            time.sleep(0.1)
        with self.lock:
            print('log messages:', [l.msg for l in self.logs][-10:])
        return False

    def test_1_global_localization_tf_and_cloud(self):
        rospy.wait_for_service('/global_localization', 30)
        while self.feat_pub.get_num_connections() == 0:
            time.sleep(0.1)
        stamps = self.run_frames(15)
        d, a, p = self.last_pose_error()
        print('global localization: %.3f m, %.2f deg' % (d, a))
        self.assertLess(d, 0.05)
        self.assertLess(a, 1.0)
        self.assertEqual(p.header.frame_id, 'map')
        with self.lock:
            self.assertEqual(len(self.clouds[-1].poses), 200)
            tfs = list(self.map_odom)
        self.assertGreater(len(tfs), 5)
        # post-dated by transform_tolerance relative to a features stamp
        sent = set(s.to_nsec() for s in stamps)
        offsets = [(t.header.stamp - rospy.Duration(0.1)).to_nsec() in sent for t in tfs]
        self.assertGreater(sum(offsets), 5)
        # map -> odom ~ identity (odom = map in this test)
        self.assertLess(abs(tfs[-1].transform.translation.x), 0.05)

    def test_2_localize_once(self):
        srv = rospy.ServiceProxy('/sigma_mcl/localize_once', LocalizeOnce)
        srv.wait_for_service(10)
        r = srv()
        self.assertTrue(r.success, r.message)
        self.assertGreater(r.support, 30)
        x, y, _ = self.truth(TestMclNode.k - 1)
        pp = r.pose.pose.pose.position  # camera pose in the map
        print('localize_once:', r.message, 'support', r.support, 'pose', pp, 'truth', x, y)
        self.assertLess(math.hypot(pp.x - x, pp.y - y), 0.05)
        self.assertAlmostEqual(pp.z, CAM_Z, delta=0.05)

    def test_3_initialpose_frames(self):
        m = PoseWithCovarianceStamped()
        m.header.stamp, m.header.frame_id = rospy.Time.now(), 'nowhere'
        m.pose.pose.orientation.w = 1
        self.init_pub.publish(m)
        self.assertTrue(self.wait_log("rejected initialpose in frame 'nowhere'"))
        # A (wrong) pose in another frame with a tf to `map` is transformed and accepted: the
        # estimate jumps to floor (1, 6) = map (2, 6) ...
        m.header.frame_id = 'floor'
        m.header.stamp = rospy.Time.now()
        m.pose.pose.position.x, m.pose.pose.position.y = 1.0, 6.0
        m.pose.covariance[0] = m.pose.covariance[7] = 0.01
        n0 = len(self.poses)
        self.init_pub.publish(m)
        deadline = time.time() + 5
        while len(self.poses) == n0 and time.time() < deadline:
            time.sleep(0.05)
        with self.lock:
            jumped = self.poses[-1].pose.pose.position
        self.assertLess(math.hypot(jumped.x - 2.0, jumped.y - 6.0), 0.5)
        self.assertTrue(self.wait_log('initial pose from initialpose: x 2.000 y 6.000'))
        # ... honoured (amcl's contract): the lost-track re-seed waits ~initial_pose_grace (10)
        # updates, so 3 frames later the estimate is still where the user put it ...
        self.run_frames(3)
        d, a, _ = self.last_pose_error()
        print('3 frames after a wrong initialpose: %.3f m from the truth' % d)
        self.assertGreater(d, 1.0)
        # ... then the observations prove it wrong and the re-seed brings it back.
        self.run_frames(12)
        d, a, _ = self.last_pose_error()
        print('15 frames after a wrong initialpose: %.3f m, %.2f deg' % (d, a))
        self.assertLess(d, 0.05)
        self.assertTrue(self.wait_log('re-seeded from the dual proposal'))

    def test_4_global_localization_service_and_wrong_frame(self):
        rospy.ServiceProxy('/global_localization', Empty)()
        self.assertTrue(self.wait_log('global localization requested'))
        self.run_frames(4, vo=False)  # wheel odometry only (tf odom -> base_link)
        d, a, _ = self.last_pose_error()
        self.assertLess(d, 0.05)
        self.run_frames(1, wait=False, frame_id='wrong_frame', vo=False)
        self.assertTrue(self.wait_log("stereo/features are in frame 'wrong_frame'"))

    def test_5_missing_map_dir(self):
        r = subprocess.run([exe('sigma_mcl_node'), '_map_dir:=/nonexistent/maps/x',
                            '__name:=sigma_mcl_bad'], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, universal_newlines=True, timeout=30)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("map directory '/nonexistent/maps/x' does not exist", r.stdout)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'mcl_node', TestMclNode)
