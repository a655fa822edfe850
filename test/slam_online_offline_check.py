#!/usr/bin/python3
"""Checks for test/slam_online_offline.test: the sigma_slam node on a replayed bag gives
slam_offline's trajectory (same FilterFrontEnd / VoFrontEnd classes), and dropped frames are
counted on ~dropped_frames.

Records a seeded random office path (random_path + sim_record, 5 Hz), runs
`slam_offline --no-anchor --particles 50 --seed 3` on its first 80 frames, then publishes the bag in lock step on sim
time: /clock, /tf_static, /tf and /odom up to 0.1 s past the frame, camera_infos, images;
the next frame once sigma_slam's ~particles for this one arrived. Wall-clock waits only
(rospy.sleep would wait on the paused sim clock)."""
import os
import shutil
import tempfile
import threading
import time
import unittest

import numpy as np
import rosbag
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import UInt32
from tf2_msgs.msg import TFMessage

from sigma_robot.srv import SaveMap
from sigma_robot.testing import exe, last_json, run, sim_record

SKIP = 4  # frames left out on purpose at the end
FRAMES = 80  # the first FRAMES frames of the bag (online and offline)


def wall_wait(cond, timeout):
    end = time.time() + timeout
    while time.time() < end and not rospy.is_shutdown():
        if cond():
            return True
        time.sleep(0.01)
    return False


def read_tum(path):
    out = {}
    for line in open(path):
        if line.strip() and not line.startswith('#'):
            v = [float(x) for x in line.split()]
            out[round(v[0], 6)] = np.array(v[1:4])
    return out


class SlamOnlineOffline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('slam_online_offline_check')
        cls.tmp = t = tempfile.mkdtemp(prefix='slam_online_offline_')
        path = os.path.join(t, 'path.csv')
        run([exe('random_path'), '--world', 'office', '--seed', '2', '--length', '8',
             '--out', path])
        cls.bag = os.path.join(t, 'run.bag')
        sim_record(cls.bag, path, seed=3, rate=5, speed=0.4, turn_rate=30)
        cls.offline = os.path.join(t, 'offline.tum')
        cls.summary = last_json(run([exe('slam_offline'), '--bag', cls.bag, '--out-traj',
                                     cls.offline, '--no-anchor', '--particles', '50',
                                     '--seed', '3', '--max-frames', str(FRAMES)]).stdout)
        cls.vo_offline = os.path.join(t, 'vo_offline.tum')
        run([exe('vo_offline'), '--bag', cls.bag, '--out', cls.vo_offline, '--no-anchor',
             '--max-frames', str(FRAMES)])
        frames, tfs, odoms, static = {}, [], [], None
        with rosbag.Bag(cls.bag) as bag:
            for topic, m, _ in bag.read_messages():
                if topic == '/tf_static':
                    static = m
                elif topic == '/tf':
                    tfs.append((m.transforms[0].header.stamp, m))
                elif topic == '/odom':
                    odoms.append((m.header.stamp, m))
                elif topic.startswith('/stereo/'):
                    frames.setdefault(m.header.stamp, {})[topic] = m
        stamps = sorted(s for s in frames if len(frames[s]) == 4)[:FRAMES]
        cls.stamps = stamps
        cls.lock = threading.Lock()
        cls.particles, cls.dropped, cls.vo = set(), [], {}
        rospy.Subscriber('/vo/odom', Odometry, lambda m: cls._vo(m), queue_size=50)
        cls.vo_sources = {}
        rospy.Subscriber('/vo/status', DiagnosticArray, lambda m: cls.vo_sources.__setitem__(
            round(m.header.stamp.to_sec(), 6), m.status[0].message), queue_size=50)
        rospy.Subscriber('/sigma_slam/particles', PoseArray,
                         lambda m: cls._add(cls.particles, m.header.stamp), queue_size=50)
        rospy.Subscriber('/sigma_slam/dropped_frames', UInt32,
                         lambda m: cls.dropped.append(m.data), queue_size=10)
        clock = rospy.Publisher('/clock', Clock, queue_size=10)
        tf = rospy.Publisher('/tf', TFMessage, queue_size=200)
        tf_static = rospy.Publisher('/tf_static', TFMessage, queue_size=1, latch=True)
        odom = rospy.Publisher('/odom', Odometry, queue_size=200)
        pubs = {tp: rospy.Publisher(tp, c, queue_size=2) for tp, c in (
            ('/stereo/left/image_raw', Image), ('/stereo/right/image_raw', Image),
            ('/stereo/left/camera_info', CameraInfo), ('/stereo/right/camera_info', CameraInfo))}
        assert wall_wait(lambda: all(p.get_num_connections() > 0 for p in pubs.values()) and
                         tf.get_num_connections() >= 2, 60), 'the nodes did not subscribe'
        tf_static.publish(static)
        time.sleep(1.0)
        cls.sent = []
        cls.k_tf = cls.k_odom = 0

        def send(s):
            clock.publish(Clock(clock=s))
            while cls.k_tf < len(tfs) and tfs[cls.k_tf][0] <= s + rospy.Duration(0.1):
                tf.publish(tfs[cls.k_tf][1])
                cls.k_tf += 1
            while cls.k_odom < len(odoms) and odoms[cls.k_odom][0] <= s + rospy.Duration(0.1):
                odom.publish(odoms[cls.k_odom][1])
                cls.k_odom += 1
            time.sleep(0.02)
            for _ in range(3):
                for topic in ('/stereo/left/camera_info', '/stereo/right/camera_info',
                              '/stereo/left/image_raw', '/stereo/right/image_raw'):
                    pubs[topic].publish(frames[s][topic])
                if wall_wait(lambda: cls._has(s), 10):
                    break
            cls.sent.append(s)

        for s in stamps[:len(stamps) - SKIP - 1]:
            send(s)
        # The node's trajectory so far through ~save_map, then SKIP frames left out on purpose
        # before the last one.
        rospy.wait_for_service('/sigma_slam/save_map', 20)
        cls.saved = rospy.ServiceProxy('/sigma_slam/save_map', SaveMap)(name='online')
        send(stamps[-1])
        time.sleep(0.5)

    @classmethod
    def _add(cls, s, stamp):
        with cls.lock:
            s.add(stamp)

    @classmethod
    def _vo(cls, m):
        p = m.pose.pose.position
        with cls.lock:
            cls.vo[round(m.header.stamp.to_sec(), 6)] = np.array([p.x, p.y, p.z])

    @classmethod
    def _has(cls, stamp):
        with cls.lock:
            return stamp in cls.particles

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_1_every_sent_frame_was_processed(self):
        with self.lock:
            got = set(self.particles)
        missing = [s.to_sec() for s in self.sent if s not in got]
        self.assertEqual(missing, [], 'frames without a filter update')
        self.assertGreaterEqual(len(self.sent), FRAMES - SKIP)

    def test_2a_vo_online_equals_offline(self):
        off = read_tum(self.vo_offline)
        with self.lock:
            on = dict(self.vo)
        # Frames before the skipped ones (the last frame, sent after the gap, differs by design).
        gap = round(self.stamps[len(self.stamps) - SKIP - 1].to_sec(), 6)
        common = sorted(k for k in set(on) & set(off) if k < gap)
        worst = max(np.linalg.norm(on[k] - off[k]) for k in common)
        srcs = {}
        for v in self.vo_sources.values():
            srcs[v] = srcs.get(v, 0) + 1
        worst_k = max(common, key=lambda k: np.linalg.norm(on[k] - off[k]))
        print('vo/odom vs vo_offline: %d of %d poses, worst %.2e m at t=%.3f; vo/status sources %s, '
              'first frames %s' % (len(common), len(off), worst, worst_k, srcs,
                                   [self.vo_sources.get(k) for k in sorted(self.vo_sources)[:5]]))
        self.assertGreaterEqual(len(common), len(off) - SKIP - 2)
        self.assertLess(worst, 1e-4)

    def test_2_online_equals_offline(self):
        self.assertTrue(self.saved.success, self.saved.message)
        online = read_tum(os.path.join(self.saved.path, 'trajectory.tum'))
        offline = read_tum(self.offline)
        common = sorted(set(online) & set(offline))
        worst = max(np.linalg.norm(online[k] - offline[k]) for k in common)
        print('online vs slam_offline: %d of %d offline poses, worst %.2e m; slam_offline: %s'
              % (len(common), len(offline), worst, self.summary))
        # Saved before the skipped frames and the last one. Same inputs (test_2a), but the
        # filter is not bit-identical yet: worst on 75 frames 1.9 cm with 6-DoF poses, 6.4 cm
        # with the planar default on both sides (open point, docs/robustness.md); the bound
        # keeps it from growing unnoticed.
        self.assertGreaterEqual(len(common), len(offline) - SKIP - 1)
        self.assertLess(worst, 0.10)

    def test_3_skipped_frames_are_counted(self):
        self.assertTrue(self.dropped, 'no ~dropped_frames message (latched at start)')
        self.assertTrue(wall_wait(lambda: self.dropped[-1] == SKIP, 10),
                        '~dropped_frames: %s, expected %d' % (self.dropped, SKIP))


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'slam_online_offline', SlamOnlineOffline)
