#!/usr/bin/python3
"""rostest check for supervisor_behaviours.test."""
import math
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import Float32, Float64, String

from sigma_robot.supervisor.localize import Localize
from sigma_robot.supervisor.look import Look
from sigma_robot.supervisor.navigate import Navigate
from sigma_robot.supervisor.people import FindPeople
from sigma_robot.supervisor.tray import Tray
from sigma_robot.testing import ros_wait


class BehavioursCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('supervisor_behaviours_check')
        cls.nav = Navigate(server_timeout=10.0)
        cls.loc = Localize(converged_xy=0.2, converged_yaw=0.2)
        assert cls.nav.available(15.0), 'mock move_base never came up'

    def test_1_reached(self):
        r = self.nav.go(3.0, 1.0, math.pi / 2, timeout=20)
        self.assertTrue(r.success, r)
        self.assertEqual(r.reason, 'reached')
        self.assertTrue(ros_wait(lambda: self.loc.pose() is not None and
                                 abs(self.loc.pose()[0] - 3.0) < 0.01, 3))
        self.assertAlmostEqual(self.loc.pose()[2], math.pi / 2, places=2)

    def test_2_aborted_unreachable(self):
        r = self.nav.go(9.1, 9.0, 0.0, timeout=20)
        self.assertFalse(r.success)
        self.assertEqual(r.reason, 'aborted')
        self.assertIn('unreachable', r.text)

    def test_3_timeout_and_cancel(self):
        r = self.nav.go(30.0, 1.0, 0.0, timeout=1.0)        # 27 m at 2 m/s: > 1 s
        self.assertEqual(r.reason, 'timeout')
        self.assertGreaterEqual(r.elapsed, 1.0)
        self.nav.start(1.0, 1.0, 0.0)
        rospy.sleep(0.3)
        self.assertIsNone(self.nav.poll())
        self.nav.cancel()
        self.assertEqual(self.nav.poll().reason, 'preempted')

    def test_4_no_server(self):
        nav = Navigate(ns='no_such_move_base', server_timeout=0.5)
        nav.start(1, 1, 0)
        r = nav.poll()
        self.assertEqual(r.reason, 'no_server')
        self.assertIn('no_such_move_base', r.text)

    def test_5_localize(self):
        self.assertTrue(ros_wait(lambda: self.loc.uncertainty() is not None, 3))
        self.loc.start(timeout=10.0)
        saw_spread = []
        while self.loc.poll() is None and not rospy.is_shutdown():
            saw_spread.append(self.loc.uncertainty()[0])
            rospy.sleep(0.05)
        r = self.loc.poll()
        self.assertTrue(r.success, r)
        self.assertGreater(max(saw_spread), 2.0)         # the cloud spread after the call...
        self.assertLess(r.std_xy, 0.2)                   # ...and converged again
        loc = Localize(service='no_such_service')
        loc.start(timeout=1.0)
        self.assertEqual(loc.poll().reason, 'no_service')

    def test_6_look_and_tray(self):
        got, lock = [], threading.Lock()
        rospy.Subscriber('head/tilt', Float64, lambda m: got.append(m.data))
        look = Look()
        look.mode('people')
        self.assertTrue(ros_wait(lambda: got, 3, lock))
        self.assertAlmostEqual(got[-1], -0.10)
        self.assertRaises(KeyError, look.mode, 'sky')
        tray = Tray()
        pl = rospy.Publisher('tray/level', Float32, queue_size=5, latch=True)
        pe = rospy.Publisher('tray/event', String, queue_size=5, latch=True)
        pl.publish(Float32(0.3))
        self.assertTrue(ros_wait(lambda: tray.level is not None, 3))
        self.assertTrue(tray.has_food())
        pe.publish(String('no_food'))
        self.assertTrue(ros_wait(lambda: not tray.has_food(), 3))


    def test_7_find_people_from_truth(self):
        people = FindPeople(topic='people_truth')
        self.assertTrue(ros_wait(lambda: people.clusters(), 5))
        c = sorted(people.clusters())
        self.assertEqual([round(w) for _, _, w in c], [3, 2, 1])
        self.assertAlmostEqual(c[0][0], 5.0 / 3 + 5.8 / 3 + 5.2 / 3, places=4)
        self.assertAlmostEqual(c[1][1], 9.2, places=4)
        self.assertEqual(c[2][:2], (11.0, 3.0))


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'supervisor_behaviours', BehavioursCheck)
