#!/usr/bin/python3
"""sim_record: the bag has the documented topics and frames, run.gt.tum has one row per stereo
frame and matches the ground truth, the same seed gives an identical bag, another seed differs.
Needs the devel space sourced (sim_record on CMAKE_PREFIX_PATH)."""
import math
import os
import shutil
import sys
import tempfile
import unittest

import rosbag

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', 'src'))
from sigma_robot.testing import sim_record  # noqa: E402

TOPICS = ["/stereo/left/image_raw", "/stereo/right/image_raw", "/stereo/left/camera_info",
          "/stereo/right/camera_info", "/odom", "/ground_truth/odom", "/tf", "/tf_static"]


def record(tmp, name, seed, extra=()):
    out = os.path.join(tmp, name + ".bag")
    sim_record(out, os.path.join(tmp, "path.csv"), seed,
               extra=["--resolution", "160x120"] + list(extra))
    return out, os.path.join(tmp, name + ".gt.tum")


def read_tum(path):
    with open(path) as f:
        return [[float(x) for x in line.split()] for line in f if line.strip() and line[0] != "#"]


class SimRecord(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_sim_record_")
        with open(os.path.join(cls.tmp, "path.csv"), "w") as f:
            f.write("# short test path\n8,5\n9,5\n9,5.5\n")
        cls.a = record(cls.tmp, "a", 7)
        cls.b = record(cls.tmp, "b", 7)
        cls.c = record(cls.tmp, "c", 8)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_topics_frames_and_gt(self):
        bag = rosbag.Bag(self.a[0])
        info = bag.get_type_and_topic_info().topics
        for t in TOPICS:
            self.assertIn(t, info, "missing topic " + t)
        contacts = [m.data for _, m, _ in bag.read_messages(topics=["/sim/contacts"])]
        self.assertEqual(contacts, [0], "one /sim/contacts message (0) on a path without contact")
        n_left = info["/stereo/left/image_raw"].message_count
        self.assertEqual(n_left, info["/stereo/right/image_raw"].message_count)
        gt = read_tum(self.a[1])
        self.assertEqual(len(gt), n_left)
        # 1.5 m at 0.3 m/s plus a 90 degree turn at 20 deg/s: about 10 s at 15 Hz
        self.assertGreater(n_left, 120)
        self.assertLess(n_left, 250)
        left_stamps, right_stamps = [], []
        for topic, m, t in bag.read_messages(topics=["/stereo/left/image_raw",
                                                     "/stereo/right/image_raw"]):
            (left_stamps if topic.endswith("left/image_raw") else right_stamps).append(
                m.header.stamp.to_sec())
            self.assertEqual((m.width, m.height, m.encoding), (160, 120, "mono8"))
        self.assertEqual(left_stamps, right_stamps)
        for (t, *_), s in zip(gt, left_stamps):
            self.assertAlmostEqual(t, s, places=6)
        # The first camera pose: 1 m above the floor, 0.1 m ahead of base_link (robot at (8, 5)
        # facing +x), left camera 0.06 m to the left; optical z (forward) along world +x.
        t, x, y, z, qx, qy, qz, qw = gt[0]
        self.assertAlmostEqual(x, 8.1, places=6)
        self.assertAlmostEqual(y, 5.06, places=6)
        self.assertAlmostEqual(z, 1.0, places=6)
        zx = 2 * (qx * qz + qw * qy)  # world x component of the optical z axis
        self.assertAlmostEqual(zx, 1.0, places=6)
        # Last pose: at the last waypoint facing +y (left camera 0.06 m toward -x), within the
        # driver's tolerance.
        t, x, y, z, qx, qy, qz, qw = gt[-1]
        self.assertLess(math.hypot(x - (9.0 - 0.06), y - (5.5 + 0.1)), 0.04)
        # Ground truth odometry agrees with gt.tum (base_link at the frame stamps).
        gto = {m.header.stamp.to_sec(): m.pose.pose.position for _, m, _ in
               bag.read_messages(topics=["/ground_truth/odom"])}
        p = gto.get(left_stamps[-1])
        self.assertIsNotNone(p)
        self.assertAlmostEqual(p.x, 9.0, delta=0.04)
        frames = set()
        for _, m, _ in bag.read_messages(topics=["/tf", "/tf_static"]):
            for tr in m.transforms:
                frames.add((tr.header.frame_id, tr.child_frame_id))
        for pair in [("odom", "base_link"), ("base_link", "camera_link"),
                     ("camera_link", "camera_left_optical_frame"),
                     ("camera_link", "camera_right_optical_frame")]:
            self.assertIn(pair, frames)
        for _, m, _ in bag.read_messages(topics=["/stereo/right/camera_info"]):
            self.assertAlmostEqual(m.P[3], -m.P[0] * 0.12, places=9)
            break
        bag.close()

    def test_same_seed_same_bag_other_seed_differs(self):
        def messages(path):
            with rosbag.Bag(path) as b:
                return [(t, bytes(m[1])) for t, m, _ in b.read_messages(raw=True)]
        a, b, c = messages(self.a[0]), messages(self.b[0]), messages(self.c[0])
        self.assertEqual(len(a), len(b))
        self.assertTrue(a == b, "same seed gave different messages")
        self.assertEqual(read_tum(self.a[1]), read_tum(self.b[1]))
        # another seed: different pixel noise and odometry, same true trajectory
        self.assertNotEqual([m for t, m in a if t == "/stereo/left/image_raw"],
                            [m for t, m in c if t == "/stereo/left/image_raw"])
        self.assertNotEqual([m for t, m in a if t == "/odom"], [m for t, m in c if t == "/odom"])
        self.assertEqual(read_tum(self.a[1]), read_tum(self.c[1]))

    def rejected(self, name, csv_text):
        """sim_record on a path file with csv_text: fails and writes no bag; returns stderr."""
        path = os.path.join(self.tmp, name + ".csv")
        with open(path, "w") as f:
            f.write(csv_text)
        r = sim_record(os.path.join(self.tmp, name + ".bag"), path, check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, name + ".bag")))
        return path, r.stderr

    def test_bad_path_is_rejected(self):
        bad, err = self.rejected("bad", "8,5\n8,abc\n")
        self.assertIn(bad + ":2:", err)
        _, err = self.rejected("wall", "4,5\n4,15\n")
        self.assertIn("would hit an obstacle", err)

    def test_walker_head_on_does_not_block_the_recording(self):
        # office's walker walks x = 17.85 north at 0.6 m/s; the robot drives beside its line
        # south and meets it. The scripted drive does not avoid people: a walker that waited
        # for the robot (--walkers-yield) would stand in front of it for good.
        path = [(17.4, 12.0), (17.4, 4.0)]  # 0.45 m beside its line: the discs overlap
        out = os.path.join(self.tmp, "head_on.bag")
        r = sim_record(out, path, rate=5, extra=["--resolution", "160x120", "--max-time", "90"],
                       check=False)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = sim_record(os.path.join(self.tmp, "head_on_yield.bag"), path, rate=5,
                       extra=["--resolution", "160x120", "--max-time", "90", "--walkers-yield"],
                       check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("did not reach waypoint 2", r.stderr)


if __name__ == "__main__":
    unittest.main()
