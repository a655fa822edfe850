#!/usr/bin/python3
"""Checks for test/features_raw_online.test: the online nodes on a raw (distorted,
unrectified) stereo camera give what the offline runner gives.

Records 9 m with sim_record (87 frames), re-writes it as a raw camera with stereo_raw_bag
(plumb_bob k1 = -0.2, k2 = 0.05, raw focal 1.05 x P's, R1 = (1, 1.5, 0) deg, R2 = (1, 0.8, 0.3)
deg), runs `vo_offline --no-anchor` on it, then publishes the raw bag's pairs and camera_infos
one by one (lock step) to sift_stereo_node -> visual_odometry_node and asserts:
  - stereo/features and vo/odom (child frame) are in the left camera_info's frame, the raw left
    optical frame;
  - every vo/odom pose equals vo_offline's pose of the same stamp (the nodelets and the runner
    share stereoGeometryFromInfo / matchStereoPair / VisualOdometry::setRectification);
  - the online end pose agrees with the ground truth of the raw left optical frame
    (relative to the first frame) within 2 % of the distance, and without the conjugation
    (R1 T R1^T) it would not."""
import os
import shutil
import tempfile
import threading
import unittest

import numpy as np
import rosbag
import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image

from sigma_robot.msg import StereoFeatures
from sigma_robot.testing import exe, ros_wait, run, sim_record

HERE = os.path.dirname(os.path.realpath(__file__))
PATH = [(4, 3), (10, 3), (10, 6)]
LEFT_ROT, RIGHT_ROT = '1,1.5,0', '1,0.8,0.3'


def quat_matrix(x, y, z, w):
    n = np.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def read_tum(path):
    out = {}
    for line in open(path):
        v = [float(x) for x in line.split()]
        T = np.eye(4)
        T[:3, :3] = quat_matrix(*v[4:8])
        T[:3, 3] = v[1:4]
        out[round(v[0], 6)] = T
    return out


def angle_deg(R):
    return np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))


class FeaturesRawOnline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('features_raw_online_check')
        cls.tmp = t = tempfile.mkdtemp(prefix='features_raw_online_')
        rect, raw = os.path.join(t, 'rect.bag'), os.path.join(t, 'raw.bag')
        sim_record(rect, PATH, seed=2, rate=3, speed=0.5, turn_rate=30)
        run([exe('stereo_raw_bag'), '--in', rect, '--out', raw, '--focal-scale', '1.05',
             '--left-rot', LEFT_ROT, '--right-rot', RIGHT_ROT])
        cls.offline = os.path.join(t, 'offline.tum')
        cls.gt = os.path.join(t, 'gt.tum')
        # --no-wheel: the online nodes get no odom/tf here (VO alone on both sides).
        run([exe('vo_offline'), '--bag', raw, '--out', cls.offline, '--gt-out', cls.gt,
             '--no-anchor', '--no-wheel'])
        # The raw bag's stereo pairs with their camera_infos, in stamp order.
        msgs = {}
        with rosbag.Bag(raw) as bag:
            for topic, m, _ in bag.read_messages(topics=[
                    '/stereo/left/image_raw', '/stereo/right/image_raw',
                    '/stereo/left/camera_info', '/stereo/right/camera_info']):
                msgs.setdefault(m.header.stamp, {})[topic] = m
        cls.pairs = [msgs[s] for s in sorted(msgs) if len(msgs[s]) == 4]
        cls.lock = threading.Lock()
        cls.features, cls.odom = {}, {}
        rospy.Subscriber('/stereo/features', StereoFeatures, lambda m: cls._add(cls.features, m),
                         queue_size=50)
        rospy.Subscriber('/vo/odom', Odometry, lambda m: cls._add(cls.odom, m), queue_size=50)
        pubs = {tp: rospy.Publisher(tp, c, queue_size=2) for tp, c in (
            ('/stereo/left/image_raw', Image), ('/stereo/right/image_raw', Image),
            ('/stereo/left/camera_info', CameraInfo), ('/stereo/right/camera_info', CameraInfo))}
        assert ros_wait(lambda: all(p.get_num_connections() > 0 for p in pubs.values()), 30), \
            'sift_stereo_node / visual_odometry_node did not subscribe'
        rospy.sleep(1.0)
        for p in cls.pairs:  # lock step: the next pair once this one's features arrived
            stamp = p['/stereo/left/image_raw'].header.stamp
            for _ in range(3):
                for topic in ('/stereo/left/camera_info', '/stereo/right/camera_info',
                              '/stereo/left/image_raw', '/stereo/right/image_raw'):
                    pubs[topic].publish(p[topic])
                if ros_wait(lambda: stamp in cls.features, 5, cls.lock):
                    break
            ros_wait(lambda: stamp in cls.odom, 2, cls.lock)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def _add(cls, d, m):
        with cls.lock:
            d[m.header.stamp] = m

    def test_1_frames_are_the_raw_left_optical_frame(self):
        frame = self.pairs[0]['/stereo/left/camera_info'].header.frame_id
        self.assertEqual(frame, 'camera_left_optical_frame')
        self.assertGreaterEqual(len(self.features), len(self.pairs) - 2)
        self.assertGreaterEqual(len(self.odom), len(self.pairs) - 3)
        for m in self.features.values():
            self.assertEqual(m.header.frame_id, frame)
        for m in self.odom.values():
            self.assertEqual(m.child_frame_id, frame)

    def test_2_online_equals_offline(self):
        off = read_tum(self.offline)
        worst_t, worst_r, n = 0.0, 0.0, 0
        for stamp, m in self.odom.items():
            k = round(stamp.to_sec(), 6)
            if k not in off:
                continue
            p, q = m.pose.pose.position, m.pose.pose.orientation
            R = quat_matrix(q.x, q.y, q.z, q.w)
            worst_t = max(worst_t, np.linalg.norm(np.array([p.x, p.y, p.z]) - off[k][:3, 3]))
            worst_r = max(worst_r, angle_deg(R.T @ off[k][:3, :3]))
            n += 1
        print('online vs vo_offline: %d poses, worst %.2e m, %.2e deg' % (n, worst_t, worst_r))
        self.assertGreaterEqual(n, len(self.pairs) - 3)
        self.assertLess(worst_t, 1e-4)
        self.assertLess(worst_r, 1e-3)

    def test_3_end_pose_follows_the_raw_ground_truth(self):
        gt = read_tum(self.gt)
        stamps = sorted(s for s in self.odom if round(s.to_sec(), 6) in gt)
        g0 = gt[round(stamps[0].to_sec(), 6)]
        dist = sum(np.linalg.norm(gt[round(b.to_sec(), 6)][:3, 3] - gt[round(a.to_sec(), 6)][:3, 3])
                   for a, b in zip(stamps, stamps[1:]))
        m = self.odom[stamps[-1]]
        p, q = m.pose.pose.position, m.pose.pose.orientation
        E = np.eye(4)
        E[:3, :3] = quat_matrix(q.x, q.y, q.z, q.w)
        E[:3, 3] = [p.x, p.y, p.z]
        E0 = self.odom[stamps[0]]
        p0, q0 = E0.pose.pose.position, E0.pose.pose.orientation
        F = np.eye(4)
        F[:3, :3] = quat_matrix(q0.x, q0.y, q0.z, q0.w)
        F[:3, 3] = [p0.x, p0.y, p0.z]
        rel = np.linalg.inv(F) @ E  # VO motion since the first frame (raw left frame)
        truth = np.linalg.inv(g0) @ gt[round(stamps[-1].to_sec(), 6)]
        a = np.radians([float(x) for x in LEFT_ROT.split(',')])
        th = np.linalg.norm(a)
        K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]) / th
        X = np.eye(4)
        X[:3, :3] = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
        wrong = X @ rel @ np.linalg.inv(X)  # the rectified-frame motion, not conjugated
        err = np.linalg.norm(rel[:3, 3] - truth[:3, 3])
        err_wrong = np.linalg.norm(wrong[:3, 3] - truth[:3, 3])
        print('distance %.2f m: online end point error %.3f m (%.2f %%), %.3f deg; without the '
              'conjugation %.3f m, %.3f deg' % (
                  dist, err, 100 * err / dist, angle_deg(rel[:3, :3].T @ truth[:3, :3]),
                  err_wrong, angle_deg(wrong[:3, :3].T @ truth[:3, :3])))
        self.assertGreater(dist, 5.0)
        self.assertLess(err, 0.02 * dist)
        self.assertGreater(err_wrong, 2 * err)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'features_raw_online', FeaturesRawOnline)
