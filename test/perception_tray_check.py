#!/usr/bin/python3
"""rostest check of perception_tray.test: the tray level follows the thesis' example."""
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import Float32, String

from sigma_robot.testing import CollectingTest


class TrayCheck(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('perception_tray_check')
        cls.lock = threading.Lock()
        cls.levels, cls.shares, cls.events = [], [], []
        rospy.Subscriber('tray/level', Float32,
                         lambda m: cls._add(cls.levels, (rospy.get_time(), m.data)))
        rospy.Subscriber('tray_monitor/share', Float32,
                         lambda m: cls._add(cls.shares, (rospy.get_time(), m.data)))
        rospy.Subscriber('tray/event', String, lambda m: cls._add(cls.events, m.data))

    def test_thesis_example(self):
        self.assertTrue(self.wait(lambda: 'no_food' in self.events, 40),
                        'no no_food event within 40 s; events %s' % self.events)
        with self.lock:
            levels, shares, events = list(self.levels), list(self.shares), list(self.events)
        self.assertEqual(events[0], 'has_food')
        self.assertEqual(events[-1], 'no_food')
        # Until the first item is taken the level stays at 34 % although a hand passes.
        t_take = next(t for t, v in levels if v < 0.335)
        before = [v for t, v in levels if t < t_take]
        self.assertGreater(len(before), 30)
        for v in before:
            self.assertAlmostEqual(v, 0.34, delta=0.01, msg='levels before the take: %s' % before)
        hand = max(v for t, v in shares if t < t_take)
        self.assertGreater(hand, 0.38, 'the hand was never seen (max share %.3f)' % hand)
        # The item went while the hand still covers part of its place: 26 % once the hand has
        # left (within the hand's 1 s way out), for the ~2 s until the next take.
        t_26 = next(t for t, v in levels if v < 0.27)
        self.assertLess(t_26 - t_take, 1.5)
        after = [v for t, v in levels if t_26 <= t < t_26 + 1.8]
        self.assertGreater(len(after), 12)
        for v in after:
            self.assertAlmostEqual(v, 0.26, delta=0.01, msg='levels after the take: %s' % after)
        self.assertLess(levels[-1][1], 0.03)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'perception_tray_check', TrayCheck)
