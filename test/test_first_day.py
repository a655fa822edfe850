#!/usr/bin/python3
"""The ROS user's first day (issue 10 item 4), as a new user tries it; no simulation run.

  - every user-settable <arg> of every launch file has doc=;
  - sim.launch slam:=true / mcl:=true start sigma_slam / sigma_mcl (roslaunch --nodes), with
    map:= and particles:= reaching them; the ground truth's world frame is placed by the
    simulator's ~world_tf (map -> world with slam/mcl, odom -> world otherwise);
  - maps default to $ROS_HOME/maps/NAME (never the source tree), in every launch file;
  - slam_bag.launch sets /use_sim_time and plays the bag; mcl.launch passes the initial pose
    and the KLD bounds;
  - a truncated bag: vo_offline says so and suggests `rosbag reindex`;
  - a wrong world name: the simulator lists the available worlds, roslaunch ends, and the
    misleading "is nodelet_plugins.xml exported" line does not appear.
Runtime: about 15 s."""
import glob
import os
import socket
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

import yaml

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.realpath(os.path.join(HERE, '..'))
sys.path.insert(0, os.path.join(ROOT, 'src'))
from sigma_robot.testing import exe, run, sim_record  # noqa: E402


def ros_home():
    return os.environ.get('ROS_HOME', os.path.join(os.environ['HOME'], '.ros'))


def roslaunch(*args, check=True):
    return run(['roslaunch'] + list(args), check=check, timeout=60)


def dump_params(launch, *args):
    r = roslaunch('--dump-params', 'sigma_robot', launch, *args)
    return yaml.safe_load(r.stdout)


def nodes(launch, *args):
    return roslaunch('--nodes', 'sigma_robot', launch, *args).stdout.split()


def free_port():
    s = socket.socket()
    s.bind(('localhost', 0))
    p = s.getsockname()[1]
    s.close()
    return p


class TestFirstDay(unittest.TestCase):
    def test_every_launch_arg_has_doc(self):
        missing = []
        for f in sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch'))):
            for a in ET.parse(f).getroot().iter('arg'):
                if a.get('value') is None and not a.get('doc'):
                    missing.append('%s: %s' % (os.path.basename(f), a.get('name')))
        self.assertEqual(missing, [])

    def test_sim_launch_slam_and_mcl_switches(self):
        self.assertNotIn('/sigma_slam', nodes('sim.launch'))
        n = nodes('sim.launch', 'slam:=true')
        self.assertIn('/sigma_slam', n)
        self.assertIn('/visual_odometry', n)
        self.assertNotIn('/sigma_mcl', n)
        self.assertIn('/sigma_mcl', nodes('sim.launch', 'mcl:=true'))
        p = dump_params('sim.launch', 'mcl:=true', 'map:=lab', 'particles:=123')
        self.assertEqual(p['/sigma_mcl/map_dir'], os.path.join(ros_home(), 'maps', 'lab'))
        self.assertEqual(p['/sigma_mcl/particles'], 123)
        self.assertEqual(p['/sim/world_tf'], 'map')      # offline-built map: anchored to world
        self.assertEqual(dump_params('sim.launch', 'slam:=true')['/sim/world_tf'], 'map_start')
        self.assertEqual(dump_params('sim.launch')['/sim/world_tf'], 'odom')
        # the platform parameter files reach the nodelets
        self.assertEqual(p['/visual_odometry/frame_rate'], 15.0)
        self.assertEqual(p['/sift_stereo/keypoint_reference_area'], 76800)

    def test_maps_default_to_ros_home_never_the_source_tree(self):
        want = os.path.join(ros_home(), 'maps', 'office')
        for launch, args in (('pipeline.launch', ['slam:=true']), ('bringup.launch', ['slam:=true']),
                             ('sim.launch', ['slam:=true'])):
            p = dump_params(launch, *args)
            self.assertEqual(p['/sigma_slam/map_dir'], want, launch)
            # not the package's maps/ folder (make sets ROS_HOME to the git-ignored .ros/)
            self.assertFalse(p['/sigma_slam/map_dir'].startswith(os.path.join(ROOT, 'maps')), launch)

    def test_slam_bag_and_mcl_launch(self):
        n = nodes('slam_bag.launch', 'bag:=/tmp/x.bag', 'rate:=0.5')
        self.assertIn('/bag_player', n)
        self.assertIn('/sigma_slam', n)
        p = dump_params('slam_bag.launch', 'bag:=/tmp/x.bag', 'rate:=0.5')
        self.assertIs(p['/use_sim_time'], True)
        self.assertIn('/sigma_mcl', nodes('mcl.launch'))
        p = dump_params('mcl.launch', 'map:=lab', 'initial_pose_x:=8', 'initial_pose_y:=5',
                        'initial_pose_a:=1.57', 'min_particles:=100', 'max_particles:=2000')
        self.assertEqual(p['/sigma_mcl/map_dir'], os.path.join(ros_home(), 'maps', 'lab'))
        self.assertEqual(p['/sigma_mcl/initial_pose_x'], 8)
        self.assertEqual(p['/sigma_mcl/max_particles'], 2000)
        p = dump_params('slam.launch', 'params:=%s/params/kitti.yaml' % ROOT)
        self.assertEqual(p['/visual_odometry/frame_rate'], 10.0)  # platform file after the defaults
        self.assertEqual(p['/sigma_slam/max_new_depth'], 25.0)

    def test_truncated_bag_suggests_reindex(self):
        tmp = tempfile.mkdtemp(prefix='first_day_')
        bag = os.path.join(tmp, 'short.bag')
        sim_record(bag, [(4, 3), (4.6, 3)], seed=1, rate=3, speed=0.5)
        cut = os.path.join(tmp, 'cut.bag')
        with open(bag, 'rb') as f:
            data = f.read()
        with open(cut, 'wb') as f:
            f.write(data[:len(data) * 2 // 3])
        r = run([exe('vo_offline'), '--bag', cut, '--out', os.path.join(tmp, 'vo.tum')],
                check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn('rosbag reindex %s' % cut, r.stderr)
        self.assertIn('truncated', r.stderr)

    def test_wrong_world_lists_worlds_and_ends_roslaunch(self):
        env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % free_port())
        port = env['ROS_MASTER_URI'].rsplit(':', 1)[1]
        p = subprocess.run(['roslaunch', '-p', port, 'sigma_robot', 'sim.launch',
                            'world:=nowhere'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=60, env=env)
        out = p.stdout
        self.assertIn("no world 'nowhere'", out)
        line = [l for l in out.splitlines() if 'available worlds:' in l]
        self.assertTrue(line, out[-2000:])
        self.assertIn('office', line[0].split('available worlds:')[1])
        self.assertIn('reception', line[0].split('available worlds:')[1])
        self.assertNotIn('nodelet_plugins.xml', out)
        self.assertIn('sim', out)  # roslaunch reports the required node's end and stops


if __name__ == '__main__':
    unittest.main()
