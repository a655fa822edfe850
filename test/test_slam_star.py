#!/usr/bin/python3
"""σSLAM end to end on the simulator (issue #4): the thesis' star pattern in `office`.

Records worlds/paths/office_star.csv (149 m: from each room's centre to every corner and back)
with sim_record at 320x240, 3 Hz, 0.6 m/s, 30 deg/s turns (about 1,100 stereo frames), runs
slam_offline (SIFT front end + VO + σSLAM, mixture proposal, 50 particles to fit CI; the
500-particle numbers are in bench/ and docs/slam.md) and checks:
  - ATE of the most likely trajectory (`evo_ape tum gt.tum slam.tum -a`) below MAX_ATE and
    below a third of the raw VO dead-reckoning error of the same run;
  - the saved map directory reloads and its grid agrees with the world's true grid on >= 90 %
    of the cells both know (slam_grid_check);
  - bad input: a bag without camera_info, a bag with unsynchronized pairs, frames with no
    features (black images), a corrupt and a wrong-version landmarks.bin: clear messages, no
    crash, and a failed run never replaces a good map.
Measured: 152.7 m, ATE 0.080 m (raw VO 1.409 m), grid agreement 97.3 %; with the wheel
odometry fused (issue #10) and planar poses: ATE 0.065 m (VO + wheels 0.141 m).
Runtime: about 3 minutes on 2 busy cores."""
import json
import os
import shutil
import struct
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.join(HERE, '..')
sys.path.insert(0, os.path.join(ROOT, 'src'))
from sigma_robot import evaluation  # noqa: E402
from sigma_robot.testing import exe, last_json, run, sim_record  # noqa: E402

MAX_ATE = 0.15  # issue #4 acceptance (measured: 0.080 m)








def copy_bag(src, dst, keep=None, edit=None, max_pairs=40):
    """Copies the first max_pairs stereo pairs of src (all other topics in that time span)."""
    import rosbag
    n_left = 0
    with rosbag.Bag(src) as bi, rosbag.Bag(dst, 'w') as bo:
        for topic, msg, t in bi.read_messages():
            if topic == '/stereo/left/image_raw':
                n_left += 1
                if n_left > max_pairs:
                    break
            if keep and not keep(topic):
                continue
            if edit:
                msg = edit(topic, msg, n_left)
            bo.write(topic, msg, t)


class TestSlamStar(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='slam_star_')
        t = cls.tmp
        cls.bag = os.path.join(t, 'star.bag')
        sim_record(cls.bag, os.path.join(ROOT, 'worlds', 'paths', 'office_star.csv'), seed=2,
                   rate=3, speed=0.6, turn_rate=30)
        cls.traj = os.path.join(t, 'slam.tum')
        cls.gt = os.path.join(t, 'gt.tum')
        cls.map = os.path.join(t, 'maps', 'office')
        r = run([exe('slam_offline'), '--bag', cls.bag, '--particles', '50', '--proposal',
                 'mixture', '--seed', '1', '--out-traj', cls.traj, '--gt-out', cls.gt,
                 '--out-map', cls.map])
        cls.summary = last_json(r.stdout)
        cls.ate = evaluation.evo_ape(cls.gt, cls.traj, align=True)
        cls.vo = os.path.join(t, 'vo.tum')
        cls.vo_gt = os.path.join(t, 'vo_gt.tum')
        run([exe('vo_offline'), '--bag', cls.bag, '--out', cls.vo, '--gt-out', cls.vo_gt,
             '--no-wheel'])  # raw VO dead reckoning (the bridged VO: 0.141 m)
        cls.vo_ate = evaluation.evo_ape(cls.vo_gt, cls.vo, align=True)
        cls.distance = evaluation.path_length(cls.gt)
        print('slam_offline: %s' % json.dumps(cls.summary))
        print('distance %.1f m; ATE rmse: sigma-SLAM (mixture, 50 particles) %.3f m, raw VO '
              '%.3f m' % (cls.distance, cls.ate['rmse'], cls.vo_ate['rmse']))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_star_pattern_is_long_enough(self):
        self.assertGreaterEqual(self.distance, 100.0)
        self.assertEqual(self.summary['frames'], len(open(self.traj).read().splitlines()))

    def test_ate_of_the_mixture_proposal(self):
        self.assertLess(self.ate['rmse'], MAX_ATE)
        self.assertLess(self.ate['rmse'], self.vo_ate['rmse'] / 3.0)

    def test_gmapping_update_gates(self):
        # ~linearUpdate / ~angularUpdate (the nodelet) = --linear-update / --angular-update:
        # the filter updates only after 0.3 m or 0.3 rad; the motion of the frames between is
        # carried into the update, so the trajectory stays within the acceptance.
        traj, gt = os.path.join(self.tmp, 'gated.tum'), os.path.join(self.tmp, 'gated_gt.tum')
        r = run([exe('slam_offline'), '--bag', self.bag, '--particles', '50', '--seed', '1',
                 '--linear-update', '0.3', '--angular-update', '0.3', '--out-traj', traj,
                 '--gt-out', gt])
        s = last_json(r.stdout)
        ate = evaluation.evo_ape(gt, traj, align=True)['rmse']
        print('gated: %d of %d frames updated, ATE %.3f m' % (s['updates'], s['frames'], ate))
        self.assertEqual(self.summary['updates'], self.summary['frames'])
        self.assertEqual(s['frames'], self.summary['frames'])
        self.assertLess(s['updates'], 0.5 * s['frames'])
        self.assertGreater(s["updates"], self.distance / 0.6)  # <= 0.3 m + a frame between
        self.assertEqual(s['updates'], len(open(traj).read().splitlines()))
        self.assertLess(ate, MAX_ATE)

    def test_saved_map_reloads_and_grid_matches_the_world(self):
        truth = os.path.join(ROOT, 'worlds', 'office_grid.yaml')
        r = run([exe('slam_grid_check'), '--map', self.map, '--truth', truth])
        g = last_json(r.stdout)
        print('grid check: %s' % json.dumps(g))
        self.assertGreater(g['landmarks'], 1000)
        self.assertTrue(g['octomap'])
        self.assertGreater(g['compared'], 2000)
        self.assertGreaterEqual(g['share'], 0.90)

    def test_bag_without_camera_info(self):
        bad = os.path.join(self.tmp, 'no_info.bag')
        copy_bag(self.bag, bad, keep=lambda topic: 'camera_info' not in topic)
        r = run([exe('slam_offline'), '--bag', bad, '--out-traj',
                 os.path.join(self.tmp, 'x.tum'), '--out-map', self.map], check=False)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn('camera_info', r.stderr)
        self.assertIn(bad, r.stderr)
        # The good map from setUpClass is still there, complete.
        g = last_json(run([exe('slam_grid_check'), '--map', self.map, '--world', 'office']).stdout)
        self.assertEqual(g['landmarks'], self.summary['landmarks'])

    def test_bag_with_unsynchronized_pairs(self):
        import rospy
        bad = os.path.join(self.tmp, 'unsync.bag')

        def shift(topic, msg, _):
            if topic.startswith('/stereo/right/'):
                msg.header.stamp += rospy.Duration(0.013)
            return msg
        copy_bag(self.bag, bad, edit=shift)
        r = run([exe('slam_offline'), '--bag', bad, '--out-traj',
                 os.path.join(self.tmp, 'y.tum')], check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn('synchronized', r.stderr)

    def test_frames_without_features(self):
        black = os.path.join(self.tmp, 'black.bag')

        def blacken(topic, msg, n_left):
            if topic.endswith('image_raw') and 10 <= n_left < 20:
                msg.data = bytes(len(msg.data))
            return msg
        copy_bag(self.bag, black, edit=blacken)
        out = os.path.join(self.tmp, 'black.tum')
        r = run([exe('slam_offline'), '--bag', black, '--particles', '20', '--out-traj', out])
        s = last_json(r.stdout)
        self.assertGreaterEqual(s['empty_frames'], 9)
        self.assertEqual(len(open(out).read().splitlines()), s['frames'])

    def test_corrupt_and_wrong_version_map_files(self):
        bad = os.path.join(self.tmp, 'bad_map')
        shutil.copytree(self.map, bad)
        lm = os.path.join(bad, 'landmarks.bin')
        with open(lm, 'r+b') as f:
            f.seek(4)
            f.write(struct.pack('<I', 7))
        r = run([exe('slam_grid_check'), '--map', bad, '--world', 'office'], check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn('version 7', r.stderr)
        self.assertIn('landmarks.bin', r.stderr)
        with open(lm, 'r+b') as f:
            f.seek(4)
            f.write(struct.pack('<I', 1))
        with open(lm, 'r+b') as f:
            f.truncate(1000)
        r = run([exe('slam_grid_check'), '--map', bad, '--world', 'office'], check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn('truncated', r.stderr)


if __name__ == '__main__':
    unittest.main()
