#!/usr/bin/python3
"""rostest node for test/sim_walk_person.test (see there)."""
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point

from sigma_robot.msg import PersonClusters
from sigma_robot.srv import WalkPerson

HOME = (5.611, 3.13)    # reception.yaml's person 0
GOAL = (6.611, 3.13)


class SimWalkPerson(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('sim_walk_person_test')
        cls.lock = threading.Lock()
        cls.track = []     # (wall time, (x, y) of person 0)
        rospy.Subscriber('/sim/people', PersonClusters, cls._on_people, queue_size=10)
        rospy.wait_for_service('/sim/walk_person', timeout=30)
        cls.walk = rospy.ServiceProxy('/sim/walk_person', WalkPerson)

    @classmethod
    def _on_people(cls, m):
        if m.positions:
            with cls.lock:
                cls.track.append((rospy.get_time(), (m.positions[0].x, m.positions[0].y)))

    def test_1_refuses_bad_requests(self):
        for req, words in [(dict(index=99, path=[Point(6, 3, 0)], speed=1.0, wait=0),
                            'out of range'),
                           (dict(index=12, path=[Point(6, 3, 0)], speed=1.0, wait=0),
                            'scripted walker'),
                           (dict(index=0, path=[], speed=1.0, wait=0), 'empty path'),
                           (dict(index=0, path=[Point(6, 3, 0)], speed=0.0, wait=0), 'speed'),
                           (dict(index=0, path=[Point(6, 3, 0)], speed=1.0, wait=-1), 'wait'),
                           (dict(index=0, path=[Point(0.45, 6.0, 0)], speed=1.0, wait=0),
                            'inside a wall or box'),
                           (dict(index=0, path=[Point(20.0, 3.0, 0)], speed=1.0, wait=0),
                            'off the floor')]:
            res = self.walk(**req)
            self.assertFalse(res.ok, req)
            self.assertIn(words, res.message)

    def test_2_walks_out_and_back(self):
        res = self.walk(index=0, path=[Point(GOAL[0], GOAL[1], 0)], speed=1.0, wait=2.0)
        self.assertTrue(res.ok, res.message)
        t0 = rospy.get_time()
        deadline = t0 + 20
        reached = None
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            with self.lock:
                track = [(t, p) for t, p in self.track if t >= t0]
            out = [t for t, p in track if math.hypot(p[0] - GOAL[0], p[1] - GOAL[1]) < 0.05]
            if out and reached is None:
                reached = out[0]
            if reached is not None and track[-1][0] > reached + 2.5 and \
                    math.hypot(track[-1][1][0] - HOME[0], track[-1][1][1] - HOME[1]) < 1e-3:
                break
            rospy.sleep(0.2)
        self.assertIsNotNone(reached, 'person 0 never reached %s' % (GOAL,))
        at_goal = [t for t, p in track if math.hypot(p[0] - GOAL[0], p[1] - GOAL[1]) < 0.05]
        self.assertGreater(at_goal[-1] - at_goal[0], 1.2, 'stands about 2 s at the goal')
        self.assertLess(math.hypot(track[-1][1][0] - HOME[0], track[-1][1][1] - HOME[1]), 1e-3,
                        'back where it stood')
        mid = [p for t, p in track if HOME[0] + 0.2 < p[0] < GOAL[0] - 0.2]
        self.assertTrue(mid, 'seen on its way')
        self.assertTrue(all(abs(p[1] - HOME[1]) < 1e-6 for p in mid), 'on the straight line')


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'sim_walk_person', SimWalkPerson)
